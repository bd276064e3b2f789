// search and rescue: random debris, victims whose health decays, found and rescued events
#include <algorithm>
#include <cmath>

#include "common/sim/task.h"

namespace dcada::sim {
namespace {

class SearchRescueTask final : public Task {
 public:
  SearchRescueTask(const CommonParams& common, const SearchRescueParams& p)
      : common_(common),
        p_(p),
        coarse_n_(static_cast<int>(std::ceil(p.world_size / p.coverage_cell))) {}

  void Reset(core::Rng& layout, WorldState* s) const override {
    // robots enter together (a 2x2 formation at the centre with a small perturbation), or one
    // per quadrant once the debris is placed
    const Vec2 centre{p_.world_size / 2.0, p_.world_size / 2.0};
    const bool at_centre = p_.spawn == Spawn::kCentre;
    if (at_centre) internal::SpawnFormation(layout, centre, p_.spawn_spacing, p_.spawn_jitter, s);
    // randomly placed debris, keeping the entry area clear and debris disjoint (where asked)
    s->obstacles.clear();
    for (int k = 0; k < p_.num_debris; ++k) {
      const double r = layout.Uniform(p_.debris_min_radius, p_.debris_max_radius);
      const double lo = p_.debris_area_margin > 0.0 ? p_.debris_area_margin : r;
      const Vec2 c = internal::SamplePoint(layout, lo, p_.world_size - lo, [&](Vec2 pt) {
        return (p_.clear_radius <= 0.0 || Distance(pt, centre) > p_.clear_radius + r) &&
               (!p_.debris_disjoint || !internal::OverlapsAny(pt, r, s->obstacles, 0.2));
      });
      s->obstacles.push_back({c.x, c.y, r});
    }
    if (!at_centre) {
      internal::SpawnQuadrants(layout, p_.world_size, p_.spawn_jitter, common_.robot_radius, s);
    }
    // victims at random collision-free locations (outside the initial detection range of a
    // team that starts at the centre)
    s->targets.clear();
    const double m = p_.victim_area_margin;
    for (int k = 0; k < p_.num_victims; ++k) {
      Target t;
      t.kind = TargetKind::kVictim;
      t.radius = 0.2;
      t.health = p_.health_initial;
      t.pos = internal::SamplePoint(layout, m, p_.world_size - m, [&](Vec2 pt) {
        return (!at_centre ||
                Distance(pt, centre) > p_.detection_radius + p_.spawn_spacing + 1.0) &&
               !internal::OverlapsAny(pt, t.radius, s->obstacles, p_.victim_clearance);
      });
      s->targets.push_back(t);
    }
    s->grid.assign(static_cast<std::size_t>(coarse_n_ * coarse_n_), 0);
    s->grid_explored = 0;
    s->grid_explorable = coarse_n_ * coarse_n_;
    MarkCoverage(s);
  }

  double Update(EpisodeCounters before, WorldState* s) const override {
    auto& c = s->counters;
    double health_bonus = 0.0;
    for (Target& v : s->targets) {
      if (!v.active) continue;
      v.health = std::max(0.0, v.health - p_.health_decay);
      double nearest = 1e300;
      for (const auto& robot : s->robots) nearest = std::min(nearest, Distance(robot.pos, v.pos));
      if (!v.found && nearest <= p_.detection_radius) {
        v.found = true;
        ++c.found;
      }
      if (nearest <= p_.rescue_radius) {
        v.active = false;
        ++c.rescued;
        health_bonus += v.health;
      }
    }
    c.health_rescued += health_bonus;
    MarkCoverage(s);
    s->success = c.rescued >= p_.success_rescued;
    return -0.1 + 5.0 * (c.found - before.found) + 20.0 * (c.rescued - before.rescued) +
           0.1 * health_bonus + 0.5 * c.coverage;
  }

  void Extra(const WorldState& s, int /*robot*/, float* out) const override {
    out[0] = static_cast<float>(s.counters.found) / static_cast<float>(p_.num_victims);
    out[1] = static_cast<float>(Progress(s));
    out[2] = internal::TimeFraction(s, common_);
  }

  double Progress(const WorldState& s) const override {
    return std::min(1.0, s.counters.rescued / static_cast<double>(p_.success_rescued));
  }

  std::vector<NamedCounter> Counters(const WorldState& s) const override {
    return {{"found", s.counters.found},
            {"rescued", s.counters.rescued},
            {"health_rescued", s.counters.health_rescued},
            {"coverage", s.counters.coverage},
            {"collisions", s.counters.collisions},
            {"rejected_moves", s.counters.rejected_moves}};
  }

  double world_size() const override { return p_.world_size; }

 private:
  // coarse coverage: cells of the coverage grid that a robot has stood in
  void MarkCoverage(WorldState* s) const {
    for (const auto& robot : s->robots) {
      const int cx = std::clamp(static_cast<int>(robot.pos.x / p_.coverage_cell), 0, coarse_n_ - 1);
      const int cy = std::clamp(static_cast<int>(robot.pos.y / p_.coverage_cell), 0, coarse_n_ - 1);
      auto& cell = s->grid[static_cast<std::size_t>(cy * coarse_n_ + cx)];
      if (cell == 0) {
        cell = 1;
        ++s->grid_explored;
      }
    }
    s->counters.coverage = s->grid_explored / static_cast<double>(s->grid_explorable);
  }

  CommonParams common_;
  SearchRescueParams p_;
  int coarse_n_;
};

}  // namespace

std::unique_ptr<Task> MakeSearchRescueTask(const CommonParams& common,
                                           const SearchRescueParams& p) {
  return std::make_unique<SearchRescueTask>(common, p);
}

}  // namespace dcada::sim
