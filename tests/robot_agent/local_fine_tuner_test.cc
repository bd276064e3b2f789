// local fine-tuning: the REINFORCE gradient through the frozen policy into the transform
#include "robot_agent/local_fine_tuner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/core/rng.h"

namespace dcada::robot {
namespace {

constexpr int kObs = 6;

// a tiny policy with full-scale heads, so that every path carries gradient
nn::Policy TinyPolicy() {
  nn::PolicyArch arch;
  arch.obs_dim = kObs;
  arch.hidden = 8;
  nn::Mlp mlp({kObs, 8, 8, 4});
  core::Rng rng(11);
  mlp.InitGlorot(rng, 1.0F);
  return mlp.ToPolicy(arch);
}

// a transform with a random non-zero phi (at phi = 0 only b_d has a gradient)
nn::Transform RandomTransform(std::uint64_t seed) {
  nn::Transform t(kObs);
  core::Rng rng(seed);
  for (Eigen::Index k = 0; k < t.num_params(); ++k) {
    t.mutable_params()[k] = static_cast<float>(0.3 * rng.Normal());
  }
  return t;
}

void RecordSteps(LocalFineTuner* tuner, int steps, std::uint64_t seed) {
  core::Rng rng(seed);
  std::vector<float> o(kObs);
  for (int t = 0; t < steps; ++t) {
    for (float& v : o) v = static_cast<float>(rng.Uniform(-1.0, 1.0));
    const Eigen::Vector2f u(static_cast<float>(rng.Normal()), static_cast<float>(rng.Normal()));
    tuner->Record(o.data(), u);
  }
}

TEST(LocalFineTunerTest, GradientMatchesFiniteDifferences) {
  const nn::Policy policy = TinyPolicy();
  for (const double advantage : {1.7, 0.0, -0.6}) {
    nn::Transform transform = RandomTransform(5);
    FineTuneParams params;
    params.entropy_coef = 0.05;
    LocalFineTuner tuner(policy, transform.num_params(), params);
    RecordSteps(&tuner, 5, 9);
    ASSERT_EQ(tuner.size(), 5);

    Eigen::VectorXf grad;
    const double loss = tuner.Gradient(transform, advantage, &grad);
    EXPECT_EQ(loss, tuner.Loss(transform, advantage));
    ASSERT_EQ(grad.size(), transform.num_params());

    // central differences over every parameter
    const float h = 1e-3F;
    std::vector<double> fd(static_cast<std::size_t>(grad.size()));
    for (Eigen::Index k = 0; k < grad.size(); ++k) {
      const float keep = transform.params()[k];
      transform.mutable_params()[k] = keep + h;
      const double up = tuner.Loss(transform, advantage);
      transform.mutable_params()[k] = keep - h;
      const double down = tuner.Loss(transform, advantage);
      transform.mutable_params()[k] = keep;
      fd[static_cast<std::size_t>(k)] = (up - down) / (2.0 * h);
    }
    // plain loops in double (Eigen's AVX-512 reductions trip a GCC 12 false warning)
    double dot = 0.0, gg = 0.0, ff = 0.0, err = 0.0;
    for (Eigen::Index k = 0; k < grad.size(); ++k) {
      const double g = grad[k];
      const double f = fd[static_cast<std::size_t>(k)];
      dot += g * f;
      gg += g * g;
      ff += f * f;
      err += (g - f) * (g - f);
    }
    EXPECT_GT(std::sqrt(gg), 1e-3) << "advantage " << advantage;
    EXPECT_GT(dot / std::sqrt(gg * ff), 0.999) << "advantage " << advantage;
    EXPECT_LT(std::sqrt(err / ff), 0.02) << "advantage " << advantage;
  }
}

TEST(LocalFineTunerTest, AdamStepLowersTheLossAndLeavesThePolicyAlone) {
  const nn::Policy policy = TinyPolicy();
  nn::Transform transform = RandomTransform(6);
  FineTuneParams params;
  params.learning_rate = 1e-4F;
  params.grad_steps = 2;
  LocalFineTuner tuner(policy, transform.num_params(), params);
  RecordSteps(&tuner, 8, 10);
  const Eigen::VectorXf before = transform.params();
  const double loss_before = tuner.Loss(transform, 1.0);
  EXPECT_EQ(tuner.Update(&transform, 1.0), 2);
  EXPECT_EQ(tuner.adam().step_count(), 2);
  EXPECT_NE(transform.params(), before);
  EXPECT_LT(tuner.Loss(transform, 1.0), loss_before);
  EXPECT_EQ(policy, TinyPolicy());
}

TEST(LocalFineTunerTest, AtZeroPhiOnlyTheOutputBiasMoves) {
  const nn::Policy policy = TinyPolicy();
  nn::Transform transform(kObs);
  LocalFineTuner tuner(policy, transform.num_params(), FineTuneParams{});
  RecordSteps(&tuner, 4, 12);
  Eigen::VectorXf grad;
  tuner.Gradient(transform, 2.0, &grad);
  const Eigen::Index bd = transform.num_params() - kObs;
  EXPECT_GT(grad.tail(kObs).norm(), 0.0F);
  EXPECT_EQ(grad.head(bd).norm(), 0.0F);
  tuner.Clear();
  EXPECT_EQ(tuner.size(), 0);
  tuner.Gradient(transform, 2.0, &grad);
  EXPECT_EQ(grad.norm(), 0.0F);
}

}  // namespace
}  // namespace dcada::robot
