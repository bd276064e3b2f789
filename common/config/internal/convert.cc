#include "common/config/internal/convert.h"

#include <algorithm>

#include "common/config/internal/method_fields.h"

namespace dcada::config::internal {
namespace {

template <class Repeated>
std::vector<sim::Circle> CirclesFromProto(const Repeated& list) {
  std::vector<sim::Circle> circles;
  for (const schema::CircleProto& c : list) circles.push_back({c.x(), c.y(), c.r()});
  return circles;
}

template <class Repeated>
void CirclesToProto(const std::vector<sim::Circle>& circles, Repeated* list) {
  for (const sim::Circle& c : circles) {
    schema::CircleProto* p = list->Add();
    p->set_x(c.x);
    p->set_y(c.y);
    p->set_r(c.r);
  }
}

sim::CommonParams CommonFromProto(const schema::CommonParamsProto& p) {
  sim::CommonParams c;
  c.horizon = p.horizon();
  c.dt = p.dt();
  c.max_speed = p.max_speed();
  c.robot_radius = p.robot_radius();
  c.collision_radius = p.collision_radius();
  c.depth_range = p.depth_range();
  c.lidar_noise_std = p.lidar_noise_std();
  c.depth_noise_std = p.depth_noise_std();
  c.rgb_noise_std = p.rgb_noise_std();
  c.lidar_sees_robots = p.lidar_sees_robots();
  c.action_frame =
      p.action_frame() == "world" ? sim::ActionFrame::kWorld : sim::ActionFrame::kRobot;
  c.heading_min_speed = p.heading_min_speed();
  c.move_radius = p.move_radius();
  c.observed_velocity = p.observed_velocity() == "commanded" ? sim::ObservedVelocity::kCommanded
                                                             : sim::ObservedVelocity::kApplied;
  c.lidar_target_radius = p.lidar_target_radius();
  c.time_feature =
      p.time_feature() == "elapsed" ? sim::TimeFeature::kElapsed : sim::TimeFeature::kRemaining;
  return c;
}

void CommonToProto(const sim::CommonParams& c, schema::CommonParamsProto* p) {
  p->set_horizon(c.horizon);
  p->set_dt(c.dt);
  p->set_max_speed(c.max_speed);
  p->set_robot_radius(c.robot_radius);
  p->set_collision_radius(c.collision_radius);
  p->set_depth_range(c.depth_range);
  p->set_lidar_noise_std(c.lidar_noise_std);
  p->set_depth_noise_std(c.depth_noise_std);
  p->set_rgb_noise_std(c.rgb_noise_std);
  p->set_lidar_sees_robots(c.lidar_sees_robots);
  p->set_action_frame(c.action_frame == sim::ActionFrame::kWorld ? "world" : "robot");
  p->set_heading_min_speed(c.heading_min_speed);
  p->set_move_radius(c.move_radius);
  p->set_observed_velocity(c.observed_velocity == sim::ObservedVelocity::kCommanded ? "commanded"
                                                                                    : "applied");
  p->set_lidar_target_radius(c.lidar_target_radius);
  p->set_time_feature(c.time_feature == sim::TimeFeature::kElapsed ? "elapsed" : "remaining");
}

sim::Spawn SpawnFromText(const std::string& text) {
  return text == "quadrant" ? sim::Spawn::kQuadrant : sim::Spawn::kCentre;
}

const char* SpawnText(sim::Spawn spawn) {
  return spawn == sim::Spawn::kQuadrant ? "quadrant" : "centre";
}

}  // namespace

sim::EnvParams EnvFromProto(const schema::EnvParamsProto& proto, sim::EnvKind kind) {
  sim::EnvParams env;
  env.kind = kind;
  env.common = CommonFromProto(proto.common());
  switch (kind) {
    case sim::EnvKind::kWarehouse: {
      const auto& p = proto.warehouse();
      auto& w = env.warehouse;
      w.world_size = p.world_size();
      w.shelves = CirclesFromProto(p.shelves());
      w.dropoff_zones = CirclesFromProto(p.dropoff_zones());
      w.num_packages = p.num_packages();
      w.pickup_radius = p.pickup_radius();
      w.package_radius = p.package_radius();
      w.spawn_jitter = p.spawn_jitter();
      w.success_delivered = p.success_delivered();
      w.goal_summary_radius = p.goal_summary_radius();
      w.extra = p.extra() == "zone_vectors" ? sim::WarehouseExtra::kZoneVectors
                                            : sim::WarehouseExtra::kGoalSummary;
      w.package_area_margin = p.package_area_margin();
      w.package_clearance = p.package_clearance();
      w.packages_avoid_zones = p.packages_avoid_zones();
      w.packages_avoid_robots = p.packages_avoid_robots();
      break;
    }
    case sim::EnvKind::kSearchRescue: {
      const auto& p = proto.search_rescue();
      auto& s = env.search_rescue;
      s.world_size = p.world_size();
      s.num_debris = p.num_debris();
      s.debris_min_radius = p.debris_min_radius();
      s.debris_max_radius = p.debris_max_radius();
      s.num_victims = p.num_victims();
      s.detection_radius = p.detection_radius();
      s.rescue_radius = p.rescue_radius();
      s.health_decay = p.health_decay();
      s.coverage_cell = p.coverage_cell();
      s.spawn_spacing = p.spawn_spacing();
      s.spawn_jitter = p.spawn_jitter();
      s.clear_radius = p.clear_radius();
      s.success_rescued = p.success_rescued();
      s.health_initial = p.health_initial();
      s.spawn = SpawnFromText(p.spawn());
      s.debris_area_margin = p.debris_area_margin();
      s.debris_disjoint = p.debris_disjoint();
      s.victim_area_margin = p.victim_area_margin();
      s.victim_clearance = p.victim_clearance();
      break;
    }
    case sim::EnvKind::kMapping: {
      const auto& p = proto.mapping();
      auto& m = env.mapping;
      m.world_size = p.world_size();
      m.cell_size = p.cell_size();
      m.sensing_radius = p.sensing_radius();
      m.obstacles = CirclesFromProto(p.obstacles());
      m.spawn_spacing = p.spawn_spacing();
      m.spawn_jitter = p.spawn_jitter();
      m.success_coverage = p.success_coverage();
      m.spawn = SpawnFromText(p.spawn());
      m.explore_block = p.explore() == "block";
      m.coverage_counts_obstacle_cells = p.coverage_counts_obstacle_cells();
      m.num_random_obstacles = p.num_random_obstacles();
      m.random_obstacle_min_radius = p.random_obstacle_min_radius();
      m.random_obstacle_max_radius = p.random_obstacle_max_radius();
      m.num_points_of_interest = p.num_points_of_interest();
      m.poi_radius = p.poi_radius();
      m.random_area_margin = p.random_area_margin();
      m.rgb_sees_teammates = p.rgb_sees_teammates();
      break;
    }
  }
  return env;
}

schema::EnvParamsProto EnvToProto(const sim::EnvParams& env) {
  schema::EnvParamsProto proto;
  CommonToProto(env.common, proto.mutable_common());
  switch (env.kind) {
    case sim::EnvKind::kWarehouse: {
      const auto& w = env.warehouse;
      auto* p = proto.mutable_warehouse();
      p->set_world_size(w.world_size);
      CirclesToProto(w.shelves, p->mutable_shelves());
      CirclesToProto(w.dropoff_zones, p->mutable_dropoff_zones());
      p->set_num_packages(w.num_packages);
      p->set_pickup_radius(w.pickup_radius);
      p->set_package_radius(w.package_radius);
      p->set_spawn_jitter(w.spawn_jitter);
      p->set_success_delivered(w.success_delivered);
      p->set_goal_summary_radius(w.goal_summary_radius);
      p->set_extra(w.extra == sim::WarehouseExtra::kZoneVectors ? "zone_vectors" : "goal_summary");
      p->set_package_area_margin(w.package_area_margin);
      p->set_package_clearance(w.package_clearance);
      p->set_packages_avoid_zones(w.packages_avoid_zones);
      p->set_packages_avoid_robots(w.packages_avoid_robots);
      break;
    }
    case sim::EnvKind::kSearchRescue: {
      const auto& s = env.search_rescue;
      auto* p = proto.mutable_search_rescue();
      p->set_world_size(s.world_size);
      p->set_num_debris(s.num_debris);
      p->set_debris_min_radius(s.debris_min_radius);
      p->set_debris_max_radius(s.debris_max_radius);
      p->set_num_victims(s.num_victims);
      p->set_detection_radius(s.detection_radius);
      p->set_rescue_radius(s.rescue_radius);
      p->set_health_decay(s.health_decay);
      p->set_coverage_cell(s.coverage_cell);
      p->set_spawn_spacing(s.spawn_spacing);
      p->set_spawn_jitter(s.spawn_jitter);
      p->set_clear_radius(s.clear_radius);
      p->set_success_rescued(s.success_rescued);
      p->set_health_initial(s.health_initial);
      p->set_spawn(SpawnText(s.spawn));
      p->set_debris_area_margin(s.debris_area_margin);
      p->set_debris_disjoint(s.debris_disjoint);
      p->set_victim_area_margin(s.victim_area_margin);
      p->set_victim_clearance(s.victim_clearance);
      break;
    }
    case sim::EnvKind::kMapping: {
      const auto& m = env.mapping;
      auto* p = proto.mutable_mapping();
      p->set_world_size(m.world_size);
      p->set_cell_size(m.cell_size);
      p->set_sensing_radius(m.sensing_radius);
      CirclesToProto(m.obstacles, p->mutable_obstacles());
      p->set_spawn_spacing(m.spawn_spacing);
      p->set_spawn_jitter(m.spawn_jitter);
      p->set_success_coverage(m.success_coverage);
      p->set_spawn(SpawnText(m.spawn));
      p->set_explore(m.explore_block ? "block" : "disk");
      p->set_coverage_counts_obstacle_cells(m.coverage_counts_obstacle_cells);
      p->set_num_random_obstacles(m.num_random_obstacles);
      p->set_random_obstacle_min_radius(m.random_obstacle_min_radius);
      p->set_random_obstacle_max_radius(m.random_obstacle_max_radius);
      p->set_num_points_of_interest(m.num_points_of_interest);
      p->set_poi_radius(m.poi_radius);
      p->set_random_area_margin(m.random_area_margin);
      p->set_rgb_sees_teammates(m.rgb_sees_teammates);
      break;
    }
  }
  return proto;
}

sim::SensorSuite SuiteFromProto(const schema::SensorSuiteProto& proto) {
  sim::SensorSuite s;
  s.has_lidar = proto.has_lidar();
  s.lidar_range = proto.lidar_range();
  s.lidar_rays = proto.lidar_rays();
  s.has_rgb = proto.has_rgb();
  s.has_depth = proto.has_depth();
  s.fov_deg = proto.fov_deg();
  return s;
}

schema::SensorSuiteProto SuiteToProto(const sim::SensorSuite& suite) {
  schema::SensorSuiteProto p;
  p.set_has_lidar(suite.has_lidar);
  p.set_lidar_range(suite.lidar_range);
  p.set_lidar_rays(suite.lidar_rays);
  p.set_has_rgb(suite.has_rgb);
  p.set_has_depth(suite.has_depth);
  p.set_fov_deg(suite.fov_deg);
  return p;
}

sim::StressParams StressFromProto(const schema::StressProto& proto) {
  sim::StressParams s;
  s.name = proto.name();
  s.noise_std = proto.noise_std();
  s.dropout_prob = proto.dropout_prob();
  s.delay_steps = proto.delay_steps();
  return s;
}

schema::StressProto StressMagnitudesToProto(const sim::StressParams& stress) {
  schema::StressProto p;
  p.set_noise_std(stress.noise_std);
  p.set_dropout_prob(stress.dropout_prob);
  p.set_delay_steps(stress.delay_steps);
  return p;
}

MethodParams MethodFromProto(const schema::MethodConfig& proto) {
  MethodParams params;
  params.kind = CheckedMethod(proto.name());
  params.ablation = proto.ablation();
  const pb::Reflection* refl = proto.GetReflection();
  for (const MethodField& f : MethodFields()) {
    const pb::FieldDescriptor* fd = proto.GetDescriptor()->FindFieldByName(std::string(f.name));
    if (!refl->HasField(proto, fd)) continue;
    switch (f.type) {
      case FieldType::kInt:
        params.*f.int_member = refl->GetInt32(proto, fd);
        break;
      case FieldType::kReal:
        params.*f.real_member = refl->GetDouble(proto, fd);
        break;
      case FieldType::kBool:
        params.*f.bool_member = refl->GetBool(proto, fd);
        break;
    }
  }
  return params;
}

schema::MethodConfig MethodToProto(const MethodParams& params) {
  schema::MethodConfig proto;
  proto.set_name(std::string(MethodName(params.kind)));
  proto.set_ablation(params.ablation);
  const pb::Reflection* refl = proto.GetReflection();
  const auto& used = UsedFields(params.kind);
  for (const MethodField& f : MethodFields()) {
    if (std::find(used.begin(), used.end(), f.name) == used.end()) continue;
    const pb::FieldDescriptor* fd = proto.GetDescriptor()->FindFieldByName(std::string(f.name));
    switch (f.type) {
      case FieldType::kInt:
        refl->SetInt32(&proto, fd, params.*f.int_member);
        break;
      case FieldType::kReal:
        refl->SetDouble(&proto, fd, params.*f.real_member);
        break;
      case FieldType::kBool:
        refl->SetBool(&proto, fd, params.*f.bool_member);
        break;
    }
  }
  return proto;
}

}  // namespace dcada::config::internal
