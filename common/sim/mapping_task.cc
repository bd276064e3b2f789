// collaborative mapping: cells within the sensing radius of a robot become explored
#include <algorithm>
#include <cmath>

#include "common/sim/task.h"

namespace dcada::sim {

namespace {

class MappingTask final : public Task {
 public:
  MappingTask(const CommonParams& common, const MappingParams& p)
      : common_(common), p_(p), n_(static_cast<int>(std::lround(p.world_size / p.cell_size))) {
    explorable_ = Explorable(p_.obstacles);
  }

  void Reset(core::Rng& layout, WorldState* s) const override {
    // the fixed pillars, then the episode's random obstacles and points of interest
    s->obstacles = p_.obstacles;
    const double lo = p_.random_area_margin;
    const double hi = p_.world_size - p_.random_area_margin;
    for (int k = 0; k < p_.num_random_obstacles; ++k) {
      const Vec2 c{layout.Uniform(lo, hi), layout.Uniform(lo, hi)};
      const double r = layout.Uniform(p_.random_obstacle_min_radius, p_.random_obstacle_max_radius);
      s->obstacles.push_back({c.x, c.y, r});
    }
    s->targets.clear();
    for (int k = 0; k < p_.num_points_of_interest; ++k) {
      Target t;
      t.kind = TargetKind::kPointOfInterest;
      t.radius = p_.poi_radius;
      t.pos = {layout.Uniform(lo, hi), layout.Uniform(lo, hi)};
      s->targets.push_back(t);
    }
    if (p_.spawn == Spawn::kCentre) {
      const Vec2 centre{p_.world_size / 2.0, p_.world_size / 2.0};
      internal::SpawnFormation(layout, centre, p_.spawn_spacing, p_.spawn_jitter, s);
    } else {
      internal::SpawnQuadrants(layout, p_.world_size, p_.spawn_jitter, common_.robot_radius, s);
    }
    // unexplorable cells are pre-marked so that they never count as newly explored
    const bool per_episode = p_.num_random_obstacles > 0 && !p_.coverage_counts_obstacle_cells;
    const std::vector<std::uint8_t> episode_mask =
        per_episode ? Explorable(s->obstacles) : std::vector<std::uint8_t>();
    const std::vector<std::uint8_t>& mask = episode_mask.empty() ? explorable_ : episode_mask;
    s->grid.assign(mask.size(), 0);
    for (std::size_t k = 0; k < mask.size(); ++k) s->grid[k] = mask[k] == 0 ? 1 : 0;
    s->grid_explored = 0;
    s->grid_explorable = static_cast<int>(std::count(mask.begin(), mask.end(), 1));
    Explore(s);
  }

  double Update(EpisodeCounters before, WorldState* s) const override {
    Explore(s);
    const auto& c = s->counters;
    Vec2 centroid{0.0, 0.0};
    for (const auto& robot : s->robots) centroid = centroid + robot.pos * (1.0 / kNumRobots);
    double spread = 0.0;
    for (const auto& robot : s->robots) spread += Distance(robot.pos, centroid) / kNumRobots;
    s->success = c.coverage >= p_.success_coverage;
    return -0.1 + 10.0 * c.coverage + 50.0 * (c.coverage - before.coverage) + 0.5 * spread;
  }

  void Extra(const WorldState& s, int /*robot*/, float* out) const override {
    out[0] = static_cast<float>(s.counters.coverage);
    out[1] = internal::TimeFraction(s, common_);
  }

  double Progress(const WorldState& s) const override { return s.counters.coverage; }

  std::vector<NamedCounter> Counters(const WorldState& s) const override {
    return {{"coverage", s.counters.coverage},
            {"explored_cells", s.grid_explored},
            {"collisions", s.counters.collisions},
            {"rejected_moves", s.counters.rejected_moves}};
  }

  bool RgbSeesTeammates() const override { return p_.rgb_sees_teammates; }
  double world_size() const override { return p_.world_size; }

 private:
  Vec2 CellCentre(int cx, int cy) const {
    return {(cx + 0.5) * p_.cell_size, (cy + 0.5) * p_.cell_size};
  }

  // 1 for the cells that count towards coverage: all of them, or those whose centre lies
  // outside every obstacle
  std::vector<std::uint8_t> Explorable(const std::vector<Circle>& obstacles) const {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(n_ * n_), 1);
    if (p_.coverage_counts_obstacle_cells) return mask;
    for (int cy = 0; cy < n_; ++cy) {
      for (int cx = 0; cx < n_; ++cx) {
        if (internal::OverlapsAny(CellCentre(cx, cy), 0.0, obstacles, 0.0)) {
          mask[static_cast<std::size_t>(cy * n_ + cx)] = 0;
        }
      }
    }
    return mask;
  }

  void Explore(WorldState* s) const {
    const double r2 = p_.sensing_radius * p_.sensing_radius;
    const int reach = p_.explore_block
                          ? static_cast<int>(std::lround(p_.sensing_radius / p_.cell_size))
                          : static_cast<int>(std::ceil(p_.sensing_radius / p_.cell_size));
    for (const auto& robot : s->robots) {
      // the robot's own cell (a robot on the upper bound is in the last cell)
      const int rx = std::min(n_ - 1, static_cast<int>(robot.pos.x / p_.cell_size));
      const int ry = std::min(n_ - 1, static_cast<int>(robot.pos.y / p_.cell_size));
      for (int cy = std::max(0, ry - reach); cy <= std::min(n_ - 1, ry + reach); ++cy) {
        for (int cx = std::max(0, rx - reach); cx <= std::min(n_ - 1, rx + reach); ++cx) {
          auto& cell = s->grid[static_cast<std::size_t>(cy * n_ + cx)];
          if (cell == 0 &&
              (p_.explore_block || (CellCentre(cx, cy) - robot.pos).SquaredNorm() <= r2)) {
            cell = 1;
            ++s->grid_explored;
          }
        }
      }
    }
    s->counters.coverage = s->grid_explored / static_cast<double>(s->grid_explorable);
  }

  CommonParams common_;
  MappingParams p_;
  int n_;
  std::vector<std::uint8_t> explorable_;  ///< the mask of the fixed obstacles
};

}  // namespace

std::unique_ptr<Task> MakeMappingTask(const CommonParams& common, const MappingParams& p) {
  return std::make_unique<MappingTask>(common, p);
}

}  // namespace dcada::sim
