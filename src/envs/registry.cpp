// The environment registry and the list of built-in environments; each
// declares its spec beside its own code.
#include "lnt/envs/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "lnt/core/error.hpp"
#include "lnt/envs/box2d/bipedal_walker.hpp"
#include "lnt/envs/gridworld.hpp"
#include "lnt/envs/mujoco/ball_in_cup.hpp"
#include "lnt/envs/mujoco/cliff_cheetah.hpp"
#include "lnt/envs/mujoco/cliff_walker.hpp"
#include "lnt/envs/mujoco/half_cheetah.hpp"
#include "lnt/envs/mujoco/hopper.hpp"
#include "lnt/envs/mujoco/peg_insertion.hpp"
#include "lnt/envs/mujoco/pusher.hpp"
#include "lnt/envs/pendulum.hpp"

namespace lnt {

namespace {

void register_builtins(EnvRegistry& r) {
  r.add(gridworld_4x4_spec());
  r.add(gridworld_8x8_spec());
  r.add(gridworld_absorbing_goal_spec());
  r.add(pendulum_spec());
  r.add(cliff_cheetah_spec());
  r.add(cliff_walker_spec());
  r.add(pusher_spec());
  r.add(peg_insertion_spec());
  r.add(peg_removal_spec());
  r.add(bipedal_walker_spec());
  r.add(ball_in_cup_spec());
  r.add(half_cheetah_spec());
  r.add(hopper_spec());
}

}  // namespace

bool EnvSpec::has_tag(const std::string& tag) const { return std::find(tags.begin(), tags.end(), tag) != tags.end(); }

const ResetRewardSpec& EnvSpec::reset_reward(const std::string& wanted) const {
  if (wanted.empty() && !reset_rewards.empty()) return reset_rewards.front();
  for (const auto& r : reset_rewards)
    if (r.name == wanted) return r;
  if (reset_rewards.size() <= 1)
    throw ConfigError("env.reset_reward: environment '" + name + "' has a single reset reward; remove the key");
  std::string allowed;
  for (const auto& r : reset_rewards) allowed += (allowed.empty() ? "" : ", ") + r.name;
  throw ConfigError("env.reset_reward: '" + wanted + "' is not a reset reward of '" + name + "'; choose one of " +
                    allowed);
}

EnvRegistry& EnvRegistry::global() {
  static EnvRegistry* registry = [] {
    auto* r = new EnvRegistry;
    register_builtins(*r);
    return r;
  }();
  return *registry;
}

void EnvRegistry::add(EnvSpec spec) {
  if (!spec.make) throw std::invalid_argument("the environment '" + spec.name + "' has no factory");
  if (spec.reset_rewards.empty())
    throw std::invalid_argument("the environment '" + spec.name + "' has no reset reward");
  Registry::add(std::move(spec));
}

const EnvSpec& check_env_config(const EnvConfig& config) {
  const EnvSpec& spec = EnvRegistry::global().get(config.name);
  spec.reset_reward(config.reset_reward);
  if (config.terminate_on_fall && !spec.has_tag("fall-ends-episode"))
    throw ConfigError("env.terminate_on_fall: environment '" + spec.name +
                      "' has no fall that can end an episode (only tasks tagged 'fall-ends-episode' do)");
  if (spec.check_config)
    spec.check_config(config);
  else if (!config.map.empty())
    throw ConfigError("env.map: environment '" + spec.name + "' does not take a map");
  return spec;
}

std::unique_ptr<Environment> make_environment(const EnvConfig& config) { return check_env_config(config).make(config); }

}  // namespace lnt
