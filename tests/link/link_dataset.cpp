// Links against pg_dataset alone (no Bullet, no robot): reads the committed tiny dataset.
#include <cstdio>

#include "dataset/dataset.h"

int main(int argc, char** argv) {
  if (argc != 2) return 1;
  const pg::dataset::DatasetReader r(argv[1]);
  if (r.total() <= 0 || r.episode_names().empty()) return 1;
  std::printf("pg_dataset links on its own: %lld samples\n", static_cast<long long>(r.total()));
  return 0;
}
