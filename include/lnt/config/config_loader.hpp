// Loading and validating experiment configs: TOML file + key=value overrides,
// read with each section's field list, then resolved (resolve_config). Every
// error is a ConfigError naming the key and what is allowed.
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

// The [run] section of `path` with overrides, read alone: no environment is looked up, so that a
// sweep's status and tables need none a plugin registers. Throws ConfigError.
RunConfig load_run_settings(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved config as TOML (every field, derived values included), loadable again.
std::string to_toml(const ExperimentConfig& config);

// One documented config key, as `lnt keys` prints it.
struct KeyDoc {
  std::string section;  // "run", "env", "lnt", "forward" or "reset".
  std::string algo;     // Agent sections: the algorithm the key belongs to; empty otherwise.
  std::string key;
  std::string type;           // "integer", "number", "boolean", "string", "integer array", ...
  std::string default_value;  // In TOML syntax ("unset" for an optional number).
  std::string allowed;        // Range or choices.
  std::string doc;            // One line.
};

// Every key of every section, from the sections' field lists; an agent
// section's keys once per registered algorithm, with that role's defaults.
std::vector<KeyDoc> config_keys();

}  // namespace lnt
