// hand-written reference controllers that check each world is solvable by a memoryless policy
// (the figures of docs/SIMULATOR.md); prints a Markdown table. usage: dcada_reference_policies
#include <cmath>
#include <cstdio>
#include <string>

#include "common/config/tables.h"
#include "common/eval/summary.h"

namespace {

namespace config = dcada::config;
namespace eval = dcada::eval;
namespace sim = dcada::sim;

// in the robot's frame: to the goal summary when carrying (warehouse), else towards the nearest
// visible target (RGB slot 0; in warehouse packages only), else ahead with a slight turn,
// turning away when the front LiDAR ray is short
class Reactive final : public eval::Controller {
 public:
  explicit Reactive(int extra) : extra_(extra) {}
  void Act(int /*robot*/, const float* o, float* a) override {
    const int lidar = 4 + extra_;
    const float* rgb = o + lidar + 16;
    if (extra_ == 5 && o[4] > 0.5F) {
      const float n = std::hypot(o[5], o[6]) + 1e-6F;
      a[0] = o[5] / n;
      a[1] = o[6] / n;
    } else if (rgb[0] > 0.0F && (extra_ != 5 || rgb[3] == 1.0F)) {
      a[0] = rgb[2];
      a[1] = rgb[1];
    } else if (o[lidar] < 0.3F) {
      a[0] = 0.0F;
      a[1] = 1.0F;
    } else {
      a[0] = 1.0F;
      a[1] = 0.08F;
    }
  }

 private:
  int extra_;
};

// warehouse only: straight to the goal summary when it gives one, else as reactive
class GoalFollower final : public eval::Controller {
 public:
  void Act(int robot, const float* o, float* a) override {
    if (o[5] == 0.0F && o[6] == 0.0F) {
      reactive_.Act(robot, o, a);
      return;
    }
    const float n = std::hypot(o[5], o[6]) + 1e-6F;
    a[0] = o[5] / n;
    a[1] = o[6] / n;
  }

 private:
  Reactive reactive_{5};
};

void Row(const char* env, const char* level, const char* name, const sim::World& world,
         eval::Controller& controller) {
  const eval::EpisodeSummary s =
      eval::Summarize(eval::RunEpisodes(world, controller, /*seed=*/1000, /*episodes=*/100));
  std::printf("| %s | %s | %s | %.1f | %.2f | %.2f | %.0f |\n", env, level, name, s.reward.mean,
              s.success_rate, s.progress.mean, s.mean_steps);
}

}  // namespace

int main() {
  std::printf("| world | level | controller | reward | success | progress | steps |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|\n");
  for (const sim::EnvKind env :
       {sim::EnvKind::kWarehouse, sim::EnvKind::kSearchRescue, sim::EnvKind::kMapping}) {
    const std::string name(sim::EnvName(env));
    for (const char* level : {"H0", "H3"}) {
      const sim::World world(config::LoadEnvParams(env), config::LoadLevel(level),
                             config::LoadStress("clean"));
      Reactive reactive(sim::ExtraDim(env));
      eval::ZeroController zero;
      Row(name.c_str(), level, "reactive", world, reactive);
      if (env == sim::EnvKind::kWarehouse) {
        GoalFollower follower;
        Row(name.c_str(), level, "goal follower", world, follower);
      }
      Row(name.c_str(), level, "zero action", world, zero);
    }
  }
  return 0;
}
