// A registry of named specs (environments, algorithms): added in order,
// found by name, with one message for a name nobody registered. The
// environment and algorithm registries are instances with their own checks.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "lnt/core/error.hpp"

namespace lnt {

template <class Spec>
class Registry {
 public:
  // `what` names a spec in messages ("environment"), `key` the config key that names one ("env.name").
  Registry(std::string what, std::string key) : what_(std::move(what)), key_(std::move(key)) {}

  // Register a spec; throws std::invalid_argument on a duplicate name.
  void add(Spec spec) {
    if (find(spec.name)) throw std::invalid_argument("the " + what_ + " '" + spec.name + "' is already registered");
    specs_.push_back(std::move(spec));
  }
  // The spec of `name`, or nullptr.
  const Spec* find(const std::string& name) const {
    for (const auto& s : specs_)
      if (s.name == name) return &s;
    return nullptr;
  }
  // The spec of `name`; throws ConfigError listing the registered names.
  const Spec& get(const std::string& name) const {
    if (const Spec* s = find(name)) return *s;
    std::string known;
    for (const auto& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
    throw ConfigError(key_ + ": unknown " + what_ + " '" + name + "'; registered: " + known);
  }
  // All specs in registration order.
  const std::vector<Spec>& all() const { return specs_; }
  // Their names, in registration order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& s : specs_) out.push_back(s.name);
    return out;
  }

 private:
  std::string what_, key_;
  std::vector<Spec> specs_;
};

}  // namespace lnt
