// one joint step (4 robots: sensors, transform, policy, physics) per environment on one core
#include <benchmark/benchmark.h>

#include "common/config/tables.h"
#include "common/eval/controller.h"
#include "common/sim/world.h"

namespace {

using dcada::sim::EnvKind;

void RunSteps(benchmark::State& bench, EnvKind env, const char* level, bool with_policy) {
  const dcada::sim::World world(dcada::config::LoadEnvParams(env), dcada::config::LoadLevel(level),
                                dcada::config::LoadStress("clean"));
  dcada::nn::PolicyArch arch;
  arch.obs_dim = world.obs_dim();
  const dcada::nn::Policy policy = dcada::nn::Policy::Random(arch, 1);
  dcada::eval::PolicyController policy_ctl(policy);
  dcada::eval::ZeroController zero_ctl;
  dcada::eval::Controller& ctl = with_policy ? static_cast<dcada::eval::Controller&>(policy_ctl)
                                             : static_cast<dcada::eval::Controller&>(zero_ctl);
  dcada::sim::WorldState state;
  std::uint64_t episode = 0;
  world.Reset(episode, &state);
  dcada::sim::JointAction actions{};
  for (auto _ : bench) {
    if (state.done) world.Reset(++episode, &state);
    for (int i = 0; i < dcada::sim::kNumRobots; ++i) {
      ctl.Act(i, world.Observation(state, i), actions[static_cast<std::size_t>(i)].data());
    }
    benchmark::DoNotOptimize(world.Step(actions, &state));
  }
  bench.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
}

void BM_JointStep(benchmark::State& bench, EnvKind env, const char* level) {
  RunSteps(bench, env, level, true);
}
void BM_SimOnlyStep(benchmark::State& bench, EnvKind env, const char* level) {
  RunSteps(bench, env, level, false);
}

BENCHMARK_CAPTURE(BM_JointStep, warehouse_H0, EnvKind::kWarehouse, "H0");
BENCHMARK_CAPTURE(BM_JointStep, search_rescue_H0, EnvKind::kSearchRescue, "H0");
BENCHMARK_CAPTURE(BM_JointStep, mapping_H0, EnvKind::kMapping, "H0");
BENCHMARK_CAPTURE(BM_JointStep, mapping_H3, EnvKind::kMapping, "H3");
BENCHMARK_CAPTURE(BM_SimOnlyStep, warehouse_H0, EnvKind::kWarehouse, "H0");
BENCHMARK_CAPTURE(BM_SimOnlyStep, search_rescue_H0, EnvKind::kSearchRescue, "H0");
BENCHMARK_CAPTURE(BM_SimOnlyStep, mapping_H0, EnvKind::kMapping, "H0");

}  // namespace

BENCHMARK_MAIN();
