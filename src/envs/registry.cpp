// The environment registry and the built-in environments.
#include "lnt/envs/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "lnt/core/error.hpp"
#include "lnt/envs/gridworld.hpp"
#include "lnt/envs/pendulum.hpp"

namespace lnt {

bool EnvSpec::has_tag(const std::string& tag) const {
  return std::find(tags.begin(), tags.end(), tag) != tags.end();
}

namespace {

EnvSpec gridworld_spec(std::string name, std::string description, int64_t horizon,
                       std::vector<std::string> (*default_map)()) {
  EnvSpec spec;
  spec.name = std::move(name);
  spec.description = std::move(description);
  spec.tags = {"gridworld", "discrete"};
  spec.default_horizon = horizon;
  spec.accepts_map = true;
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
  pendulum.make = [](const EnvConfig&) { return std::make_unique<Pendulum>(); };
  r.add(std::move(pendulum));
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

std::unique_ptr<Environment> make_environment(const EnvConfig& config) {
  const EnvSpec& spec = EnvRegistry::global().get(config.name);
  if (!config.map.empty() && !spec.accepts_map)
    throw ConfigError("env.map: environment '" + spec.name + "' does not take a map");
  if (!config.map.empty()) validate_grid_map(config.map);
  return spec.make(config);
}

}  // namespace lnt
