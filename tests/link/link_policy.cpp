// Links against pg_policy alone (what learning/ sees): the 22-d state vector and the bounds.
#include <cstdio>

#include "rollout/policy.h"

int main() {
  pg::rollout::Observation o;
  o.state[18] = 0.5;
  o.lights = {0, 1, 0};
  const auto v = pg::rollout::StateVector(o);
  if (v.size() != 22 || v[18] != 0.5 || v[19] != 0.0 || v[20] != 1.0) return 1;
  if (!(pg::robot::Bounds().hi[6] > 0)) return 1;
  std::printf("pg_policy links on its own\n");
  return 0;
}
