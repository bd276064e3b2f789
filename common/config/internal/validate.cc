#include "common/config/internal/validate.h"

#include <algorithm>

#include "common/config/internal/method_fields.h"

namespace dcada::config::internal {
namespace {

using R = RealRange;

void ValidateCommon(const Checker& c) {
  c.Int("horizon", {1, 1000000});
  c.Real("dt", R::LeftOpen(0.0, 10.0));
  c.Real("max_speed", R::Positive());
  c.Real("robot_radius", R::Positive());
  c.Real("collision_radius", R::Positive());
  c.Real("depth_range", R::Positive());
  c.Real("lidar_noise_std", R::Closed(0.0, 10.0));
  c.Real("depth_noise_std", R::Closed(0.0, 10.0));
  c.Real("rgb_noise_std", R::Closed(0.0, 10.0));
  c.Bool("lidar_sees_robots");
  c.OneOf("action_frame", {"robot", "world"});
  c.Real("heading_min_speed", R::Closed(0.0, 10.0));
  c.Real("move_radius", R::Closed(0.0, 10.0));
  c.OneOf("observed_velocity", {"applied", "commanded"});
  c.Real("lidar_target_radius", R::Closed(0.0, 10.0));
  c.OneOf("time_feature", {"remaining", "elapsed"});
}

void ValidateCircles(const Checker& block, std::string_view field, double world) {
  for (int i = 0; i < block.Size(field); ++i) {
    const Checker c = block.Child(field, i);
    const double x = c.Real("x", R::Closed(0.0, world));
    const double y = c.Real("y", R::Closed(0.0, world));
    const double r = c.Real("r", R::LeftOpen(0.0, world / 2.0));
    if (x - r < 0.0 || x + r > world || y - r < 0.0 || y + r > world) {
      c.FailHere("circle (x, y, r) = (" + RealText(x) + ", " + RealText(y) + ", " + RealText(r) +
                 ") is not inside the " + RealText(world) + " x " + RealText(world) + " world");
    }
  }
}

void ValidateWarehouse(const Checker& w) {
  const double world = w.Real("world_size", R::LeftOpen(0.0, 1000.0));
  ValidateCircles(w, "shelves", world);
  if (w.Size("dropoff_zones") != 2) {
    w.Fail("dropoff_zones",
           std::to_string(w.Size("dropoff_zones")) + " zones given; exactly 2 required");
  }
  ValidateCircles(w, "dropoff_zones", world);
  const std::int64_t packages = w.Int("num_packages", {1, 1000});
  w.Real("pickup_radius", R::LeftOpen(0.0, world));
  w.Real("package_radius", R::LeftOpen(0.0, world / 2.0));
  w.Real("spawn_jitter", R::Closed(0.0, world / 4.0));
  w.Int("success_delivered", {1, packages});
  w.Real("goal_summary_radius", R::LeftOpen(0.0, 2.0 * world));
  w.OneOf("extra", {"goal_summary", "zone_vectors"});
  w.Real("package_area_margin", R::Closed(0.0, world / 2.0));
  w.Real("package_clearance", R::Closed(0.0, world));
  w.Bool("packages_avoid_zones");
  w.Bool("packages_avoid_robots");
}

void ValidateSearchRescue(const Checker& s) {
  const double world = s.Real("world_size", R::LeftOpen(0.0, 1000.0));
  s.Int("num_debris", {0, 1000});
  const double min_radius = s.Real("debris_min_radius", R::LeftOpen(0.0, world / 2.0));
  s.Real("debris_max_radius", R::Closed(min_radius, world / 2.0));
  const std::int64_t victims = s.Int("num_victims", {1, 1000});
  const double detection = s.Real("detection_radius", R::LeftOpen(0.0, world));
  s.Real("rescue_radius", R::LeftOpen(0.0, detection));
  const double health = s.Real("health_initial", R::LeftOpen(0.0, 1e6));
  s.Real("health_decay", R::Closed(0.0, health));
  s.Real("coverage_cell", R::LeftOpen(0.0, world));
  s.Real("spawn_spacing", R::LeftOpen(0.0, world / 2.0));
  s.Real("spawn_jitter", R::Closed(0.0, world / 4.0));
  s.Real("clear_radius", R::Closed(0.0, world / 2.0));
  s.Int("success_rescued", {1, victims});
  s.OneOf("spawn", {"centre", "quadrant"});
  s.Real("debris_area_margin", R::Closed(0.0, world / 2.0));
  s.Bool("debris_disjoint");
  s.Real("victim_area_margin", R::Closed(0.0, world / 2.0));
  s.Real("victim_clearance", R::Closed(0.0, world));
}

void ValidateMapping(const Checker& m) {
  const double world = m.Real("world_size", R::LeftOpen(0.0, 1000.0));
  m.Real("cell_size", R::LeftOpen(0.0, world));
  m.Real("sensing_radius", R::LeftOpen(0.0, world));
  ValidateCircles(m, "obstacles", world);
  m.Real("spawn_spacing", R::LeftOpen(0.0, world / 2.0));
  m.Real("spawn_jitter", R::Closed(0.0, world / 4.0));
  m.Real("success_coverage", R::LeftOpen(0.0, 1.0));
  m.OneOf("spawn", {"centre", "quadrant"});
  m.OneOf("explore", {"disk", "block"});
  m.Bool("coverage_counts_obstacle_cells");
  m.Int("num_random_obstacles", {0, 1000});
  const double min_radius = m.Real("random_obstacle_min_radius", R::Closed(0.0, world / 2.0));
  m.Real("random_obstacle_max_radius", R::Closed(min_radius, world / 2.0));
  m.Int("num_points_of_interest", {0, 64});
  m.Real("poi_radius", R::Closed(0.0, world / 2.0));
  m.Real("random_area_margin", R::Closed(0.0, world / 2.0));
  m.Bool("rgb_sees_teammates");
}

// a non-empty name not seen before
std::string UniqueName(const Checker& entry, std::vector<std::string>* seen) {
  std::string name = entry.String("name");
  if (name.empty()) entry.Fail("name", "must not be empty");
  if (std::find(seen->begin(), seen->end(), name) != seen->end()) {
    entry.Fail("name", "duplicate name '" + name + "'");
  }
  seen->push_back(name);
  return name;
}

}  // namespace

void ValidateEnv(const Checker& env, sim::EnvKind kind) {
  const std::string own(sim::EnvName(kind));
  for (const char* block : {"warehouse", "search_rescue", "mapping"}) {
    if (block != own && env.Has(block)) {
      env.Fail(block, "does not apply to environment '" + own + "'");
    }
  }
  ValidateCommon(env.Child("common"));
  switch (kind) {
    case sim::EnvKind::kWarehouse:
      ValidateWarehouse(env.Child("warehouse"));
      break;
    case sim::EnvKind::kSearchRescue:
      ValidateSearchRescue(env.Child("search_rescue"));
      break;
    case sim::EnvKind::kMapping:
      ValidateMapping(env.Child("mapping"));
      break;
  }
}

void ValidateSuite(const Checker& robot) {
  if (robot.Bool("has_lidar")) {
    robot.Real("lidar_range", R::LeftOpen(0.0, 100.0));
    robot.IntIn("lidar_rays", {8, 16, 24, 32});
  } else {
    const double range = robot.Real("lidar_range", R::Closed(-kInf, kInf), Presence::kOptional);
    if (range != 0.0) {
      robot.Fail("lidar_range", RealText(range) +
                                    " is not allowed when has_lidar is false; "
                                    "allowed: 0");
    }
    const std::int64_t rays = robot.Int("lidar_rays", {-1000000, 1000000}, Presence::kOptional);
    if (rays != 0) {
      robot.Fail("lidar_rays", std::to_string(rays) +
                                   " is not allowed when has_lidar is false; "
                                   "allowed: 0");
    }
  }
  robot.Bool("has_rgb");
  robot.Bool("has_depth");
  robot.Real("fov_deg", R::Open(0.0, 360.0));
}

void ValidateStress(const Checker& stress, Presence presence) {
  stress.Real("noise_std", R::Closed(0.0, 10.0), presence);
  stress.Real("dropout_prob", R::Closed(0.0, 1.0), presence);
  stress.Int("delay_steps", {0, 1000}, presence);
}

void ValidateMethodFields(const Checker& method, const std::string& name, bool complete) {
  const auto& used = UsedFields(CheckedMethod(name));
  const auto uses = [&](std::string_view f) {
    return std::find(used.begin(), used.end(), f) != used.end();
  };
  // fields the method does not read
  for (const MethodField& f : MethodFields()) {
    if (!uses(f.name) && method.Has(f.name)) {
      std::vector<std::string> names(used.begin(), used.end());
      method.Fail(f.name,
                  "does not apply to method '" + name + "'; its fields: " + JoinNames(names));
    }
  }
  const Presence presence = complete ? Presence::kRequired : Presence::kOptional;
  for (const MethodField& f : MethodFields()) {
    if (!uses(f.name)) continue;
    switch (f.type) {
      case FieldType::kInt:
        method.Int(f.name, f.int_range, presence);
        break;
      case FieldType::kReal:
        method.Real(f.name, f.real_range, presence);
        break;
      case FieldType::kBool:
        method.Bool(f.name, presence);
        break;
    }
  }
}

void ValidateLevelTable(const Checker& table) {
  if (table.Size("level") == 0) table.Fail("level", "no levels given");
  std::vector<std::string> seen;
  for (int i = 0; i < table.Size("level"); ++i) {
    const Checker level = table.Child("level", i);
    UniqueName(level, &seen);
    if (level.Size("robot") != sim::kNumRobots) {
      level.Fail("robot", std::to_string(level.Size("robot")) + " robots given; exactly " +
                              std::to_string(sim::kNumRobots) + " required");
    }
    for (int r = 0; r < level.Size("robot"); ++r) ValidateSuite(level.Child("robot", r));
  }
}

void ValidateStressTable(const Checker& table) {
  if (table.Size("stress") == 0) table.Fail("stress", "no stress conditions given");
  std::vector<std::string> seen;
  for (int i = 0; i < table.Size("stress"); ++i) {
    const Checker stress = table.Child("stress", i);
    UniqueName(stress, &seen);
    ValidateStress(stress, Presence::kRequired);
  }
}

void ValidateMethodTable(const Checker& table) {
  std::vector<std::string> methods;
  for (int i = 0; i < table.Size("method"); ++i) {
    const Checker method = table.Child("method", i);
    const std::string name = method.OneOf("name", KnownMethods());
    UniqueName(method, &methods);
    if (method.Has("ablation")) method.Fail("ablation", "not allowed in the method table");
    ValidateMethodFields(method, name, /*complete=*/true);
  }
  std::vector<std::string> ablations;
  for (int i = 0; i < table.Size("ablation"); ++i) {
    const Checker ablation = table.Child("ablation", i);
    UniqueName(ablation, &ablations);
    if (!ablation.Has("method")) {
      // an ablation of every method changes nothing
      if (ablation.Has("overrides")) {
        ablation.Fail("overrides", "not allowed without 'method' (the ablation of every method)");
      }
      continue;
    }
    const std::string method = ablation.OneOf("method", methods);
    const Checker overrides = ablation.Child("overrides");
    for (const char* field : {"name", "ablation"}) {
      if (overrides.Has(field)) overrides.Fail(field, "not allowed in an ablation's overrides");
    }
    ValidateMethodFields(overrides, method, /*complete=*/false);
  }
}

}  // namespace dcada::config::internal
