// TOML loading, overrides and validation of the experiment config.
#include "lnt/config/config_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "config/toml_fields.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/python_envs.hpp"

namespace lnt {
namespace {

using toml_fields::join;

const std::vector<std::string> kSections{"run", "env", "lnt", "forward", "reset", "failure"};

const toml::table* section_table(const toml::table& root, const std::string& name) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) throw ConfigError(name + ": must be a section [" + name + "], not a value");
  return n->as_table();
}

// Where AgentConfig::kDefaultAlgo stands among the registered algorithms.
size_t default_algo_index(const std::vector<std::string>& algos) {
  return static_cast<size_t>(std::find(algos.begin(), algos.end(), AgentConfig::kDefaultAlgo) - algos.begin());
}

// An agent section: `algo` first, then the defaults of that algorithm for the
// role, read over with its field list.
AgentConfig read_agent(const toml::table* table, const std::string& name, AgentRole role) {
  toml_fields::Reader s(table, name);
  const std::vector<std::string> algos = AgentRegistry::global().names();
  size_t index = default_algo_index(algos);
  s.choice_index("algo", index, algos, nullptr);
  AgentConfig agent = AgentConfig::of(algos[index], role);
  AgentRegistry::global().get(agent.algo).fields(s, agent.settings);
  // a key of another algorithm, left over when a config or an override switched algo
  s.finish([&](const std::string& key) -> std::string {
    for (const KeyDoc& k : config_keys())
      if (k.section == name && !k.algo.empty() && k.algo != agent.algo && k.key == key)
        return "it belongs to algo = \"" + k.algo + "\", and this [" + name + "] has algo = \"" + agent.algo + "\"";
    return "";
  });
  return agent;
}

toml::table agent_table(const AgentConfig& a) {
  toml_fields::Writer w;
  w.table.insert("algo", a.algo);
  std::any settings = a.settings;
  AgentRegistry::global().get(a.algo).fields(w, settings);
  return std::move(w.table);
}

// Read one section of plain fields ([run], [env], [lnt], [failure]).
template <class S>
void read_section(const toml::table& root, const std::string& name, S& section) {
  toml_fields::Reader s(section_table(root, name), name);
  section.fields(s);
  s.finish();
}

// [env]: its own keys, then the parameters its environment declares (EnvSpec::parameters), read
// and checked as keys of the same section. Of an environment not registered, only its own keys
// are read: the unknown name is the message, given when the config is resolved.
EnvConfig read_env(const toml::table& root) {
  EnvConfig env;
  toml_fields::Reader s(section_table(root, "env"), "env");
  env.fields(s);
  if (!env.python.empty()) env.name = require_python_env(env.python, ReadingRunFolder::active());
  const EnvSpec* spec = EnvRegistry::global().find(env.name);
  if (!spec) return env;
  for (const EnvParameter& p : spec->parameters) {
    const char* key = p.name.c_str();
    if (!s.has(p.name)) {
      s.also(key);  // allowed, and named in the list of allowed keys
      continue;
    }
    double value = p.value;
    if (p.type == EnvParameter::Type::boolean) {
      bool b = value != 0.0;
      s.boolean(key, b, nullptr);
      value = b ? 1.0 : 0.0;
    } else if (p.type == EnvParameter::Type::integer) {
      int64_t i = static_cast<int64_t>(value);
      s.integer(key, i,
                IntRange{static_cast<int64_t>(std::ceil(p.range.min)), static_cast<int64_t>(std::floor(p.range.max))},
                nullptr);
      value = static_cast<double>(i);
    } else {
      s.number(key, value, p.range, nullptr);
    }
    env.parameters[p.name] = value;
  }
  s.finish();
  return env;
}

// [env] as written to config.toml: its own keys and every parameter's value.
toml::table env_table(const EnvConfig& env) {
  toml_fields::Writer w;
  EnvConfig copy = env;
  copy.fields(w);
  const EnvSpec* spec = EnvRegistry::global().find(env.name);
  for (const auto& [key, value] : env.parameters) {
    const EnvParameter* p = spec ? spec->parameter(key) : nullptr;
    if (p && p->type == EnvParameter::Type::boolean)
      w.table.insert(key, value != 0.0);
    else if (p && p->type == EnvParameter::Type::integer)
      w.table.insert(key, static_cast<int64_t>(value));
    else
      w.table.insert(key, value);
  }
  return std::move(w.table);
}

template <class S>
toml::table section_toml(S section) {
  toml_fields::Writer w;
  section.fields(w);
  return std::move(w.table);
}

ExperimentConfig from_table(const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(kSections.begin(), kSections.end(), key) == kSections.end())
      throw ConfigError(key + ": unknown section or key at the top level; allowed sections: [" + join(kSections) + "]");
  }
  ExperimentConfig c;
  read_section(root, "run", c.run);
  c.env = read_env(root);
  read_section(root, "lnt", c.lnt);
  c.forward = read_agent(section_table(root, "forward"), "forward", AgentRole::forward);
  c.reset = read_agent(section_table(root, "reset"), "reset", AgentRole::reset);
  read_section(root, "failure", c.failure);
  resolve_config(c);
  return c;
}

