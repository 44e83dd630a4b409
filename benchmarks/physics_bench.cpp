// Physics and control step cost for the full playground with the arm moving and in contact
// (the built-in tour: door, drawer, buttons, grasp). Run: build/benchmarks/physics_bench
#include <benchmark/benchmark.h>

#include "physics/world.h"
#include "robot/script.h"

namespace {

struct Fixture {
  std::shared_ptr<const pg::scene::Model> model = pg::scene::LoadModel(pg::scene::DefaultScenePath());
  pg::robot::Controller controller{model};
  pg::physics::State initial = pg::physics::InitialState(*model);
  std::vector<pg::robot::Action> actions =
      pg::robot::Interpolate(controller.HoldAction(initial), pg::robot::Script("tour"), model->control_hz);
};

Fixture& F() {
  static Fixture f;
  return f;
}

// One 30 Hz control step: IK + motor targets + Model::substeps physics steps, cycling through the tour.
void BM_ControlStep(benchmark::State& st) {
  auto& f = F();
  pg::physics::World world(f.model);
  size_t t = 0;
  for (auto _ : st) {
    if (t == f.actions.size()) {
      world.SetState(f.initial);
      t = 0;
    }
    f.controller.Step(&world, f.actions[t++]);
  }
  st.counters["us_per_control_step"] = benchmark::Counter(st.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ControlStep)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

// One physics step of Model::dt() (motor targets set once per control step, as in a control step).
void BM_PhysicsStep(benchmark::State& st) {
  auto& f = F();
  pg::physics::World world(f.model);
  size_t t = 0;
  int sub = 0;
  for (auto _ : st) {
    if (sub == 0) {
      st.PauseTiming();
      if (t == f.actions.size()) {
        world.SetState(f.initial);
        t = 0;
      }
      f.controller.Apply(&world, f.actions[t++]);
      st.ResumeTiming();
    }
    world.Step();
    sub = (sub + 1) % f.model->substeps;
  }
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

// The IK solve alone (one per control step).
void BM_Ik(benchmark::State& st) {
  auto& f = F();
  const auto& arm = f.controller.arm();
  Eigen::Isometry3d target = arm.Tcp(arm.home());
  target.translation() += Eigen::Vector3d(0.05, -0.04, 0.03);
  for (auto _ : st) benchmark::DoNotOptimize(arm.Solve(target, arm.home()));
}
BENCHMARK(BM_Ik)->Unit(benchmark::kMicrosecond);

// Snapshot and restore.
void BM_GetState(benchmark::State& st) {
  auto& f = F();
  pg::physics::World world(f.model);
  for (size_t t = 0; t < 560; ++t) f.controller.Step(&world, f.actions[t]);  // mid-grasp
  for (auto _ : st) benchmark::DoNotOptimize(world.GetState());
}
BENCHMARK(BM_GetState)->Unit(benchmark::kMicrosecond);

void BM_SetState(benchmark::State& st) {
  auto& f = F();
  pg::physics::World world(f.model);
  for (size_t t = 0; t < 560; ++t) f.controller.Step(&world, f.actions[t]);
  const pg::physics::State s = world.GetState();
  for (auto _ : st) world.SetState(s);
}
BENCHMARK(BM_SetState)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
