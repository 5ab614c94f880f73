// BipedalWalker-v3 on Box2D 2.4: terrain, hull, legs, motors, lidar, rewards.
#include "lnt/envs/box2d/bipedal_walker.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lnt {

namespace {

using C = BipedalWalkerConstants;
constexpr double kPi = std::numbers::pi;
constexpr uint16_t kTerrainCategory = 0x0001, kBodyCategory = 0x0020;

// The nearest terrain hit along a ray, as a fraction of its length.
struct LidarCallback : b2RayCastCallback {
  float fraction = 1.0f;
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float f) override {
    if ((fixture->GetFilterData().categoryBits & kTerrainCategory) == 0) return -1.0f;
    fraction = f;
    return f;
  }
};

double sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

double smooth_l1(std::span<const double> a, std::span<const double> b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(a[i] - b[i]);
    sum += d < 1.0 ? 0.5 * d * d : d - 0.5;
  }
  return sum / static_cast<double>(a.size());
}

struct BipedalWalker::World {
  // Which lower legs touch the ground, and whether the hull did.
  struct ContactDetector : b2ContactListener {
    b2Body* hull = nullptr;
    std::array<b2Body*, 2> lower{};
    std::array<bool, 2> ground_contact{};
    bool game_over = false;

    void BeginContact(b2Contact* contact) override { touch(contact, true); }
    void EndContact(b2Contact* contact) override { touch(contact, false); }
    void touch(b2Contact* contact, bool begin) {
      b2Body* a = contact->GetFixtureA()->GetBody();
      b2Body* b = contact->GetFixtureB()->GetBody();
      if (begin && (a == hull || b == hull)) game_over = true;
      for (size_t i = 0; i < 2; ++i)
        if (a == lower[i] || b == lower[i]) ground_contact[i] = begin;
    }
  };

  b2World world{b2Vec2(0.0f, -10.0f)};
  ContactDetector contacts;
  std::vector<std::array<double, 2>> terrain;
  b2Body* hull = nullptr;
  std::array<b2Body*, 4> legs{};  // upper left, lower left, upper right, lower right
  std::array<b2RevoluteJoint*, 4> joints{};
  double prev_shaping = 0.0;
  bool has_prev_shaping = false;
};

BipedalWalker::BipedalWalker(WalkerResetReward reset_reward) : reset_reward_(reset_reward) {
  const float pi = static_cast<float>(kPi);
  std::vector<float> low{-pi, -5, -5, -5, -pi, -5, -pi, -5, 0, -pi, -5, -pi, -5, 0};
  std::vector<float> high{pi, 5, 5, 5, pi, 5, pi, 5, 5, pi, 5, pi, 5, 5};
  low.resize(24, -1.0f);
  high.resize(24, 1.0f);
  observation_space_ = Space::box(low, high);
  action_space_ = Space::box(4, -1.0f, 1.0f);
}

BipedalWalker::~BipedalWalker() = default;

