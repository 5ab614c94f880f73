// The environment registry and the list of built-in environments; each
// declares its spec beside its own code.
#include "lnt/envs/registry.hpp"

#include <algorithm>
#include <set>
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

const EnvParameter* EnvSpec::parameter(const std::string& wanted) const {
  for (const EnvParameter& p : parameters)
    if (p.name == wanted) return &p;
  return nullptr;
}

double EnvConfig::parameter(const std::string& key) const {
  if (const auto set = parameters.find(key); set != parameters.end()) return set->second;
  const EnvParameter* declared = EnvRegistry::global().get(name).parameter(key);
  if (!declared) throw std::invalid_argument("environment '" + name + "' declares no parameter '" + key + "'");
  return declared->value;
}

namespace {

// The keys of a field list, in order.
class KeyNames : public FieldVisitor {
 public:
  std::vector<std::string> keys;
  void integer(const char* k, int64_t&, IntRange, const char*) override { keys.push_back(k); }
  void number(const char* k, double&, RealRange, const char*) override { keys.push_back(k); }
  void optional_number(const char* k, double&, const char*) override { keys.push_back(k); }
  void boolean(const char* k, bool&, const char*) override { keys.push_back(k); }
  void string(const char* k, std::string&, bool, const char*) override { keys.push_back(k); }
  void integer_list(const char* k, std::vector<int64_t>&, IntRange, const char*) override { keys.push_back(k); }
  void string_list(const char* k, std::vector<std::string>&, const char*) override { keys.push_back(k); }
  void choice_index(const char* k, size_t&, const std::vector<std::string>&, const char*) override {
    keys.push_back(k);
  }
  void require(bool, const char*, const std::string&) override {}
};

// [env]'s own keys, which no parameter may take.
std::vector<std::string> env_section_keys() {
  KeyNames names;
  EnvConfig config;
  config.fields(names);
  return names.keys;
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
  if (!spec.make) throw std::invalid_argument("the environment '" + spec.name + "' has no factory");
  if (spec.reset_rewards.empty())
    throw std::invalid_argument("the environment '" + spec.name + "' has no reset reward");
  const std::vector<std::string> own = env_section_keys();
  std::set<std::string> seen;
  for (const EnvParameter& p : spec.parameters) {
    const std::string what = "the environment '" + spec.name + "': parameter '" + p.name + "' ";
    if (p.name.empty() || std::find(own.begin(), own.end(), p.name) != own.end())
      throw std::invalid_argument(what + "takes a key of [env] itself");
    if (!seen.insert(p.name).second) throw std::invalid_argument(what + "is declared twice");
    const RealRange& r = p.range;
    if (p.value < r.min || p.value > r.max || (r.open_min && p.value <= r.min) || (r.open_max && p.value >= r.max))
      throw std::invalid_argument(what + "has its default out of its range");
  }
  Registry::add(std::move(spec));
}

const EnvSpec& check_env_config(const EnvConfig& config) {
  const EnvSpec& spec = EnvRegistry::global().get(config.name);
  spec.reset_reward(config.reset_reward);
  if (config.terminate_on_fall && !spec.has_tag("fall-ends-episode"))
    throw ConfigError("env.terminate_on_fall: environment '" + spec.name +
                      "' has no fall that can end an episode (only tasks tagged 'fall-ends-episode' do)");
  for (const auto& [key, value] : config.parameters)
    if (!spec.parameter(key))
      throw ConfigError("env." + key + ": environment '" + spec.name + "' has no parameter of that name");
  if (spec.check_config)
    spec.check_config(config);
  else if (!config.map.empty())
    throw ConfigError("env.map: environment '" + spec.name + "' does not take a map");
  return spec;
}

std::unique_ptr<Environment> make_environment(const EnvConfig& config) { return check_env_config(config).make(config); }

}  // namespace lnt
