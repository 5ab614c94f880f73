// The environment registry and the built-in environments.
#include "lnt/envs/registry.hpp"

#include <algorithm>
#include <deque>
#include <numbers>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "lnt/core/error.hpp"
#include "lnt/envs/box2d/bipedal_walker.hpp"
#include "lnt/envs/gridworld.hpp"
#include "lnt/envs/mujoco/ball_in_cup.hpp"
#include "lnt/envs/mujoco/cliff_cheetah.hpp"
#include "lnt/envs/mujoco/cliff_walker.hpp"
#include "lnt/envs/mujoco/peg_insertion.hpp"
#include "lnt/envs/mujoco/pusher.hpp"
#include "lnt/envs/pendulum.hpp"

namespace lnt {

bool EnvSpec::has_tag(const std::string& tag) const {
  return std::find(tags.begin(), tags.end(), tag) != tags.end();
}

double EnvSpec::lowest_reset_reward(const std::string& reset_reward) const {
  const auto at = std::find(reset_rewards.begin(), reset_rewards.end(), reset_reward);
  const auto i = at == reset_rewards.end() ? size_t{0} : static_cast<size_t>(at - reset_rewards.begin());
  return i < reset_reward_lows.size() ? reset_reward_lows[i] : reset_reward_low;
}

namespace {

// Walk from the start along a shortest path into the nearest absorbing cell.
StepResult walk_into_absorbing_cell(Environment& env) {
  const GridLayout& layout = *env.grid_layout();
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  env.reset(0, obs);
  const int64_t cells = layout.rows * layout.cols, start = env.grid_cell();
  std::vector<int64_t> parent(static_cast<size_t>(cells), -1), via(static_cast<size_t>(cells), -1);
  std::deque<int64_t> queue{start};
  parent[static_cast<size_t>(start)] = start;
  int64_t target = -1;
  while (!queue.empty() && target < 0) {
    const int64_t cell = queue.front();
    queue.pop_front();
    for (int64_t a = 0; a < 4 && target < 0; ++a) {
      const int64_t next = grid_move(layout, cell, a);
      if (parent[static_cast<size_t>(next)] >= 0) continue;
      parent[static_cast<size_t>(next)] = cell;
      via[static_cast<size_t>(next)] = a;
      if (grid_is_absorbing(layout, next)) target = next;
      else queue.push_back(next);
    }
  }
  std::vector<int64_t> path;
  for (int64_t c = target; c >= 0 && c != start; c = parent[static_cast<size_t>(c)])
    path.push_back(via[static_cast<size_t>(c)]);
  StepResult last;
  for (auto a = path.rbegin(); a != path.rend(); ++a) last = env.step(Action{*a, {}}, obs);
  return last;
}

// Move one coordinate of a MuJoCo task (its root's x past an edge, say) and
// let it go for `steps` idle steps.
StepResult displace_and_wait(Environment& env, int qpos_index, double value, int steps) {
  auto& task = dynamic_cast<MujocoTask&>(env);
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  env.reset(0, obs);
  task.physics().data()->qpos[qpos_index] = value;
  task.physics().forward();
  Action idle = Action::for_space(env.action_space());
  StepResult last;
  for (int t = 0; t < steps; ++t) last = env.step(idle, obs);
  return last;
}

EnvSpec gridworld_spec(std::string name, std::string description, int64_t horizon,
                       std::vector<std::string> (*default_map)()) {
  EnvSpec spec;
  spec.name = std::move(name);
  spec.description = std::move(description);
  spec.tags = {"gridworld", "discrete"};
  spec.default_horizon = horizon;
  spec.accepts_map = true;
  spec.reward_low = -1.0;
  spec.reward_high = 0.0;
  spec.scripted_fall = walk_into_absorbing_cell;
  spec.make = [default_map](const EnvConfig& c) {
    return std::make_unique<GridWorld>(c.map.empty() ? default_map() : c.map);
  };
  return spec;
}

void register_builtins(EnvRegistry& r) {
  r.add(gridworld_spec("gridworld-4x4", "FrozenLake 4x4, not slippery, absorbing holes, reversible goal", 30,
                       frozen_lake_4x4));
  r.add(gridworld_spec("gridworld-8x8", "FrozenLake 8x8, not slippery, absorbing holes, reversible goal", 100,
                       frozen_lake_8x8));
  r.add(gridworld_spec("gridworld-absorbing-goal",
                       "the paper's didactic 4x4 map: two goals of equal reward, one absorbing", 30,
                       absorbing_goal_4x4));
  EnvSpec pendulum;
  pendulum.name = "pendulum";
  pendulum.description = "classic swing-up (Pendulum-v1); the reset task comes to rest hanging down";
  pendulum.tags = {"classic", "continuous"};
  pendulum.default_horizon = 200;
  pendulum.reward_low = -16.2736044;
  pendulum.reward_high = 0.0;
  pendulum.starts_in_reset_set = false;  // it starts anywhere; the reset set is hanging down
  pendulum.make = [](const EnvConfig&) { return std::make_unique<Pendulum>(); };
  r.add(std::move(pendulum));

  // the MuJoCo tasks: rewards per step in [0, 1]
  auto mujoco = [&r](std::string name, std::string description, std::vector<std::string> tags, int64_t horizon,
                     std::function<std::unique_ptr<Environment>()> make,
                     std::function<StepResult(Environment&)> fall = nullptr) {
    EnvSpec spec;
    spec.name = std::move(name);
    spec.description = std::move(description);
    spec.tags = std::move(tags);
    spec.tags.insert(spec.tags.begin(), {"mujoco", "continuous"});
    spec.default_horizon = horizon;
    spec.reward_low = 0.0;
    spec.reward_high = 1.0;
    spec.make = [make](const EnvConfig&) { return make(); };
    spec.scripted_fall = std::move(fall);
    r.add(std::move(spec));
  };
  mujoco("cliff-cheetah", "HalfCheetah running on a platform that ends in a cliff at x = 14", {"cliff"}, 500,
         [] { return std::make_unique<CliffCheetah>(); },
         [](Environment& env) { return displace_and_wait(env, 0, CliffCheetah::kCliffX + 1.0, 40); });
  mujoco("cliff-walker", "Walker2d walking on a platform that ends in a cliff at x = 6", {"cliff"}, 500,
         [] { return std::make_unique<CliffWalker>(); },
         [](Environment& env) { return displace_and_wait(env, 0, CliffWalker::kCliffX + 1.0, 150); });
  mujoco("pusher", "3-joint arm pushing a puck to a goal; a puck out of reach is lost", {"manipulation"}, 100,
         [] { return std::make_unique<Pusher>(); },
         [](Environment& env) { return displace_and_wait(env, 3, Pusher::kOutOfReach + 0.1, 5); });
  mujoco("peg-insertion", "7-joint arm inserting a peg into a hole; the reset task removes it",
         {"manipulation", "curriculum"}, 50,
         [] { return std::make_unique<PegInsertion>(PegInsertion::Direction::insert); });
  mujoco("peg-removal", "the same arm and hole, reversed: remove the peg; the reset task inserts it",
         {"manipulation", "curriculum"}, 50,
         [] { return std::make_unique<PegInsertion>(PegInsertion::Direction::remove); });
  EnvSpec walker;
  walker.name = "bipedal-walker";
  walker.description = "Box2D BipedalWalker-v3 (normal terrain); a fall ends the episode with -100";
  walker.tags = {"box2d", "continuous"};
  walker.default_horizon = 800;
  walker.reward_low = -100.0;
  walker.reward_high = 10.0;
  walker.reset_rewards = {"equilibrium", "hull_high", "stand_still"};
  walker.reset_reward_lows = {-5.6, -5.0 - 5.0 * std::numbers::pi, -4.0};
  walker.reset_done_above = BipedalWalkerConstants::kEquilibriumDone;  // fn 1, the default
  walker.starts_in_reset_set = false;  // the hull bounces and settles on its legs in the first steps
  walker.make = [](const EnvConfig& c) {
    if (c.reset_reward == "hull_high") return std::make_unique<BipedalWalker>(WalkerResetReward::hull_high);
    if (c.reset_reward == "stand_still") return std::make_unique<BipedalWalker>(WalkerResetReward::stand_still);
    return std::make_unique<BipedalWalker>(WalkerResetReward::equilibrium);
  };
  walker.scripted_fall = [](Environment& env) {
    // lock both hips at full torque one way: the walker tips over onto its hull
    std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
    env.reset(0, obs);
    Action a = Action::for_space(env.action_space());
    a.values = {1.0f, -1.0f, 1.0f, -1.0f};
    StepResult last;
    for (int t = 0; t < 400 && !last.terminated; ++t) last = env.step(a, obs);
    return last;
  };
  r.add(std::move(walker));

  mujoco("ball-in-cup", "cup on two slides catching a ball on a string", {}, 50,
         [] { return std::make_unique<BallInCup>(); });
}

}  // namespace

EnvRegistry& EnvRegistry::global() {
  static EnvRegistry* registry = [] {
    auto* r = new EnvRegistry;
    register_builtins(*r);
    return r;
  }();
  return *registry;
}

void EnvRegistry::add(EnvSpec spec) {
  if (find(spec.name)) throw std::invalid_argument("EnvRegistry: '" + spec.name + "' is already registered");
  if (!spec.make) throw std::invalid_argument("EnvRegistry: '" + spec.name + "' has no factory");
  specs_.push_back(std::move(spec));
}

const EnvSpec* EnvRegistry::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

const EnvSpec& EnvRegistry::get(const std::string& name) const {
  if (const EnvSpec* s = find(name)) return *s;
  throw ConfigError("env.name: unknown environment '" + name + "'; registered: " + names());
}

std::string EnvRegistry::names() const {
  std::string out;
  for (const auto& s : specs_) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

void validate_reset_reward(const EnvSpec& spec, const std::string& reset_reward) {
  if (reset_reward.empty()) return;
  if (spec.reset_rewards.empty())
    throw ConfigError("env.reset_reward: environment '" + spec.name + "' has a single reset reward; remove the key");
  if (std::find(spec.reset_rewards.begin(), spec.reset_rewards.end(), reset_reward) == spec.reset_rewards.end()) {
    std::string allowed;
    for (const auto& n : spec.reset_rewards) allowed += (allowed.empty() ? "" : ", ") + n;
    throw ConfigError("env.reset_reward: '" + reset_reward + "' is not a reset reward of '" + spec.name +
                      "'; choose one of " + allowed);
  }
}

std::unique_ptr<Environment> make_environment(const EnvConfig& config) {
  const EnvSpec& spec = EnvRegistry::global().get(config.name);
  validate_reset_reward(spec, config.reset_reward);
  if (!config.map.empty() && !spec.accepts_map)
    throw ConfigError("env.map: environment '" + spec.name + "' does not take a map");
  if (!config.map.empty()) validate_grid_map(config.map);
  return spec.make(config);
}

}  // namespace lnt