namespace {

// The terrain of the non-hardcore course: grass only, a smooth random walk
// from a flat start pad, as edges in `world`. Returns its polyline.
std::vector<std::array<double, 2>> build_terrain(b2World& world, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::array<double, 2>> terrain;
  double velocity = 0.0, y = C::kTerrainHeight;
  int counter = C::kTerrainStartpad;
  bool oneshot = false;
  for (int i = 0; i < C::kTerrainLength; ++i) {
    const double x = i * C::kTerrainStep;
    if (!oneshot) {
      velocity = 0.8 * velocity + 0.01 * sign(C::kTerrainHeight - y);
      if (i > C::kTerrainStartpad) velocity += unit(rng) / C::kScale;
      y += velocity;
    }
    oneshot = false;
    terrain.push_back({x, y});
    if (--counter == 0) {
      counter = std::uniform_int_distribution<int>(C::kTerrainGrass / 2, C::kTerrainGrass - 1)(rng);
      oneshot = true;
    }
  }
  for (size_t i = 0; i + 1 < terrain.size(); ++i) {
    b2BodyDef def;
    b2Body* ground = world.CreateBody(&def);
    b2EdgeShape edge;
    edge.SetTwoSided(b2Vec2(static_cast<float>(terrain[i][0]), static_cast<float>(terrain[i][1])),
                     b2Vec2(static_cast<float>(terrain[i + 1][0]), static_cast<float>(terrain[i + 1][1])));
    b2FixtureDef fd;
    fd.shape = &edge;
    fd.friction = static_cast<float>(C::kFriction);
    fd.filter.categoryBits = kTerrainCategory;
    ground->CreateFixture(&fd);
  }
  return terrain;
}

// Where the hull starts: above the middle of the start pad.
b2Vec2 hull_start() {
  return {static_cast<float>(C::kTerrainStep * C::kTerrainStartpad / 2),
          static_cast<float>(C::kTerrainHeight + 2 * C::kLegH)};
}

// The hull, pushed sideways by a random force.
b2Body* build_hull(b2World& world, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  b2BodyDef hull_def;
  hull_def.type = b2_dynamicBody;
  hull_def.position = hull_start();
  b2Body* hull = world.CreateBody(&hull_def);
  const double hull_poly[5][2] = {{-30, 9}, {6, 9}, {34, 1}, {34, -8}, {-30, -8}};
  b2Vec2 vertices[5];
  for (int i = 0; i < 5; ++i)
    vertices[i].Set(static_cast<float>(hull_poly[i][0] / C::kScale), static_cast<float>(hull_poly[i][1] / C::kScale));
  b2PolygonShape hull_shape;
  hull_shape.Set(vertices, 5);
  b2FixtureDef hull_fd;
  hull_fd.shape = &hull_shape;
  hull_fd.density = 5.0f;
  hull_fd.friction = 0.1f;
  hull_fd.restitution = 0.0f;
  hull_fd.filter.categoryBits = kBodyCategory;
  hull_fd.filter.maskBits = kTerrainCategory;
  hull->CreateFixture(&hull_fd);
  hull->ApplyForceToCenter(b2Vec2(static_cast<float>(unit(rng) * C::kInitialRandom), 0.0f), true);
  return hull;
}

// The two legs, an upper and a lower segment each, with hip and knee motors.
void build_legs(b2World& world, b2Body* hull, std::array<b2Body*, 4>& legs, std::array<b2RevoluteJoint*, 4>& joints) {
  const b2Vec2 start = hull_start();
  for (int side = 0; side < 2; ++side) {
    const float i = side == 0 ? -1.0f : 1.0f;
    for (int part = 0; part < 2; ++part) {
      b2BodyDef def;
      def.type = b2_dynamicBody;
      def.position.Set(start.x, static_cast<float>(start.y - C::kLegH * (part == 0 ? 0.5 : 1.5) - C::kLegDown));
      def.angle = i * 0.05f;
      b2Body* leg = world.CreateBody(&def);
      b2PolygonShape box;
      box.SetAsBox(static_cast<float>((part == 0 ? 1.0 : 0.8) * C::kLegW / 2), static_cast<float>(C::kLegH / 2));
      b2FixtureDef fd;
      fd.shape = &box;
      fd.density = 1.0f;
      fd.restitution = 0.0f;
      fd.filter.categoryBits = kBodyCategory;
      fd.filter.maskBits = kTerrainCategory;
      leg->CreateFixture(&fd);
      b2RevoluteJointDef jd;
      jd.bodyA = part == 0 ? hull : legs[static_cast<size_t>(2 * side)];
      jd.bodyB = leg;
      jd.localAnchorA.Set(0.0f, static_cast<float>(part == 0 ? C::kLegDown : -C::kLegH / 2));
      jd.localAnchorB.Set(0.0f, static_cast<float>(C::kLegH / 2));
      jd.enableMotor = true;
      jd.enableLimit = true;
      jd.maxMotorTorque = static_cast<float>(C::kMotorsTorque);
      jd.motorSpeed = part == 0 ? i : 1.0f;
      jd.lowerAngle = part == 0 ? -0.8f : -1.6f;
      jd.upperAngle = part == 0 ? 1.1f : -0.1f;
      legs[static_cast<size_t>(2 * side + part)] = leg;
      joints[static_cast<size_t>(2 * side + part)] = static_cast<b2RevoluteJoint*>(world.CreateJoint(&jd));
    }
  }
}

}  // namespace

