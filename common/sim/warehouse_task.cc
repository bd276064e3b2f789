// warehouse logistics: fixed shelving, random packages, two drop-off zones near opposing sides
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "common/sim/task.h"

namespace dcada::sim {
namespace {

// the constant of the shaping term 0.01 * sum_i (20 - dist_i) in docs/SIMULATOR.md §Rewards
constexpr double kShapingOffset = 20.0;

class WarehouseTask final : public Task {
 public:
  WarehouseTask(const CommonParams& common, const WarehouseParams& p) : common_(common), p_(p) {}

  void Reset(core::Rng& layout, WorldState* s) const override {
    s->obstacles = p_.shelves;
    // one robot per quadrant with a bounded random perturbation
    internal::SpawnQuadrants(layout, p_.world_size, p_.spawn_jitter, common_.robot_radius, s);
    // packages at random free-space locations, away from shelves, zones and robots
    s->targets.clear();
    for (int k = 0; k < p_.num_packages; ++k) {
      Target t;
      t.kind = TargetKind::kPackage;
      t.radius = p_.package_radius;
      const double m = p_.package_area_margin;
      t.pos = internal::SamplePoint(layout, m, p_.world_size - m, [&](Vec2 pt) {
        if (internal::OverlapsAny(pt, p_.package_radius, s->obstacles, p_.package_clearance)) {
          return false;
        }
        if (p_.packages_avoid_zones &&
            internal::OverlapsAny(pt, p_.package_radius, p_.dropoff_zones, 0.5)) {
          return false;
        }
        if (p_.packages_avoid_robots) {
          for (const auto& r : s->robots) {
            if (Distance(r.pos, pt) < 2.0 * p_.pickup_radius) return false;
          }
        }
        return true;
      });
      s->targets.push_back(t);
    }
    for (const Circle& z : p_.dropoff_zones) {
      Target t;
      t.kind = TargetKind::kDropoff;
      t.pos = {z.x, z.y};
      t.radius = z.r;
      s->targets.push_back(t);
    }
  }

  double Update(EpisodeCounters before, WorldState* s) const override {
    auto& c = s->counters;
    for (auto& robot : s->robots) {
      if (robot.carrying < 0) {
        // pick up the nearest pending package within the pickup radius
        int best = -1;
        double best_d = p_.pickup_radius;
        for (std::size_t k = 0; k < s->targets.size(); ++k) {
          const Target& t = s->targets[k];
          if (t.kind != TargetKind::kPackage || !t.active) continue;
          const double d = Distance(robot.pos, t.pos);
          if (d <= best_d) {
            best_d = d;
            best = static_cast<int>(k);
          }
        }
        if (best >= 0) {
          s->targets[static_cast<std::size_t>(best)].active = false;
          robot.carrying = best;
          ++c.picked_up;
        }
      } else if (InZone(robot.pos)) {
        robot.carrying = -1;
        ++c.delivered;
      }
    }
    double shaping = 0.0;
    for (const auto& robot : s->robots) shaping += kShapingOffset - TargetDistance(*s, robot);
    s->success = c.delivered >= p_.success_delivered;
    return -0.1 + 100.0 * (c.delivered - before.delivered) +
           1.0 * (c.picked_up - before.picked_up) - 10.0 * (c.collisions - before.collisions) +
           0.01 * shaping;
  }

  void Extra(const WorldState& s, int i, float* out) const override {
    const auto& robot = s.robots[static_cast<std::size_t>(i)];
    out[0] = robot.carrying >= 0 ? 1.0F : 0.0F;
    if (p_.extra == WarehouseExtra::kZoneVectors) {
      // the world-frame vector to each drop-off zone over the world size
      for (std::size_t k = 0; k < 2; ++k) {
        const Circle& z = p_.dropoff_zones[k];
        out[1 + 2 * k] = static_cast<float>((z.x - robot.pos.x) / p_.world_size);
        out[2 + 2 * k] = static_cast<float>((z.y - robot.pos.y) / p_.world_size);
      }
      return;
    }
    // goal summary: the robot's current target (the nearest pending package, or the nearest
    // drop-off zone while carrying) relative to the robot, in the robot's frame (as its
    // commands), over the world size; 0 when no package is left
    Vec2 goal{0.0, 0.0};
    if (const std::optional<Vec2> target = SummaryTarget(s, robot)) {
      const Vec2 rel = (*target - robot.pos) * (1.0 / p_.world_size);
      const double c = std::cos(robot.heading);
      const double sn = std::sin(robot.heading);
      goal = {c * rel.x + sn * rel.y, -sn * rel.x + c * rel.y};
    }
    out[1] = static_cast<float>(goal.x);
    out[2] = static_cast<float>(goal.y);
    out[3] = static_cast<float>(std::min(1.0, s.counters.delivered / double(p_.success_delivered)));
    out[4] = internal::TimeFraction(s, common_);
  }

  double Progress(const WorldState& s) const override {
    return std::min(1.0, s.counters.delivered / static_cast<double>(p_.success_delivered));
  }

  std::vector<NamedCounter> Counters(const WorldState& s) const override {
    return {{"delivered", s.counters.delivered},
            {"picked_up", s.counters.picked_up},
            {"collisions", s.counters.collisions},
            {"rejected_moves", s.counters.rejected_moves}};
  }

  double world_size() const override { return p_.world_size; }

 private:
  bool InZone(Vec2 p) const {
    return std::any_of(p_.dropoff_zones.begin(), p_.dropoff_zones.end(), [&](const Circle& z) {
      return Distance(p, {z.x, z.y}) <= z.r;
    });
  }
  Vec2 NearestZone(Vec2 p) const {
    Vec2 best{p_.dropoff_zones[0].x, p_.dropoff_zones[0].y};
    for (const Circle& z : p_.dropoff_zones) {
      if (Distance(p, {z.x, z.y}) < Distance(p, best)) best = {z.x, z.y};
    }
    return best;
  }
  // the nearest relevant target: a pending package, or a drop-off zone when carrying
  std::optional<Vec2> CurrentTarget(const WorldState& s, const RobotState& robot) const {
    if (robot.carrying >= 0) return NearestZone(robot.pos);
    std::optional<Vec2> best;
    for (const Target& t : s.targets) {
      if (t.kind != TargetKind::kPackage || !t.active) continue;
      if (!best || Distance(robot.pos, t.pos) < Distance(robot.pos, *best)) best = t.pos;
    }
    return best;
  }
  // the goal summary's target: the current target, unless it is a package farther away than
  // goal_summary_radius (then the robot has to find one with its sensors)
  std::optional<Vec2> SummaryTarget(const WorldState& s, const RobotState& robot) const {
    std::optional<Vec2> t = CurrentTarget(s, robot);
    if (t && robot.carrying < 0 && Distance(robot.pos, *t) > p_.goal_summary_radius) t.reset();
    return t;
  }
  // distance for the shaping term; with no pending package the term contributes nothing
  double TargetDistance(const WorldState& s, const RobotState& robot) const {
    const std::optional<Vec2> t = CurrentTarget(s, robot);
    return t ? Distance(robot.pos, *t) : kShapingOffset;
  }

  CommonParams common_;
  WarehouseParams p_;
};

}  // namespace

std::unique_ptr<Task> MakeWarehouseTask(const CommonParams& common, const WarehouseParams& p) {
  return std::make_unique<WarehouseTask>(common, p);
}

}  // namespace dcada::sim
