// one joint step (4 robots: sensors, transform, policy, physics) per environment on one core
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/config/tables.h"
#include "common/core/rng.h"
#include "common/eval/controller.h"
#include "common/sim/ray_kernel.h"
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

// a LiDAR sweep of 16 rays in a search-and-rescue-like scene (12 debris disks, 3 robots, 30 x 30):
// ray by ray through CastRay, or as one CastRays call (one lane per ray; the same bits)
struct RayScene {
  std::vector<dcada::sim::Circle> debris;
  dcada::sim::Scene scene;
  std::array<double, dcada::sim::kRayChunk> dx{};
  std::array<double, dcada::sim::kRayChunk> dy{};
  RayScene() {
    dcada::core::Rng rng(7);
    for (int k = 0; k < 12; ++k) {
      debris.push_back({rng.Uniform(2.0, 28.0), rng.Uniform(2.0, 28.0), rng.Uniform(0.5, 1.2)});
    }
    scene.world_size = 30.0;
    scene.obstacles = &debris;
    scene.num_robots = 3;
    scene.robots = {{{14.0, 14.0, 0.25}, {16.0, 14.0, 0.25}, {14.0, 16.0, 0.25}}};
    for (int j = 0; j < dcada::sim::kRayChunk; ++j) {
      const double a = 0.3 + 2.0 * std::numbers::pi * j / dcada::sim::kRayChunk;
      dx[static_cast<std::size_t>(j)] = std::cos(a);
      dy[static_cast<std::size_t>(j)] = std::sin(a);
    }
  }
};

void BM_RaySweepOneByOne(benchmark::State& bench) {
  const RayScene r;
  std::array<double, dcada::sim::kRayChunk> d{};
  for (auto _ : bench) {
    for (std::size_t j = 0; j < d.size(); ++j) {
      d[j] = dcada::sim::CastRay(r.scene, {16.0, 16.0}, {r.dx[j], r.dy[j]}, 5.0);
    }
    benchmark::DoNotOptimize(d.data());
  }
}
void BM_RaySweepKernel(benchmark::State& bench) {
  const RayScene r;
  std::array<double, dcada::sim::kRayChunk> d{};
  for (auto _ : bench) {
    dcada::sim::CastRays(r.scene, {16.0, 16.0}, r.dx.data(), r.dy.data(), dcada::sim::kRayChunk,
                         5.0, d.data());
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_RaySweepOneByOne);
BENCHMARK(BM_RaySweepKernel);

BENCHMARK_CAPTURE(BM_JointStep, warehouse_H0, EnvKind::kWarehouse, "H0");
BENCHMARK_CAPTURE(BM_JointStep, search_rescue_H0, EnvKind::kSearchRescue, "H0");
BENCHMARK_CAPTURE(BM_JointStep, mapping_H0, EnvKind::kMapping, "H0");
BENCHMARK_CAPTURE(BM_JointStep, mapping_H3, EnvKind::kMapping, "H3");
BENCHMARK_CAPTURE(BM_SimOnlyStep, warehouse_H0, EnvKind::kWarehouse, "H0");
BENCHMARK_CAPTURE(BM_SimOnlyStep, search_rescue_H0, EnvKind::kSearchRescue, "H0");
BENCHMARK_CAPTURE(BM_SimOnlyStep, mapping_H0, EnvKind::kMapping, "H0");

}  // namespace

BENCHMARK_MAIN();