void BipedalWalker::reset(uint64_t seed, std::span<float> observation) {
  seed_ = seed;
  actions_.clear();
  world_ = std::make_unique<World>();
  World& w = *world_;
  w.world.SetContactListener(&w.contacts);
  std::mt19937_64 rng(seed);
  w.terrain = build_terrain(w.world, rng);
  w.hull = build_hull(w.world, rng);
  build_legs(w.world, w.hull, w.legs, w.joints);
  w.contacts.hull = w.hull;
  w.contacts.lower = {w.legs[1], w.legs[3]};

  // as Gymnasium: the first observation is that of a step with zero torques
  advance({0.0f, 0.0f, 0.0f, 0.0f}, observation);
  std::copy(observation.begin(), observation.end(), initial_.begin());
}

StepResult BipedalWalker::step(const Action& action, std::span<float> observation) {
  std::array<float, 4> a{};
  for (size_t i = 0; i < 4; ++i) a[i] = std::clamp(action.values[i], -1.0f, 1.0f);
  if (std::any_of(a.begin(), a.end(), [](float v) { return std::isnan(v); })) {
    StepResult failed;
    failed.failure = "Box2D: NaN action";
    return failed;
  }
  actions_.insert(actions_.end(), a.begin(), a.end());
  StepResult r = advance(a, observation);
  r.reset_reward = reset_reward(observation);
  r.reset_done = !r.terminated && reset_done(observation);
  return r;
}

StepResult BipedalWalker::advance(const std::array<float, 4>& action, std::span<float> o) {
  World& w = *world_;
  // hip and knee motors: the action's sign sets the speed, its size the torque
  for (size_t j = 0; j < 4; ++j) {
    const double speed = j % 2 == 0 ? C::kSpeedHip : C::kSpeedKnee;
    w.joints[j]->SetMotorSpeed(static_cast<float>(speed * sign(action[j])));
    w.joints[j]->SetMaxMotorTorque(static_cast<float>(C::kMotorsTorque * std::clamp(std::abs(action[j]), 0.0f, 1.0f)));
  }
  w.world.Step(static_cast<float>(1.0 / C::kFps), 6 * 30, 2 * 30);

  const b2Vec2 pos = w.hull->GetPosition(), vel = w.hull->GetLinearVelocity();
  std::array<double, 24> s{};
  s[0] = w.hull->GetAngle();
  s[1] = 2.0 * w.hull->GetAngularVelocity() / C::kFps;
  s[2] = 0.3 * vel.x * (C::kViewportW / C::kScale) / C::kFps;
  s[3] = 0.3 * vel.y * (C::kViewportH / C::kScale) / C::kFps;
  for (int side = 0; side < 2; ++side) {
    const size_t at = static_cast<size_t>(4 + 5 * side);
    s[at] = w.joints[static_cast<size_t>(2 * side)]->GetJointAngle();
    s[at + 1] = w.joints[static_cast<size_t>(2 * side)]->GetJointSpeed() / C::kSpeedHip;
    s[at + 2] = w.joints[static_cast<size_t>(2 * side + 1)]->GetJointAngle() + 1.0;
    s[at + 3] = w.joints[static_cast<size_t>(2 * side + 1)]->GetJointSpeed() / C::kSpeedKnee;
    s[at + 4] = w.contacts.ground_contact[static_cast<size_t>(side)] ? 1.0 : 0.0;
  }
  for (int i = 0; i < 10; ++i) {
    LidarCallback lidar;
    const b2Vec2 end(static_cast<float>(pos.x + std::sin(1.5 * i / 10.0) * C::kLidarRange),
                     static_cast<float>(pos.y - std::cos(1.5 * i / 10.0) * C::kLidarRange));
    w.world.RayCast(&lidar, pos, end);
    s[static_cast<size_t>(14 + i)] = lidar.fraction;
  }
  for (size_t i = 0; i < 24; ++i)
    o[i] = std::clamp(static_cast<float>(s[i]), observation_space_.low[i], observation_space_.high[i]);

  // forward progress, a straight head, little torque
  StepResult r;
  const double shaping = 130.0 * pos.x / C::kScale - 5.0 * std::abs(s[0]);
  r.reward = w.has_prev_shaping ? shaping - w.prev_shaping : 0.0;
  w.prev_shaping = shaping;
  w.has_prev_shaping = true;
  for (float a : action) r.reward -= 0.00035 * C::kMotorsTorque * std::clamp(std::abs(a), 0.0f, 1.0f);
  if (w.contacts.game_over || pos.x < 0.0) {
    r.reward = -100.0;
    r.terminated = true;
    r.irreversible = true;  // a fall
    r.cost = 1.0;
  }
  if (pos.x > (C::kTerrainLength - C::kTerrainGrass) * C::kTerrainStep) {
    r.terminated = true;
    r.success = true;
  }
  if (!std::isfinite(pos.x) || !std::isfinite(pos.y)) r.failure = "Box2D: the hull's position is not finite";
  return r;
}

