// Loading and validating experiment configs: TOML file + key=value overrides.
// All validation lives here; every error is a ConfigError naming the key and
// what is allowed.
#pragma once

#include <string>
#include <vector>

#include "lnt/config/config.hpp"

namespace lnt {

// Load `path` and apply overrides ("section.key=value", value in TOML syntax;
// a bare word is taken as a string). Throws ConfigError.
ExperimentConfig load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from TOML text; `source` names it in messages.
ExperimentConfig parse_config(const std::string& toml_text, const std::vector<std::string>& overrides = {},
                              const std::string& source = "config");

// The resolved config as TOML (every field, derived values included), loadable again.
std::string to_toml(const ExperimentConfig& config);

}  // namespace lnt
