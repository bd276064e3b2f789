// The per-sample compute floor of a joint step (issue 16): for each of four robots a 16-ray cast
// against the walls and nine circles (six obstacles, three robots), as the simulator's LiDAR
// does, then one MLP 73-256-256-4 with random weights as Eigen matrix-vector products; the
// actions move the robots, so every step casts from new poses. No simulator, bus or state
// machine: what a joint step cannot go below on one core.
// BM_FloorBatched runs B worlds per step: the casts per world, then per robot its B rows as one
// matrix-matrix product (Eigen); BM_FloorActBatch does the same with Policy::ActBatch (73-256-256
// to 2 actions, the project's bit-exact batched kernel). Both count B joint steps per iteration.
// Eigen's AVX-512 matrix-matrix kernels trip a false -Wmaybe-uninitialized in GCC 12 (GCC bug
// 105593, as in common/nn/mlp.cc); the warning is off for this file, before any Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/policy.h"

namespace dcada {
namespace {

constexpr int kRobots = 4;
constexpr int kRays = 16;
constexpr int kObs = 73;
constexpr int kHidden = 256;
constexpr double kWorld = 10.0;  // walls of the square [0, kWorld]^2
constexpr double kRange = 4.0;

struct Circle {
  double x, y, r;
};

struct Pose {
  double x, y, heading;
};

// one world: the obstacles, the robots' poses and their observations (column r for robot r)
struct World {
  std::array<Circle, 6> obstacles{};
  std::array<Pose, kRobots> robots{};
  Eigen::MatrixXf obs = Eigen::MatrixXf::Zero(kObs, kRobots);
};

World MakeWorld(core::Rng& rng) {
  World w;
  for (Circle& c : w.obstacles) c = {rng.Uniform(1, 9), rng.Uniform(1, 9), rng.Uniform(0.3, 0.8)};
  for (Pose& p : w.robots) p = {rng.Uniform(1, 9), rng.Uniform(1, 9), rng.Uniform(-3, 3)};
  for (Eigen::Index i = kRays; i < kObs; ++i) w.obs.row(i).setConstant(0.1F);
  return w;
}

// distance along the unit direction (dx, dy) to the first wall or circle, capped at kRange
double CastRay(const World& w, std::size_t self, double ox, double oy, double dx, double dy) {
  double d = kRange;
  if (dx > 0.0) d = std::min(d, (kWorld - ox) / dx);
  if (dx < 0.0) d = std::min(d, -ox / dx);
  if (dy > 0.0) d = std::min(d, (kWorld - oy) / dy);
  if (dy < 0.0) d = std::min(d, -oy / dy);
  const auto hit = [&](double cx, double cy, double r) {
    const double mx = ox - cx;
    const double my = oy - cy;
    const double b = mx * dx + my * dy;
    const double c = mx * mx + my * my - r * r;
    if (c <= 0.0) d = 0.0;
    if (c <= 0.0 || b > 0.0 || b * b < c) return;
    d = std::min(d, -b - std::sqrt(b * b - c));
  };
  for (const Circle& c : w.obstacles) hit(c.x, c.y, c.r);
  for (std::size_t k = 0; k < w.robots.size(); ++k) {
    if (k != self) hit(w.robots[k].x, w.robots[k].y, 0.2);
  }
  return d;
}

// every robot's rays and pose into its observation column; the ray directions are fixed
// relative to the heading and rotated per robot, as the simulator's sensor geometry does
void Sense(World& w) {
  static const std::array<std::array<double, 2>, kRays> kDirs = [] {
    std::array<std::array<double, 2>, kRays> dirs{};
    for (std::size_t j = 0; j < dirs.size(); ++j) {
      const double a = 2.0 * std::numbers::pi * static_cast<double>(j) / kRays;
      dirs[j] = {std::cos(a), std::sin(a)};
    }
    return dirs;
  }();
  for (int r = 0; r < kRobots; ++r) {
    const Pose& p = w.robots[static_cast<std::size_t>(r)];
    const double c = std::cos(p.heading);
    const double s = std::sin(p.heading);
    for (int j = 0; j < kRays; ++j) {
      const auto& u = kDirs[static_cast<std::size_t>(j)];
      const double d = CastRay(w, static_cast<std::size_t>(r), p.x, p.y, c * u[0] - s * u[1],
                               s * u[0] + c * u[1]);
      w.obs(j, r) = static_cast<float>(d / kRange);
    }
    w.obs(kRays, r) = static_cast<float>(p.x / kWorld);
    w.obs(kRays + 1, r) = static_cast<float>(p.y / kWorld);
  }
}

// a small step along the action (first two outputs), kept inside the walls
void Move(World& w, int r, float forward, float turn) {
  Pose& p = w.robots[static_cast<std::size_t>(r)];
  p.heading += 0.1 * std::tanh(turn);
  p.x = std::clamp(p.x + 0.05 * std::tanh(forward) * std::cos(p.heading), 0.5, kWorld - 0.5);
  p.y = std::clamp(p.y + 0.05 * std::tanh(forward) * std::sin(p.heading), 0.5, kWorld - 0.5);
}

// the MLP 73-256-256-4, ReLU, Glorot-uniform weights and small biases
struct Mlp {
  std::array<Eigen::MatrixXf, 3> w;
  std::array<Eigen::VectorXf, 3> b;
  explicit Mlp(core::Rng& rng) {
    const std::array<int, 4> sizes = {kObs, kHidden, kHidden, 4};
    for (std::size_t l = 0; l < 3; ++l) {
      const double limit = std::sqrt(6.0 / (sizes[l] + sizes[l + 1]));
      w[l].resize(sizes[l + 1], sizes[l]);
      b[l].resize(sizes[l + 1]);
      for (float& v : w[l].reshaped()) v = static_cast<float>(rng.Uniform(-limit, limit));
      for (float& v : b[l]) v = static_cast<float>(rng.Uniform(-0.1, 0.1));
    }
  }
  // y = layers(x) for the columns of x (one or B), into preallocated h and y
  template <typename In, typename Out>
  void Forward(const In& x, Out& h1, Out& h2, Out& y) const {
    h1.colwise() = b[0];
    h1.noalias() += w[0] * x;
    for (float& v : h1.reshaped()) v = v > 0.0F ? v : 0.0F;
    h2.colwise() = b[1];
    h2.noalias() += w[1] * h1;
    for (float& v : h2.reshaped()) v = v > 0.0F ? v : 0.0F;
    y.colwise() = b[2];
    y.noalias() += w[2] * h2;
  }
};

void SetJointSteps(benchmark::State& state, int worlds) {
  state.counters["joint_steps/s"] = benchmark::Counter(
      static_cast<double>(worlds), benchmark::Counter::kIsIterationInvariantRate);
}

// one world, one robot at a time: matrix-vector products
void BM_Floor(benchmark::State& state) {
  core::Rng rng(1);
  const Mlp mlp(rng);
  World world = MakeWorld(rng);
  Eigen::VectorXf h1(kHidden);
  Eigen::VectorXf h2(kHidden);
  Eigen::VectorXf y(4);
  for (auto _ : state) {
    Sense(world);
    for (int r = 0; r < kRobots; ++r) {
      mlp.Forward(world.obs.col(r), h1, h2, y);
      Move(world, r, y[0], y[1]);
    }
  }
  benchmark::DoNotOptimize(world.robots.data());
  SetJointSteps(state, 1);
}
BENCHMARK(BM_Floor);

// the ray casts alone (the rest of BM_Floor is the four forward passes)
void BM_FloorSenseOnly(benchmark::State& state) {
  core::Rng rng(1);
  World world = MakeWorld(rng);
  for (auto _ : state) {
    Sense(world);
    for (int r = 0; r < kRobots; ++r) Move(world, r, world.obs(0, r), world.obs(1, r));
  }
  benchmark::DoNotOptimize(world.robots.data());
  SetJointSteps(state, 1);
}
BENCHMARK(BM_FloorSenseOnly);

// B worlds; each robot evaluates its B rows (one per world) as matrix-matrix products
void BM_FloorBatched(benchmark::State& state) {
  const auto worlds = static_cast<int>(state.range(0));
  core::Rng rng(1);
  const Mlp mlp(rng);
  std::vector<World> world;
  world.reserve(static_cast<std::size_t>(worlds));
  for (int i = 0; i < worlds; ++i) world.push_back(MakeWorld(rng));
  Eigen::MatrixXf x(kObs, worlds);
  Eigen::MatrixXf h1(kHidden, worlds);
  Eigen::MatrixXf h2(kHidden, worlds);
  Eigen::MatrixXf y(4, worlds);
  for (auto _ : state) {
    for (World& w : world) Sense(w);
    for (int r = 0; r < kRobots; ++r) {
      for (int i = 0; i < worlds; ++i) x.col(i) = world[static_cast<std::size_t>(i)].obs.col(r);
      mlp.Forward(x, h1, h2, y);
      for (int i = 0; i < worlds; ++i)
        Move(world[static_cast<std::size_t>(i)], r, y(0, i), y(1, i));
    }
  }
  benchmark::DoNotOptimize(world.data());
  SetJointSteps(state, worlds);
}
BENCHMARK(BM_FloorBatched)->Arg(1)->Arg(4)->Arg(8)->Arg(16);

// the same with the project's policy (obs 73, hidden 256, 2 actions) through ActBatch
void BM_FloorActBatch(benchmark::State& state) {
  const auto worlds = static_cast<int>(state.range(0));
  core::Rng rng(1);
  const nn::Policy policy = nn::Policy::Random(nn::PolicyArch{.obs_dim = kObs}, 1);
  policy.ReserveBatch(worlds);
  std::vector<World> world;
  world.reserve(static_cast<std::size_t>(worlds));
  for (int i = 0; i < worlds; ++i) world.push_back(MakeWorld(rng));
  Eigen::MatrixXf x(kObs, worlds);
  std::vector<float> actions(static_cast<std::size_t>(2 * worlds));
  for (auto _ : state) {
    for (World& w : world) Sense(w);
    for (int r = 0; r < kRobots; ++r) {
      for (int i = 0; i < worlds; ++i) x.col(i) = world[static_cast<std::size_t>(i)].obs.col(r);
      policy.ActBatch(x.data(), worlds, kObs, actions.data());
      for (std::size_t i = 0; i < world.size(); ++i) {
        Move(world[i], r, 10.0F * actions[2 * i], 10.0F * actions[2 * i + 1]);
      }
    }
  }
  benchmark::DoNotOptimize(world.data());
  SetJointSteps(state, worlds);
}
BENCHMARK(BM_FloorActBatch)->Arg(1)->Arg(4)->Arg(8)->Arg(16);

}  // namespace
}  // namespace dcada

BENCHMARK_MAIN();