double BipedalWalker::reset_reward(std::span<const float> o) const {
  if (reset_reward_ == WalkerResetReward::stand_still) {
    double r = 0.0;
    for (size_t i = 0; i < 4; ++i) r -= std::min(std::abs(static_cast<double>(o[i])), 1.0);
    return r;
  }
  if (reset_reward_ == WalkerResetReward::hull_high)
    return -5.0 * (hull_y() < C::kHullHigh ? 1.0 : 0.0) - 5.0 * std::abs(o[0]);
  const std::array<double, 1> hull{o[0]}, hull0{initial_[0]};
  const std::array<double, 3> left{o[4], o[6], o[8]}, left0{initial_[4], initial_[6], initial_[8]};
  const std::array<double, 3> right{o[9], o[11], o[13]}, right0{initial_[9], initial_[11], initial_[13]};
  return -(smooth_l1(hull, hull0) + std::min(smooth_l1(right, right0), smooth_l1(left, left0)));
}

bool BipedalWalker::reset_done(std::span<const float> o) const {
  if (reset_reward_ == WalkerResetReward::hull_high) return hull_y() >= C::kHullHigh && std::abs(o[0]) < 0.05;
  const bool foot_down = o[8] > 0.5f || o[13] > 0.5f;
  if (reset_reward_ == WalkerResetReward::stand_still)
    return foot_down && std::abs(o[0]) < 0.1 && std::abs(o[1]) < C::kStillSpeed && std::abs(o[2]) < C::kStillSpeed &&
           std::abs(o[3]) < C::kStillSpeed;
  // standing on a foot, the hull level, close to the equilibrium the reward describes
  return foot_down && std::abs(o[0] - initial_[0]) < 0.1 && reset_reward(o) > C::kEquilibriumDone;
}

// The state's layout: a tag, the seed in two exact 32-bit halves, then 4 values per step. An
// older layout, the seed as one double then the actions, is exact only for seeds below 2^53.
namespace {
constexpr double kStateTag = -1.0;                  // a seed is never negative: this marks the layout with halves
constexpr double kExactSeeds = 9007199254740992.0;  // 2^53
}  // namespace

std::vector<double> BipedalWalker::save_state() const {
  std::vector<double> state{kStateTag, static_cast<double>(seed_ >> 32), static_cast<double>(seed_ & 0xffffffffu)};
  state.insert(state.end(), actions_.begin(), actions_.end());
  return state;
}

