#include "common/sim/world.h"

#include <algorithm>
#include <stdexcept>

#include "common/sim/stress.h"

namespace dcada::sim {
namespace {

std::unique_ptr<Task> MakeTask(const EnvParams& p) {
  switch (p.kind) {
    case EnvKind::kWarehouse:
      return MakeWarehouseTask(p.common, p.warehouse);
    case EnvKind::kSearchRescue:
      return MakeSearchRescueTask(p.common, p.search_rescue);
    case EnvKind::kMapping:
      return MakeMappingTask(p.common, p.mapping);
  }
  throw std::invalid_argument("unknown environment kind");
}

// index of the robot pair (a < b) in WorldState::in_contact
constexpr std::size_t PairIndex(int a, int b) {
  return static_cast<std::size_t>(a * (2 * kNumRobots - a - 1) / 2 + (b - a - 1));
}

}  // namespace

World::World(const EnvParams& params, const TeamSensors& sensors, const StressParams& stress)
    : params_(params),
      sensors_(sensors),
      stress_(stress),
      layout_(ObsLayout::For(params.kind)),
      task_(MakeTask(params)) {
  for (int i = 0; i < kNumRobots; ++i) {
    geometry_[static_cast<std::size_t>(i)] =
        MakeSensorGeometry(sensors[static_cast<std::size_t>(i)]);
  }
}

void World::Reset(std::uint64_t seed, WorldState* s) const {
  // every random draw of the episode comes from streams derived from its seed
  s->seed = seed;
  s->t = 0;
  s->done = false;
  s->success = false;
  s->episode_return = 0.0;
  s->counters = EpisodeCounters{};
  s->in_contact.fill(false);
  for (auto& robot : s->robots) robot = RobotState{};
  core::Rng layout(seed, core::Stream::kLayout);
  task_->Reset(layout, s);
  for (int i = 0; i < kNumRobots; ++i) {
    const auto u = static_cast<std::uint64_t>(i);
    s->sensor_rng[static_cast<std::size_t>(i)] = core::Rng(seed, core::Stream::kSensorNoise, u);
    s->stress_rng[static_cast<std::size_t>(i)] = core::Rng(seed, core::Stream::kStress, u);
  }
  CountCollisions(s);
  s->counters.collisions = 0;  // robots that start in contact do not score a collision
  s->obs.assign(static_cast<std::size_t>(kNumRobots * obs_dim()), 0.0F);
  Observe(s, /*first=*/true);
}

StepResult World::Step(const JointAction& actions, WorldState* s) const {
  if (s->done) throw std::logic_error("World::Step called on a finished episode");
  const EpisodeCounters before = s->counters;
  Move(actions, s);
  CountCollisions(s);
  ++s->t;
  StepResult r;
  r.reward = task_->Update(before, s);
  s->episode_return += r.reward;
  // the episode ends at the horizon or at the step where the success criterion is met
  r.success = s->success;
  s->done = s->success || s->t >= params_.common.horizon;
  r.done = s->done;
  if (!s->done) Observe(s, /*first=*/false);
  return r;
}

void World::Move(const JointAction& actions, WorldState* s) const {
  const auto& c = params_.common;
  const double size = task_->world_size();
  for (std::size_t i = 0; i < kNumRobots; ++i) {
    auto& robot = s->robots[i];
    const double ax = std::clamp(static_cast<double>(actions[i][0]), -1.0, 1.0);
    const double ay = std::clamp(static_cast<double>(actions[i][1]), -1.0, 1.0);
    Vec2 v{ax * c.max_speed, ay * c.max_speed};
    if (c.action_frame == ActionFrame::kRobot) {
      // a velocity in the robot's own frame (x forward, y left), like the sensors
      const double ch = std::cos(robot.heading);
      const double sh = std::sin(robot.heading);
      v = {(ch * ax - sh * ay) * c.max_speed, (sh * ax + ch * ay) * c.max_speed};
    }
    // the robot faces the direction it moves in (it turns even when the move is rejected)
    if (v.SquaredNorm() > c.heading_min_speed * c.heading_min_speed) {
      robot.heading = std::atan2(v.y, v.x);
    }
    // positions are clipped to the world; a move into an obstacle is rejected
    const double r = c.move_radius;
    Vec2 next = robot.pos + v * c.dt;
    next.x = std::clamp(next.x, r, size - r);
    next.y = std::clamp(next.y, r, size - r);
    const bool commanded = c.observed_velocity == ObservedVelocity::kCommanded;
    if (internal::OverlapsAny(next, r, s->obstacles, 0.0)) {
      robot.vel = commanded ? v : Vec2{0.0, 0.0};
      ++s->counters.rejected_moves;
      continue;
    }
    robot.vel = commanded ? v : (next - robot.pos) * (1.0 / c.dt);
    robot.pos = next;
  }
}

void World::CountCollisions(WorldState* s) const {
  // a collision event fires when a pair comes closer than the collision radius
  const double r2 = params_.common.collision_radius * params_.common.collision_radius;
  for (int a = 0; a < kNumRobots; ++a) {
    for (int b = a + 1; b < kNumRobots; ++b) {
      const auto& pa = s->robots[static_cast<std::size_t>(a)].pos;
      const auto& pb = s->robots[static_cast<std::size_t>(b)].pos;
      const bool contact = (pa - pb).SquaredNorm() < r2;
      bool& was = s->in_contact[PairIndex(a, b)];
      if (contact && !was) ++s->counters.collisions;
      was = contact;
    }
  }
}

void World::SenseClean(WorldState* s, int robot, float* out) const {
  const auto iu = static_cast<std::size_t>(robot);
  const auto& c = params_.common;
  const auto& self = s->robots[iu];
  const auto& g = geometry_[iu];
  core::Rng& rng = s->sensor_rng[iu];
  const double size = task_->world_size();
  // proprioception and task features
  out[0] = static_cast<float>(self.pos.x / size);
  out[1] = static_cast<float>(self.pos.y / size);
  out[2] = static_cast<float>(self.vel.x);
  out[3] = static_cast<float>(self.vel.y);
  task_->Extra(*s, robot, out + layout_.extra_offset());
  // range sensors see obstacles, walls and (optionally) the other robots
  Scene scene;
  scene.world_size = size;
  scene.obstacles = &s->obstacles;
  if (c.lidar_sees_robots) {
    for (int k = 0; k < kNumRobots; ++k) {
      if (k == robot) continue;
      const auto& p = s->robots[static_cast<std::size_t>(k)].pos;
      scene.robots[static_cast<std::size_t>(scene.num_robots++)] = {p.x, p.y, c.robot_radius};
    }
  }
  // LiDAR may also see the pending task targets (depth does not; Observe lists them)
  Scene lidar_scene = scene;
  if (c.lidar_target_radius > 0.0) lidar_scene.targets = &s->scratch_lidar_targets;
  SenseLidar(g, lidar_scene, self, c.lidar_noise_std, rng, &s->scratch_rays,
             out + layout_.lidar_offset());
  // camera targets: pending task targets, or teammates where the task has none
  auto& visual = s->scratch_visual;
  visual.clear();
  const double health_scale =
      params_.kind == EnvKind::kSearchRescue ? params_.search_rescue.health_initial : 1.0;
  for (const Target& t : s->targets) {
    if (!t.active) continue;
    const float cls = t.kind == TargetKind::kDropoff  ? 0.5F
                      : t.kind == TargetKind::kVictim ? static_cast<float>(t.health / health_scale)
                                                      : 1.0F;
    visual.push_back({t.pos, t.radius, cls});
  }
  if (task_->RgbSeesTeammates()) {
    for (int k = 0; k < kNumRobots; ++k) {
      if (k != robot)
        visual.push_back({s->robots[static_cast<std::size_t>(k)].pos, c.robot_radius, 1.0F});
    }
  }
  SenseRgb(g, s->obstacles, self, visual, c.depth_range, c.rgb_noise_std, rng,
           out + layout_.rgb_offset());
  SenseDepth(g, scene, self, c.depth_range, c.depth_noise_std, rng, out + layout_.depth_offset());
}

void World::Observe(WorldState* s, bool first) const {
  const int d = obs_dim();
  s->scratch_clean.resize(static_cast<std::size_t>(d));
  float* clean = s->scratch_clean.data();
  // the pending task targets as LiDAR circles, the same for every robot of this step
  const double target_radius = params_.common.lidar_target_radius;
  if (target_radius > 0.0) {
    auto& circles = s->scratch_lidar_targets;
    circles.clear();
    for (const Target& t : s->targets) {
      if (t.active && t.kind != TargetKind::kDropoff) {
        circles.push_back({t.pos.x, t.pos.y, target_radius});
      }
    }
  }
  for (int i = 0; i < kNumRobots; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    SenseClean(s, i, clean);
    if (first) ResetDelay(stress_, clean, d, &s->delay[iu]);
    float* out = s->obs.data() + static_cast<std::ptrdiff_t>(i) * d;
    ApplyStress(stress_, clean, d, &s->delay[iu], s->stress_rng[iu], out);
    // canonical values: no -0.0, so that a zero transform is the identity bit for bit
    for (int k = 0; k < d; ++k) out[k] += 0.0F;
  }
}

}  // namespace dcada::sim
