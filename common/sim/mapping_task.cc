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
    // cells whose centre lies inside an obstacle cannot be explored and are not counted
    explorable_.assign(static_cast<std::size_t>(n_ * n_), 1);
    for (int cy = 0; cy < n_; ++cy) {
      for (int cx = 0; cx < n_; ++cx) {
        if (internal::OverlapsAny(CellCentre(cx, cy), 0.0, p_.obstacles, 0.0)) {
          explorable_[static_cast<std::size_t>(cy * n_ + cx)] = 0;
        }
      }
    }
    num_explorable_ = static_cast<int>(std::count(explorable_.begin(), explorable_.end(), 1));
  }

  void Reset(core::Rng& layout, WorldState* s) const override {
    s->obstacles = p_.obstacles;
    s->targets.clear();
    const Vec2 centre{p_.world_size / 2.0, p_.world_size / 2.0};
    internal::SpawnFormation(layout, centre, p_.spawn_spacing, p_.spawn_jitter, s);
    // unexplorable cells are pre-marked so that they never count as newly explored
    s->grid.assign(explorable_.size(), 0);
    for (std::size_t k = 0; k < explorable_.size(); ++k) s->grid[k] = explorable_[k] == 0 ? 1 : 0;
    s->grid_explored = 0;
    s->grid_explorable = num_explorable_;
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
    out[1] = internal::TimeRemaining(s, common_.horizon);
  }

  double Progress(const WorldState& s) const override { return s.counters.coverage; }

  std::vector<NamedCounter> Counters(const WorldState& s) const override {
    return {{"coverage", s.counters.coverage},
            {"explored_cells", s.grid_explored},
            {"collisions", s.counters.collisions},
            {"rejected_moves", s.counters.rejected_moves}};
  }

  bool RgbSeesTeammates() const override { return true; }
  double world_size() const override { return p_.world_size; }

 private:
  Vec2 CellCentre(int cx, int cy) const {
    return {(cx + 0.5) * p_.cell_size, (cy + 0.5) * p_.cell_size};
  }

  void Explore(WorldState* s) const {
    const double r2 = p_.sensing_radius * p_.sensing_radius;
    const int reach = static_cast<int>(std::ceil(p_.sensing_radius / p_.cell_size));
    for (const auto& robot : s->robots) {
      const int rx = static_cast<int>(robot.pos.x / p_.cell_size);
      const int ry = static_cast<int>(robot.pos.y / p_.cell_size);
      for (int cy = std::max(0, ry - reach); cy <= std::min(n_ - 1, ry + reach); ++cy) {
        for (int cx = std::max(0, rx - reach); cx <= std::min(n_ - 1, rx + reach); ++cx) {
          auto& cell = s->grid[static_cast<std::size_t>(cy * n_ + cx)];
          if (cell == 0 && (CellCentre(cx, cy) - robot.pos).SquaredNorm() <= r2) {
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
  std::vector<std::uint8_t> explorable_;
  int num_explorable_ = 0;
};

}  // namespace

std::unique_ptr<Task> MakeMappingTask(const CommonParams& common, const MappingParams& p) {
  return std::make_unique<MappingTask>(common, p);
}

}  // namespace dcada::sim