void BipedalWalker::load_state(const std::vector<double>& state) {
  uint64_t seed = 0;
  size_t first = 0;
  if (!state.empty() && state[0] == kStateTag) {
    if (state.size() < 3 || (state.size() - 3) % 4 != 0)
      throw std::invalid_argument("BipedalWalker::load_state: expected a tag, two seed halves and 4 values per step");
    seed = (static_cast<uint64_t>(state[1]) << 32) | static_cast<uint64_t>(state[2]);
    first = 3;
  } else {
    if (state.empty() || (state.size() - 1) % 4 != 0)
      throw std::invalid_argument("BipedalWalker::load_state: expected a seed and 4 values per step");
    if (!(state[0] >= 0.0 && state[0] < kExactSeeds))
      throw std::invalid_argument(
          "BipedalWalker::load_state: this state holds its terrain's seed rounded to a double (an older lnt "
          "wrote it), so the walker cannot be restored exactly; start the run again");
    seed = static_cast<uint64_t>(state[0]);
    first = 1;
  }
  std::vector<float> obs(24);
  reset(seed, obs);
  Action a = Action::for_space(action_space_);
  for (size_t i = first; i < state.size(); i += 4) {
    for (size_t j = 0; j < 4; ++j) a.values[j] = static_cast<float>(state[i + j]);
    step(a, obs);
  }
}

const std::vector<std::array<double, 2>>& BipedalWalker::terrain() const { return world_->terrain; }

std::vector<std::vector<std::array<double, 2>>> BipedalWalker::body_outlines() const {
  std::vector<std::vector<std::array<double, 2>>> out;
  auto outline = [&out](const b2Body* body) {
    const auto* shape = static_cast<const b2PolygonShape*>(body->GetFixtureList()->GetShape());
    std::vector<std::array<double, 2>> points;
    for (int i = 0; i < shape->m_count; ++i) {
      const b2Vec2 p = body->GetWorldPoint(shape->m_vertices[i]);
      points.push_back({p.x, p.y});
    }
    out.push_back(std::move(points));
  };
  for (const b2Body* leg : world_->legs) outline(leg);
  outline(world_->hull);
  return out;
}

double BipedalWalker::hull_x() const { return world_->hull->GetPosition().x; }
double BipedalWalker::hull_y() const { return world_->hull->GetPosition().y; }
bool BipedalWalker::game_over() const { return world_->contacts.game_over; }

namespace {

// The reset rewards, the default first: each one's name, lowest value per
// step and the value reset_done implies it is above.
struct WalkerResetRewardEntry {
  WalkerResetReward kind;
  ResetRewardSpec spec;
};
const std::vector<WalkerResetRewardEntry>& walker_reset_rewards() {
  static const std::vector<WalkerResetRewardEntry> entries{
      {WalkerResetReward::equilibrium, {"equilibrium", -5.6, BipedalWalkerConstants::kEquilibriumDone}},
      {WalkerResetReward::hull_high, {"hull_high", -5.0 - 5.0 * std::numbers::pi, -0.25}},
      {WalkerResetReward::stand_still, {"stand_still", -4.0, -0.2}},
  };
  return entries;
}

// Lock both hips at full torque one way: the walker tips over onto its hull.
StepResult tip_over(Environment& env) {
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  env.reset(0, obs);
  Action a = Action::for_space(env.action_space());
  a.values = {1.0f, -1.0f, 1.0f, -1.0f};
  StepResult last;
  for (int t = 0; t < 400 && !last.terminated; ++t) last = env.step(a, obs);
  return last;
}

}  // namespace

EnvSpec bipedal_walker_spec() {
  EnvSpec spec;
  spec.name = "bipedal-walker";
  spec.description = "Box2D BipedalWalker-v3 (normal terrain); a fall ends the episode with -100";
  spec.tags = {"box2d", "continuous"};
  spec.default_horizon = 800;
  spec.reward_low = -100.0;
  spec.reward_high = 10.0;
  spec.starts_in_reset_set = false;  // the hull bounces and settles on its legs in the first steps
  spec.reset_rewards.clear();
  for (const auto& entry : walker_reset_rewards()) spec.reset_rewards.push_back(entry.spec);
  spec.make = [](const EnvConfig& c) {
    for (const auto& entry : walker_reset_rewards())
      if (entry.spec.name == c.reset_reward) return std::make_unique<BipedalWalker>(entry.kind);
    return std::make_unique<BipedalWalker>(walker_reset_rewards().front().kind);
  };
  spec.scripted_fall = tip_over;
  spec.view = [](Environment& env, int width, int height) {
    return static_cast<const BipedalWalker&>(env).view(width, height);
  };
  return spec;
}

}  // namespace lnt
