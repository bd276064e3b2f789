// the worlds built from the shipped configs: layout, determinism, termination, physics, stress
#include "common/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/config/tables.h"
#include "common/sim/stress.h"

namespace dcada::sim {
namespace {

constexpr EnvKind kEnvs[] = {EnvKind::kWarehouse, EnvKind::kSearchRescue, EnvKind::kMapping};
const char* const kLevels[] = {"H0", "H1", "H2", "H3"};

World MakeWorld(EnvKind env, const char* level, const char* stress = "clean") {
  return World(config::LoadEnvParams(env), config::LoadLevel(level), config::LoadStress(stress));
}

JointAction RandomActions(core::Rng& rng) {
  JointAction a{};
  for (auto& act : a) {
    for (float& v : act) v = static_cast<float>(rng.Uniform(-1.0, 1.0));
  }
  return a;
}

// an episode's full trace: every observation byte and every reward
struct Trace {
  std::vector<float> obs;
  std::vector<double> rewards;
  int steps = 0;
};

Trace RunTrace(const World& w, std::uint64_t seed, std::uint64_t action_seed, int max_steps = 500) {
  Trace tr;
  WorldState s;
  w.Reset(seed, &s);
  core::Rng actions(action_seed);
  tr.obs = s.obs;
  while (!s.done && s.t < max_steps) {
    const StepResult r = w.Step(RandomActions(actions), &s);
    tr.rewards.push_back(r.reward);
    if (!r.done) tr.obs.insert(tr.obs.end(), s.obs.begin(), s.obs.end());
  }
  tr.steps = s.t;
  return tr;
}

bool BitEqual(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(WorldTest, DimensionsPerEnvironmentAndLevel) {
  const int expected[] = {73, 71, 70};
  for (int e = 0; e < 3; ++e) {
    for (const char* level : kLevels) {
      const World w = MakeWorld(kEnvs[e], level);
      EXPECT_EQ(w.obs_dim(), expected[e]);
      WorldState s;
      w.Reset(1, &s);
      EXPECT_EQ(s.obs.size(), static_cast<std::size_t>(4 * expected[e])) << level;
      const ObsLayout& l = w.layout();
      EXPECT_EQ(l.lidar_offset(), 4 + ExtraDim(kEnvs[e]));
      EXPECT_EQ(l.rgb_offset(), l.lidar_offset() + 16);
      EXPECT_EQ(l.depth_offset(), l.rgb_offset() + 32);
      EXPECT_EQ(l.dim(), l.depth_offset() + 16);
    }
  }
}

TEST(WorldTest, FillValuesForMissingModalitiesAtEveryStep) {
  for (EnvKind env : kEnvs) {
    for (const char* level : kLevels) {
      const World w = MakeWorld(env, level);
      const ObsLayout& l = w.layout();
      WorldState s;
      w.Reset(7, &s);
      core::Rng rng(3);
      for (int t = 0; t < 60 && !s.done; ++t) {
        for (int i = 0; i < kNumRobots; ++i) {
          const SensorSuite& suite = w.sensors()[static_cast<std::size_t>(i)];
          const float* o = w.Observation(s, i);
          for (int k = 0; k < kLidarOut && !suite.has_lidar; ++k) {
            ASSERT_EQ(o[l.lidar_offset() + k], 1.0F) << level << " R" << i + 1;
          }
          for (int k = 0; k < kRgbOut && !suite.has_rgb; ++k) {
            ASSERT_EQ(o[l.rgb_offset() + k], 0.0F) << level << " R" << i + 1;
          }
          for (int k = 0; k < kDepthOut && !suite.has_depth; ++k) {
            ASSERT_EQ(o[l.depth_offset() + k], 1.0F) << level << " R" << i + 1;
          }
        }
        w.Step(RandomActions(rng), &s);
      }
    }
  }
}

TEST(WorldTest, SameSeedIsBitIdenticalAndAnotherSeedDiffers) {
  for (EnvKind env : kEnvs) {
    const World w = MakeWorld(env, "H2", "combined");
    const Trace a = RunTrace(w, 11, 5);
    const Trace b = RunTrace(w, 11, 5);
    EXPECT_TRUE(BitEqual(a.obs, b.obs)) << EnvName(env);
    EXPECT_EQ(a.rewards, b.rewards);
    const Trace c = RunTrace(w, 12, 5);
    EXPECT_FALSE(BitEqual(a.obs, c.obs)) << EnvName(env);
    // already the first observations differ: another seed is another layout and noise
    const std::size_t frame = static_cast<std::size_t>(4 * w.obs_dim());
    EXPECT_NE(std::memcmp(a.obs.data(), c.obs.data(), frame * sizeof(float)), 0);
  }
}

TEST(WorldTest, NoNanOrInfInAnyObservation) {
  const char* const stresses[] = {"clean", "noise", "dropout", "delay", "combined"};
  for (EnvKind env : kEnvs) {
    for (const char* level : kLevels) {
      for (const char* stress : stresses) {
        const World w = MakeWorld(env, level, stress);
        for (std::uint64_t ep = 0; ep < 2; ++ep) {
          const Trace tr = RunTrace(w, core::EpisodeSeed(99, ep), ep + 1);
          for (float v : tr.obs) ASSERT_TRUE(std::isfinite(v)) << EnvName(env) << level << stress;
          for (double r : tr.rewards) ASSERT_TRUE(std::isfinite(r));
        }
      }
    }
  }
}

TEST(WorldTest, SuccessEndsTheEpisodeOnTheStepItIsMet) {
  // the same episode in a world that cannot succeed tells the step coverage first reaches 0.2
  EnvParams never = config::LoadEnvParams(EnvKind::kMapping);
  never.mapping.success_coverage = 1.5;
  EnvParams easy = never;
  easy.mapping.success_coverage = 0.2;
  const TeamSensors team = config::LoadLevel("H0");
  const StressParams clean = config::LoadStress("clean");
  const World wn(never, team, clean);
  const World we(easy, team, clean);
  WorldState sn, se;
  wn.Reset(3, &sn);
  we.Reset(3, &se);
  // the robots drive straight ahead, outwards from the start formation along the diagonals
  for (WorldState* s : {&sn, &se}) {
    for (int i = 0; i < kNumRobots; ++i) {
      s->robots[static_cast<std::size_t>(i)].heading = -2.356194 + 1.570796 * i;
    }
  }
  JointAction a{};
  a.fill({1.0F, 0.0F});
  int first = -1;
  for (int t = 1; t <= 500; ++t) {
    wn.Step(a, &sn);
    if (first < 0 && sn.counters.coverage >= 0.2) first = t;
    if (!se.done) {
      const StepResult r = we.Step(a, &se);
      EXPECT_EQ(r.done, first == t) << t;
      EXPECT_EQ(r.success, first == t) << t;
    }
  }
  ASSERT_GT(first, 0);
  EXPECT_EQ(se.t, first);
  EXPECT_TRUE(se.success);
  EXPECT_THROW(we.Step(JointAction{}, &se), std::logic_error);
  // without success the episode runs to the horizon
  EXPECT_EQ(sn.t, 500);
  EXPECT_TRUE(sn.done);
  EXPECT_FALSE(sn.success);
}

TEST(WorldTest, MoveIntoObstacleIsRejected) {
  const World w = MakeWorld(EnvKind::kMapping, "H0");
  WorldState s;
  w.Reset(1, &s);
  // the pillar at (6, 10) radius 1; robot radius 0.25: standing at x = 4.7 is free, x = 4.8
  // would overlap
  s.robots[0].pos = {4.7, 10.0};
  s.robots[0].heading = 0.0;  // facing +x: the body-frame command (1, 0) moves along +x
  JointAction a{};
  a[0] = {1.0F, 0.0F};
  w.Step(a, &s);
  EXPECT_EQ(s.robots[0].pos, (Vec2{4.7, 10.0}));
  EXPECT_EQ(s.robots[0].vel, (Vec2{0.0, 0.0}));
  EXPECT_EQ(s.counters.rejected_moves, 1);
  // the rejected move still turned the robot to its direction of motion (+x)
  EXPECT_EQ(s.robots[0].heading, 0.0);
  // a free move goes through with velocity = R(heading) * action * max_speed: (-1, 0.5) in the
  // frame of a robot facing +x is (-1, 0.5) in the world; the robot then faces that way
  a[0] = {-1.0F, 0.5F};
  w.Step(a, &s);
  EXPECT_NEAR(s.robots[0].pos.x, 4.6, 1e-12);
  EXPECT_NEAR(s.robots[0].pos.y, 10.05, 1e-12);
  EXPECT_NEAR(s.robots[0].vel.x, -1.0, 1e-9);
  EXPECT_NEAR(s.robots[0].heading, std::atan2(0.5, -1.0), 1e-12);
  EXPECT_EQ(s.counters.rejected_moves, 1);
  // now facing (-1, 0.5): the command "straight ahead" keeps that direction
  a[0] = {1.0F, 0.0F};
  w.Step(a, &s);
  EXPECT_NEAR(s.robots[0].pos.x, 4.6 - 0.1 / std::sqrt(1.25), 1e-9);
  EXPECT_NEAR(s.robots[0].pos.y, 10.05 + 0.05 / std::sqrt(1.25), 1e-9);
}

TEST(WorldTest, PositionsAndActionsAreClipped) {
  const World w = MakeWorld(EnvKind::kMapping, "H0");
  WorldState s;
  w.Reset(1, &s);
  s.robots[1].pos = {19.7, 0.3};
  s.robots[1].heading = 0.0;
  JointAction a{};
  a[1] = {5.0F, -5.0F};  // clipped to (1, -1)
  w.Step(a, &s);
  EXPECT_DOUBLE_EQ(s.robots[1].pos.x, 19.75);
  EXPECT_DOUBLE_EQ(s.robots[1].pos.y, 0.25);
}

TEST(WorldTest, CollisionEventsCountContactOnsets) {
  const World w = MakeWorld(EnvKind::kMapping, "H0");
  WorldState s;
  w.Reset(1, &s);
  s.robots[0].pos = {3.0, 3.0};
  s.robots[1].pos = {3.6, 3.0};
  s.robots[2].pos = {17.0, 3.0};
  s.robots[3].pos = {3.0, 17.0};
  for (auto& r : s.robots) r.heading = 0.0;
  s.robots[1].heading = 3.141592653589793;  // robot 1 faces robot 0
  JointAction forward{}, backward{};
  forward[1] = {1.0F, 0.0F};
  backward[1] = {-1.0F, 0.0F};  // reversing keeps a robot facing the other way round
  w.Step(forward, &s);          // 0.6 -> 0.5: not closer than 0.5 yet
  EXPECT_EQ(s.counters.collisions, 0);
  w.Step(forward, &s);  // 0.4: contact begins
  EXPECT_EQ(s.counters.collisions, 1);
  w.Step(JointAction{}, &s);  // staying in contact is one event
  EXPECT_EQ(s.counters.collisions, 1);
  w.Step(backward, &s);  // 0.5: apart (robot 1 now faces away from robot 0)
  EXPECT_NEAR(s.robots[1].pos.x, 3.5, 1e-9);
  w.Step(backward, &s);  // backwards again: towards robot 0, 0.4: a new event
  EXPECT_NEAR(s.robots[1].pos.x, 3.4, 1e-9);
  EXPECT_EQ(s.counters.collisions, 2);
}

// a stress condition without noise so that its observations can be compared with clean ones
StressParams Stress(double noise, double dropout, int delay) {
  StressParams p;
  p.name = "test";
  p.noise_std = noise;
  p.dropout_prob = dropout;
  p.delay_steps = delay;
  return p;
}

TEST(StressTest, DelayIsExactlyTwoSteps) {
  const EnvParams env = config::LoadEnvParams(EnvKind::kSearchRescue);
  const TeamSensors team = config::LoadLevel("H1");
  const World clean(env, team, Stress(0, 0, 0));
  const World delayed(env, team, config::LoadStress("delay"));
  ASSERT_EQ(delayed.stress().delay_steps, 2);
  ASSERT_EQ(delayed.stress().noise_std, 0.0);
  const Trace c = RunTrace(clean, 5, 9, 60);
  const Trace d = RunTrace(delayed, 5, 9, 60);
  const std::size_t frame = static_cast<std::size_t>(4 * clean.obs_dim());
  bool any_difference = false;
  for (std::size_t t = 0; t * frame < d.obs.size(); ++t) {
    const std::size_t src = t < 2 ? 0 : t - 2;
    EXPECT_EQ(std::memcmp(&d.obs[t * frame], &c.obs[src * frame], frame * sizeof(float)), 0) << t;
    any_difference |= std::memcmp(&d.obs[t * frame], &c.obs[t * frame], frame * sizeof(float)) != 0;
  }
  EXPECT_TRUE(any_difference);
  EXPECT_EQ(c.rewards, d.rewards);  // the same actions: stress changes what robots see only
}

TEST(StressTest, DropoutZeroesFeaturesAtTheConfiguredRate) {
  // directly: 10% of 200000 features, within 5 standard deviations
  const StressParams p = config::LoadStress("dropout");
  ASSERT_DOUBLE_EQ(p.dropout_prob, 0.10);
  constexpr int kDim = 1000;
  std::vector<float> ones(kDim, 1.0F), out(kDim);
  DelayLine line;
  ResetDelay(p, ones.data(), kDim, &line);
  core::Rng rng(4);
  double zeros = 0;
  const int reps = 200;
  for (int r = 0; r < reps; ++r) {
    ApplyStress(p, ones.data(), kDim, &line, rng, out.data());
    for (float v : out) zeros += v == 0.0F ? 1.0 : 0.0;
  }
  const double n = kDim * reps;
  EXPECT_NEAR(zeros / n, 0.10, 5.0 * std::sqrt(0.1 * 0.9 / n));
  // in a world every feature is either the clean value or zero
  const EnvParams env = config::LoadEnvParams(EnvKind::kWarehouse);
  const TeamSensors team = config::LoadLevel("H0");
  const Trace c = RunTrace(World(env, team, Stress(0, 0, 0)), 2, 3, 40);
  const Trace d = RunTrace(World(env, team, p), 2, 3, 40);
  ASSERT_EQ(c.obs.size(), d.obs.size());
  long dropped = 0;
  for (std::size_t k = 0; k < c.obs.size(); ++k) {
    ASSERT_TRUE(d.obs[k] == c.obs[k] || d.obs[k] == 0.0F) << k;
    dropped += (d.obs[k] == 0.0F && c.obs[k] != 0.0F) ? 1 : 0;
  }
  EXPECT_GT(dropped, 0);
}

TEST(StressTest, GaussianNoiseHasTheConfiguredScale) {
  const StressParams p = config::LoadStress("noise");
  const EnvParams env = config::LoadEnvParams(EnvKind::kMapping);
  const TeamSensors team = config::LoadLevel("H0");
  const Trace c = RunTrace(World(env, team, Stress(0, 0, 0)), 2, 3, 100);
  const Trace d = RunTrace(World(env, team, p), 2, 3, 100);
  double ss = 0;
  for (std::size_t k = 0; k < c.obs.size(); ++k)
    ss += (d.obs[k] - c.obs[k]) * (d.obs[k] - c.obs[k]);
  const double n = static_cast<double>(c.obs.size());
  EXPECT_NEAR(std::sqrt(ss / n), p.noise_std, 5.0 * p.noise_std / std::sqrt(2.0 * n));
}

}  // namespace
}  // namespace dcada::sim
