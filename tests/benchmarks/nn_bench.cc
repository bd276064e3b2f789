// forward-pass costs of the network part of a step: Policy::Act, Transform::Apply, one joint
// step of four robots (each with its own transform, one shared policy), and B observations per
// call: B calls of Act, Policy::ActBatch, and the rejected candidate of Eigen's matrix-matrix
// product (a row's bits then depend on the batch size and its position).
// The candidate instantiates Eigen's AVX-512 matrix-matrix kernels here, where GCC 12 reports
// false -Wmaybe-uninitialized warnings (GCC bug 105593, as in common/nn/mlp.cc); the warning is
// off for this file only and must precede the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <array>
#include <bit>
#include <cmath>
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

// the batch sizes of the batched benchmarks: powers of two and remainders of the 4-row tiles
void BatchSizes(benchmark::internal::Benchmark* b) {
  for (int rows : {1, 4, 8, 9, 12, 16}) b->Arg(rows);
}

// time per row: the batch is `rows` observations
void SetPerRow(benchmark::State& state, int rows) {
  state.counters["time/row"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate |
                                                        benchmark::Counter::kInvert);
}

// B observations through B calls of Act (the per-row path)
void BM_PolicyActRows(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const Policy policy = Policy::Random(PolicyArch{.obs_dim = 73}, 1);
  core::Rng rng(7);
  const std::vector<float> obs = RandomObs(rng, 73 * rows);
  std::vector<float> actions(static_cast<std::size_t>(2 * rows));
  for (auto _ : state) {
    for (int r = 0; r < rows; ++r) policy.Act(obs.data() + 73 * r, actions.data() + 2 * r);
    benchmark::DoNotOptimize(actions.data());
    benchmark::ClobberMemory();
  }
  SetPerRow(state, rows);
}
BENCHMARK(BM_PolicyActRows)->Apply(BatchSizes);

// the same B observations through one ActBatch call (bit-identical to the above)
void BM_PolicyActBatch(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const Policy policy = Policy::Random(PolicyArch{.obs_dim = 73}, 1);
  core::Rng rng(7);
  const std::vector<float> obs = RandomObs(rng, 73 * rows);
  std::vector<float> actions(static_cast<std::size_t>(2 * rows));
  for (auto _ : state) {
    policy.ActBatch(obs.data(), rows, 73, actions.data());
    benchmark::DoNotOptimize(actions.data());
    benchmark::ClobberMemory();
  }
  SetPerRow(state, rows);
}
BENCHMARK(BM_PolicyActBatch)->Apply(BatchSizes);

// the candidate ActBatch did not take: the hidden layers as Eigen matrix-matrix products into
// preallocated scratch, heads per row as in Forward; "rows!=Act" counts the rows whose action
// differs in any bit from Act on that row
void BM_PolicyEigenGemm(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const Policy policy = Policy::Random(PolicyArch{.obs_dim = 73}, 1);
  const std::vector<NamedTensor> t = policy.Tensors();
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::MatrixXf w1 = Eigen::Map<const RowMajor>(t[0].data.data(), 256, 73);
  const Eigen::MatrixXf w2 = Eigen::Map<const RowMajor>(t[2].data.data(), 256, 256);
  const Eigen::MatrixXf wm = Eigen::Map<const RowMajor>(t[4].data.data(), 2, 256).transpose();
  const Eigen::Map<const Eigen::VectorXf> b1(t[1].data.data(), 256);
  const Eigen::Map<const Eigen::VectorXf> b2(t[3].data.data(), 256);
  const Eigen::Map<const Eigen::Vector2f> bm(t[5].data.data());
  core::Rng rng(7);
  const std::vector<float> obs = RandomObs(rng, 73 * rows);
  const Eigen::Map<const Eigen::MatrixXf> x(obs.data(), 73, rows);
  Eigen::MatrixXf h1(256, rows);
  Eigen::MatrixXf h2(256, rows);
  Eigen::VectorXf h(256);
  std::vector<float> actions(static_cast<std::size_t>(2 * rows));
  const auto relu = [](Eigen::MatrixXf& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i)
      m.data()[i] = m.data()[i] > 0.0F ? m.data()[i] : 0.0F;
  };
  const auto act = [&] {
    h1.colwise() = b1;
    h1.noalias() += w1 * x;
    relu(h1);
    h2.colwise() = b2;
    h2.noalias() += w2 * h1;
    relu(h2);
    for (Eigen::Index r = 0; r < rows; ++r) {
      h = h2.col(r);
      Eigen::Vector2f mean = bm;
      mean.noalias() += wm.transpose() * h;
      actions[static_cast<std::size_t>(2 * r)] = std::tanh(mean[0]);
      actions[static_cast<std::size_t>(2 * r + 1)] = std::tanh(mean[1]);
    }
  };
  act();
  int differing = 0;
  for (int r = 0; r < rows; ++r) {
    std::array<float, 2> a{};
    policy.Act(obs.data() + 73 * r, a.data());
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t i = static_cast<std::size_t>(2 * r) + k;
      if (std::bit_cast<std::uint32_t>(a[k]) != std::bit_cast<std::uint32_t>(actions[i])) {
        ++differing;
        break;
      }
    }
  }
  for (auto _ : state) {
    act();
    benchmark::DoNotOptimize(actions.data());
    benchmark::ClobberMemory();
  }
  SetPerRow(state, rows);
  state.counters["rows!=Act"] = differing;
}
BENCHMARK(BM_PolicyEigenGemm)->Apply(BatchSizes);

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