// Whether section.key holds text (a string or a choice) in the sections whose keys are fixed:
// an override of it takes its value as written ("run.name=2024" names a run "2024").
class TextKeys : public FieldVisitor {
 public:
  explicit TextKeys(std::string key) : key_(std::move(key)) {}
  bool found = false;
  void integer(const char*, int64_t&, IntRange, const char*) override {}
  void number(const char*, double&, RealRange, const char*) override {}
  void optional_number(const char*, double&, const char*) override {}
  void boolean(const char*, bool&, const char*) override {}
  void string(const char* key, std::string&, bool, const char*) override { found = found || key_ == key; }
  void integer_list(const char*, std::vector<int64_t>&, IntRange, const char*) override {}
  void string_list(const char*, std::vector<std::string>&, const char*) override {}
  void choice_index(const char* key, size_t&, const std::vector<std::string>&, const char*) override {
    found = found || key_ == key;
  }
  void require(bool, const char*, const std::string&) override {}

 private:
  std::string key_;
};

bool is_text_key(const std::string& section, const std::string& key) {
  TextKeys keys(key);
  ExperimentConfig c;
  if (section == "run") c.run.fields(keys);
  if (section == "env") c.env.fields(keys);
  if (section == "lnt") c.lnt.fields(keys);
  if (section == "failure") c.failure.fields(keys);
  if ((section == "forward" || section == "reset") && key == "algo") return true;
  return keys.found;
}

void apply_override(toml::table& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + text + "': expected section.key=value, e.g. run.seed=3");
  const std::string path = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  const auto dot = path.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == path.size() || path.find('.', dot + 1) != std::string::npos)
    throw ConfigError("override '" + text + "': the key must be section.key, e.g. lnt.safety=0.5");
  const std::string section = path.substr(0, dot), key = path.substr(dot + 1);
  if (std::find(kSections.begin(), kSections.end(), section) == kSections.end())
    throw ConfigError("override '" + text + "': unknown section '" + section +
                      "'; allowed sections: " + join(kSections));

  // a TOML value if it parses as one, otherwise the bare text as a string; a text key's value is
  // its text as written unless it is a quoted TOML string
  toml::table parsed;
  bool is_toml = true;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    is_toml = false;
  }
  if (is_toml && !parsed.get("v")->is_string() && is_text_key(section, key)) is_toml = false;
  toml::node* existing = root.get(section);
  if (existing && !existing->is_table())
    throw ConfigError(section + ": must be a section [" + section + "], not a value");
  if (!existing) root.insert(section, toml::table{});
  toml::table& target = *root.get(section)->as_table();
  if (is_toml)
    target.insert_or_assign(key, *parsed.get("v"));
  else
    target.insert_or_assign(key, value);
}

ExperimentConfig parse_root(toml::table root, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) apply_override(root, o);
  return from_table(root);
}

}  // namespace

namespace {

// The TOML of a config's text; ConfigError at FILE:LINE:COLUMN when it is malformed.
toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(source + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                      ": malformed TOML: " + std::string(e.description()));
  }
}

}  // namespace

ExperimentConfig parse_config(const std::string& text, const std::vector<std::string>& overrides,
                              const std::string& source) {
  return parse_root(parse_toml(text, source), overrides);
}

RunConfig load_run_settings(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path + ": malformed TOML: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o);
  RunConfig run;
  read_section(root, "run", run);
  return run;
}

ExperimentConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError("config file '" + path + "' does not exist");
  if (std::filesystem::is_directory(path, ec)) throw ConfigError("config file '" + path + "' is a folder");
  std::ifstream in(path);
  if (!in) throw ConfigError("config file '" + path + "' cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  toml::table root = parse_toml(buffer.str(), path);
  // a run of a config file is named after the file, as `lnt sweep` names it: STEM-seedN
  const bool named = std::any_of(overrides.begin(), overrides.end(),
                                 [](const std::string& o) { return o.rfind("run.name=", 0) == 0; }) ||
                     root["run"]["name"].is_string();
  ExperimentConfig config = parse_root(std::move(root), overrides);
  if (!named) config.run.name = std::filesystem::path(path).stem().string() + "-seed" + std::to_string(config.run.seed);
  return config;
}

std::string to_toml(const ExperimentConfig& config) {
  ExperimentConfig c = config;
  resolve_config(c);
  const toml::table root{{"run", section_toml(c.run)},    {"env", env_table(c.env)},
                         {"lnt", section_toml(c.lnt)},    {"forward", agent_table(c.forward)},
                         {"reset", agent_table(c.reset)}, {"failure", section_toml(c.failure)}};
  std::ostringstream out;
  out << "# Resolved lnt config: every value the run used, derived ones included.\n" << root << "\n";
  return out.str();
}

std::vector<KeyDoc> config_keys() {
  ExperimentConfig c;
  std::vector<KeyDoc> keys;
  auto add = [&keys](const std::string& name, auto section) {
    toml_fields::KeyLister lister(name, "");
    section.fields(lister);
    keys.insert(keys.end(), lister.keys.begin(), lister.keys.end());
  };
  add("run", c.run);
  add("env", c.env);
  add("lnt", c.lnt);
  for (const auto& [name, role] : {std::pair{"forward", AgentRole::forward}, std::pair{"reset", AgentRole::reset}}) {
    toml_fields::KeyLister algo(name, "");
    std::vector<std::string> algos = AgentRegistry::global().names();
    size_t index = default_algo_index(algos);
    algo.choice_index("algo", index, algos, "Learning algorithm; the keys below depend on it.");
    keys.insert(keys.end(), algo.keys.begin(), algo.keys.end());
    for (const AgentSpec& spec : AgentRegistry::global().all()) {
      toml_fields::KeyLister lister(name, spec.name);
      std::any settings = spec.defaults(role);
      spec.fields(lister, settings);
      keys.insert(keys.end(), lister.keys.begin(), lister.keys.end());
    }
  }
  add("failure", c.failure);
  return keys;
}

}  // namespace lnt
