// forward-pass costs of the network part of a step: Policy::Act, Transform::Apply, and one joint
// step of four robots (each with its own transform, one shared policy)
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/core/rng.h"
#include "common/nn/mlp.h"
#include "common/nn/policy.h"
#include "common/nn/transform.h"

namespace dcada::nn {
namespace {

constexpr int kRobots = 4;

std::vector<float> RandomObs(core::Rng& rng, int obs_dim) {
  std::vector<float> obs(static_cast<std::size_t>(obs_dim));
  for (float& x : obs) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  return obs;
}

Transform PerturbedTransform(int obs_dim, std::uint64_t robot) {
  Transform t(obs_dim);
  core::Rng rng(1, core::Stream::kPerturb, robot);
  for (Eigen::Index i = 0; i < t.num_params(); ++i) {
    t.mutable_params()[i] = static_cast<float>(0.05 * rng.Normal());
  }
  return t;
}

void BM_PolicyAct(benchmark::State& state) {
  const int obs_dim = static_cast<int>(state.range(0));
  const Policy policy = Policy::Random(PolicyArch{.obs_dim = obs_dim}, 1);
  core::Rng rng(2);
  const std::vector<float> obs = RandomObs(rng, obs_dim);
  std::array<float, 2> action{};
  for (auto _ : state) {
    policy.Act(obs.data(), action.data());
    benchmark::DoNotOptimize(action.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PolicyAct)->Arg(73)->Arg(71)->Arg(70);

void BM_TransformApply(benchmark::State& state) {
  const int obs_dim = static_cast<int>(state.range(0));
  const Transform transform = PerturbedTransform(obs_dim, 0);
  core::Rng rng(3);
  const std::vector<float> obs = RandomObs(rng, obs_dim);
  std::vector<float> out(obs.size());
  for (auto _ : state) {
    transform.Apply(obs.data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TransformApply)->Arg(73);

// one joint step: every robot transforms its observation and acts with the shared policy
void BM_JointStep(benchmark::State& state) {
  const int obs_dim = static_cast<int>(state.range(0));
  const Policy policy = Policy::Random(PolicyArch{.obs_dim = obs_dim}, 1);
  std::vector<Transform> transforms;
  std::vector<std::vector<float>> obs;
  core::Rng rng(4);
  for (int r = 0; r < kRobots; ++r) {
    transforms.push_back(PerturbedTransform(obs_dim, static_cast<std::uint64_t>(r)));
    obs.push_back(RandomObs(rng, obs_dim));
  }
  std::vector<float> adapted(static_cast<std::size_t>(obs_dim));
  std::array<float, 2 * kRobots> actions{};
  for (auto _ : state) {
    for (std::size_t r = 0; r < kRobots; ++r) {
      transforms[r].Apply(obs[r].data(), adapted.data());
      policy.Act(adapted.data(), actions.data() + 2 * r);
    }
    benchmark::DoNotOptimize(actions.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_JointStep)->Arg(73);

// one training pass of the policy-shaped MLP {73, 256, 256, 4}: batched forward with cache,
// then backward into the flat gradient and dx; samples/s counts the batch columns
void BM_MlpForwardBackward(benchmark::State& state) {
  const Eigen::Index batch = state.range(0);
  Mlp mlp({73, 256, 256, 4});
  core::Rng rng(5, core::Stream::kPolicyInit);
  mlp.InitGlorot(rng, 1.0F);
  Eigen::MatrixXf x(73, batch);
  Eigen::MatrixXf dy(4, batch);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.Uniform(-1, 1));
  for (Eigen::Index i = 0; i < dy.size(); ++i) dy.data()[i] = static_cast<float>(rng.Normal());
  MlpCache cache;
  Eigen::MatrixXf y;
  Eigen::MatrixXf dx;
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(mlp.num_params());
  for (auto _ : state) {
    mlp.Forward(x, &cache, &y);
    grad.setZero();
    mlp.Backward(cache, dy, &grad, &dx);
    benchmark::DoNotOptimize(grad.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(batch), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MlpForwardBackward)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

// the gradient of one observation's loss w.r.t. phi (and the observation), as local fine-tuning
// accumulates it step by step
void BM_TransformBackward(benchmark::State& state) {
  const int obs_dim = static_cast<int>(state.range(0));
  const Transform transform = PerturbedTransform(obs_dim, 0);
  core::Rng rng(6);
  const std::vector<float> obs = RandomObs(rng, obs_dim);
  const std::vector<float> d_out = RandomObs(rng, obs_dim);
  std::vector<float> d_obs(obs.size());
  Eigen::VectorXf grad = Eigen::VectorXf::Zero(transform.num_params());
  for (auto _ : state) {
    transform.Backward(obs.data(), d_out.data(), &grad, d_obs.data());
    benchmark::DoNotOptimize(grad.data());
    benchmark::DoNotOptimize(d_obs.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TransformBackward)->Arg(73);

}  // namespace
}  // namespace dcada::nn

BENCHMARK_MAIN();
