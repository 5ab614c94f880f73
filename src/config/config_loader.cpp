// TOML loading, overrides and validation of the experiment config.
#include "lnt/config/config_loader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "lnt/core/error.hpp"
#include "lnt/envs/gridworld.hpp"

namespace lnt {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Reads the keys of one section, checking type and range, and remembers
// every key it was asked for so that anything else is reported as unknown.
class Section {
 public:
  Section(const toml::table* table, std::string name) : table_(table), name_(std::move(name)) {}

  void integer(const char* key, int64_t& out, int64_t min, int64_t max = INT64_MAX) {
    const toml::node* n = get(key);
    if (!n) return;
    const auto v = n->value_exact<int64_t>();
    if (!v) fail(key, "must be an integer, got " + type_name(*n));
    if (*v < min || *v > max)
      fail(key, "= " + std::to_string(*v) + " is out of range: must be " + range(min, max));
    out = *v;
  }

  // A float; integers are accepted. `open_min` excludes min itself.
  void number(const char* key, double& out, double min, double max, bool open_min = false,
              bool open_max = false) {
    const toml::node* n = get(key);
    if (!n) return;
    out = read_number(key, *n, min, max, open_min, open_max);
  }

  void optional_number(const char* key, std::optional<double>& out) {
    const toml::node* n = get(key);
    if (!n) return;
    out = read_number(key, *n, -HUGE_VAL, HUGE_VAL, false, false);
  }

  void boolean(const char* key, bool& out) {
    const toml::node* n = get(key);
    if (!n) return;
    const auto v = n->value_exact<bool>();
    if (!v) fail(key, "must be true or false, got " + type_name(*n));
    out = *v;
  }

  void string(const char* key, std::string& out, bool allow_empty = true) {
    const toml::node* n = get(key);
    if (!n) return;
    const auto v = n->value_exact<std::string>();
    if (!v) fail(key, "must be a string, got " + type_name(*n));
    if (!allow_empty && v->empty()) fail(key, "must not be empty");
    out = *v;
  }

  template <class E>
  void choice(const char* key, E& out, const std::vector<std::pair<std::string, E>>& choices) {
    const toml::node* n = get(key);
    if (!n) return;
    std::vector<std::string> names;
    for (const auto& [name, value] : choices) names.push_back("\"" + name + "\"");
    const auto v = n->value_exact<std::string>();
    if (!v) fail(key, "must be one of " + join(names) + ", got " + type_name(*n));
    for (const auto& [name, value] : choices)
      if (*v == name) {
        out = value;
        return;
      }
    fail(key, "= \"" + *v + "\" is not allowed; allowed values: " + join(names));
  }

  void integer_list(const char* key, std::vector<int64_t>& out, int64_t min, int64_t max) {
    const toml::node* n = get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "must be an array of integers, e.g. [64, 64], got " + type_name(*n));
    std::vector<int64_t> values;
    for (const toml::node& e : *a) {
      const auto v = e.value_exact<int64_t>();
      if (!v) fail(key, "must be an array of integers, e.g. [64, 64]; found " + type_name(e));
      if (*v < min || *v > max)
        fail(key, "has " + std::to_string(*v) + ", out of range: each entry must be " + range(min, max));
      values.push_back(*v);
    }
    out = std::move(values);
  }

  void string_list(const char* key, std::vector<std::string>& out) {
    const toml::node* n = get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "must be an array of strings, got " + type_name(*n));
    std::vector<std::string> values;
    for (const toml::node& e : *a) {
      const auto v = e.value_exact<std::string>();
      if (!v) fail(key, "must be an array of strings; found " + type_name(e));
      values.push_back(*v);
    }
    out = std::move(values);
  }

  // Report keys of the section that no reader asked for.
  void finish() const {
    if (!table_) return;
    for (auto&& [k, v] : *table_) {
      const std::string key(k.str());
      if (!asked_.count(key)) {
        std::vector<std::string> allowed(asked_.begin(), asked_.end());
        throw ConfigError(name_ + "." + key + ": unknown key; allowed keys in [" + name_ + "]: " + join(allowed));
      }
    }
  }

  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw ConfigError(name_ + "." + key + " " + what);
  }

 private:
  const toml::node* get(const char* key) {
    asked_.insert(key);
    return table_ ? table_->get(key) : nullptr;
  }

  double read_number(const char* key, const toml::node& n, double min, double max, bool open_min,
                     bool open_max) {
    double v;
    if (auto f = n.value_exact<double>())
      v = *f;
    else if (auto i = n.value_exact<int64_t>())
      v = static_cast<double>(*i);
    else
      fail(key, "must be a number, got " + type_name(n));
    if (!std::isfinite(v)) fail(key, "must be a finite number, got " + format_number(v));
    const bool low = open_min ? v <= min : v < min;
    const bool high = open_max ? v >= max : v > max;
    if (low || high) {
      std::string bounds;
      if (std::isfinite(min)) bounds += (open_min ? "> " : ">= ") + format_number(min);
      if (std::isfinite(max)) bounds += (bounds.empty() ? "" : " and ") + std::string(open_max ? "< " : "<= ") + format_number(max);
      fail(key, "= " + format_number(v) + " is out of range: must be " + bounds);
    }
    return v;
  }

  static std::string range(int64_t min, int64_t max) {
    if (max == INT64_MAX) return ">= " + std::to_string(min);
    return "between " + std::to_string(min) + " and " + std::to_string(max);
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }

  const toml::table* table_;
  std::string name_;
  std::set<std::string> asked_;
};

const std::vector<std::string> kSections{"run", "env", "lnt", "forward", "reset"};

const toml::table* section_table(const toml::table& root, const std::string& name) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) throw ConfigError(name + ": must be a section [" + name + "], not a value");
  return n->as_table();
}

// Writes fields into a TOML table; the same visitor calls as Section, so that
// one list of fields per config struct serves both reading and writing.
class TableWriter {
 public:
  void integer(const char* key, const int64_t& v, int64_t, int64_t = INT64_MAX) { table.insert(key, v); }
  void number(const char* key, const double& v, double, double, bool = false, bool = false) { table.insert(key, v); }
  void optional_number(const char* key, const std::optional<double>& v) {
    if (v) table.insert(key, *v);
  }
  void boolean(const char* key, const bool& v) { table.insert(key, v); }
  void integer_list(const char* key, const std::vector<int64_t>& v, int64_t, int64_t) {
    toml::array a;
    for (auto x : v) a.push_back(x);
    table.insert(key, a);
  }
  template <class E>
  void choice(const char* key, const E& v, const std::vector<std::pair<std::string, E>>& choices) {
    for (const auto& [name, value] : choices)
      if (value == v) table.insert(key, name);
  }
  toml::table table;
};

const std::vector<std::pair<std::string, EnsembleBatches>> kEnsembleBatches{
    {"independent", EnsembleBatches::independent}, {"shared", EnsembleBatches::shared}};
const std::vector<std::pair<std::string, Algo>> kAlgos{
    {"ddqn", Algo::ddqn}, {"sac", Algo::sac}, {"td3", Algo::td3}, {"ddpg", Algo::ddpg}};
const std::vector<std::pair<std::string, DdpgNoise>> kDdpgNoises{
    {"gaussian", DdpgNoise::gaussian}, {"ornstein_uhlenbeck", DdpgNoise::ornstein_uhlenbeck}};

// The keys of each agent config, with their ranges: one list for reading and writing.
template <class V, class C>
void replay_fields(V& v, C& c) {
  v.number("gamma", c.gamma, 0.0, 1.0, false, /*open_max=*/true);
  v.integer("batch_size", c.batch_size, 1, 1 << 20);
  v.integer("buffer_size", c.buffer_size, 1, int64_t{1} << 32);
  v.integer("learning_starts", c.learning_starts, 0);
  v.integer("train_every", c.train_every, 1);
  v.integer("ensemble_size", c.ensemble_size, 1, 64);
  v.choice("ensemble_batches", c.ensemble_batches, kEnsembleBatches);
}

template <class V, class D>
void ddqn_fields(V& v, D& d) {
  v.integer_list("hidden", d.hidden, 1, 8192);
  v.number("learning_rate", d.learning_rate, 0.0, 1.0, /*open_min=*/true);
  replay_fields(v, d);
  v.integer("target_update_period", d.target_update_period, 1);
  v.number("epsilon_start", d.epsilon_start, 0.0, 1.0);
  v.number("epsilon_end", d.epsilon_end, 0.0, 1.0);
  v.integer("epsilon_decay_steps", d.epsilon_decay_steps, 0);
}

template <class V, class B>
void actor_critic_fields(V& v, B& b) {
  v.integer_list("hidden", b.hidden, 1, 8192);
  v.number("actor_learning_rate", b.actor_learning_rate, 0.0, 1.0, /*open_min=*/true);
  v.number("critic_learning_rate", b.critic_learning_rate, 0.0, 1.0, /*open_min=*/true);
  v.number("tau", b.tau, 0.0, 1.0, /*open_min=*/true);
  replay_fields(v, b);
}

template <class V, class A>
void algorithm_fields(V& v, A& a) {
  switch (a.algo) {
    case Algo::ddqn:
      ddqn_fields(v, a.ddqn);
      break;
    case Algo::sac:
      actor_critic_fields(v, a.sac.base);
      v.number("alpha_learning_rate", a.sac.alpha_learning_rate, 0.0, 1.0, /*open_min=*/true);
      v.number("initial_alpha", a.sac.initial_alpha, 0.0, 1e6, /*open_min=*/true);
      v.boolean("autotune", a.sac.autotune);
      v.optional_number("target_entropy", a.sac.target_entropy);
      v.boolean("backup_entropy", a.sac.backup_entropy);
      break;
    case Algo::td3:
      actor_critic_fields(v, a.td3.base);
      v.number("exploration_noise", a.td3.exploration_noise, 0.0, 10.0);
      v.number("target_noise", a.td3.target_noise, 0.0, 10.0);
      v.number("noise_clip", a.td3.noise_clip, 0.0, 10.0);
      v.integer("policy_delay", a.td3.policy_delay, 1, 1000);
      break;
    case Algo::ddpg:
      actor_critic_fields(v, a.ddpg.base);
      v.choice("noise", a.ddpg.noise, kDdpgNoises);
      v.number("noise_sigma", a.ddpg.noise_sigma, 0.0, 10.0);
      v.number("ou_theta", a.ddpg.ou_theta, 0.0, 1e3);
      v.number("ou_dt", a.ddpg.ou_dt, 0.0, 1.0, /*open_min=*/true);
      break;
  }
}

void read_agent(const toml::table* table, const std::string& name, AgentConfig& agent) {
  Section s(table, name);
  s.choice<Algo>("algo", agent.algo, kAlgos);
  algorithm_fields(s, agent);
  s.finish();
  TableWriter resolved;  // the replay settings of whichever algorithm was chosen
  algorithm_fields(resolved, agent);
  const int64_t starts = resolved.table["learning_starts"].value_or(int64_t{0});
  const int64_t buffer = resolved.table["buffer_size"].value_or(int64_t{0});
  if (starts > buffer)
    s.fail("learning_starts", "= " + std::to_string(starts) + " is more than buffer_size = " + std::to_string(buffer) +
                                  ": the agent would never learn");
}

toml::table agent_table(const AgentConfig& a) {
  TableWriter w;
  w.choice("algo", a.algo, kAlgos);
  algorithm_fields(w, a);
  return w.table;
}

ExperimentConfig from_table(const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(kSections.begin(), kSections.end(), key) == kSections.end())
      throw ConfigError(key + ": unknown section or key at the top level; allowed sections: [" + join(kSections) +
                        "]");
  }
  ExperimentConfig c;
  {
    Section s(section_table(root, "run"), "run");
    s.string("name", c.run.name);
    s.string("output_dir", c.run.output_dir, /*allow_empty=*/false);
    s.integer("seed", c.run.seed, 0);
    s.integer("total_steps", c.run.total_steps, 1);
    s.integer("max_episodes", c.run.max_episodes, 0);
    s.integer("eval_every_steps", c.run.eval_every_steps, 0);
    s.integer("eval_episodes", c.run.eval_episodes, 1, 100000);
    s.integer("checkpoint_every_steps", c.run.checkpoint_every_steps, 0);
    s.number("progress_every_seconds", c.run.progress_every_seconds, 0.0, 1e6, /*open_min=*/true);
    s.finish();
    if (c.run.name.find('/') != std::string::npos) s.fail("name", "must not contain '/'");
    if (c.run.name == "." || c.run.name == "..") s.fail("name", "must name a folder, not '" + c.run.name + "'");
  }
  {
    Section s(section_table(root, "env"), "env");
    s.string("name", c.env.name, /*allow_empty=*/false);
    s.integer("horizon", c.env.horizon, 0, 1000000);
    s.string_list("map", c.env.map);
    s.string("reset_reward", c.env.reset_reward, /*allow_empty=*/true);
    s.finish();
    const EnvSpec& spec = EnvRegistry::global().get(c.env.name);
    validate_reset_reward(spec, c.env.reset_reward);
    if (!c.env.map.empty()) {
      if (!spec.accepts_map) throw ConfigError("env.map: environment '" + spec.name + "' does not take a map");
      validate_grid_map(c.env.map);
    }
  }
  {
    Section s(section_table(root, "lnt"), "lnt");
    s.choice<Mode>("mode", c.lnt.mode,
                   {{"lnt", Mode::lnt}, {"status_quo", Mode::status_quo}, {"forward_only", Mode::forward_only}});
    s.number("safety", c.lnt.safety, 0.0, 1.0, /*open_min=*/true, /*open_max=*/true);
    s.optional_number("q_min", c.lnt.q_min);
    s.integer("reset_attempts", c.lnt.reset_attempts, 1, 1000000);
    s.choice<AbortRule>("abort_rule", c.lnt.abort_rule,
                        {{"optimistic", AbortRule::optimistic},
                         {"realistic", AbortRule::realistic},
                         {"pessimistic", AbortRule::pessimistic}});
    s.boolean("share_experience", c.lnt.share_experience);
    s.boolean("parallel_updates", c.lnt.parallel_updates);
    s.boolean("update_when_idle", c.lnt.update_when_idle);
    s.boolean("explore_in_reset", c.lnt.explore_in_reset);
    s.boolean("abort_only_if_recoverable", c.lnt.abort_only_if_recoverable);
    s.boolean("hand_back", c.lnt.hand_back);
    s.optional_number("terminal_reset_value", c.lnt.terminal_reset_value);
    s.finish();
  }
  read_agent(section_table(root, "forward"), "forward", c.forward);
  read_agent(section_table(root, "reset"), "reset", c.reset);
  return c;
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
    throw ConfigError("override '" + text + "': unknown section '" + section + "'; allowed sections: " +
                      join(kSections));

  // a TOML value if it parses as one, otherwise the bare text as a string
  toml::table parsed;
  bool is_toml = true;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    is_toml = false;
  }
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

ExperimentConfig parse_config(const std::string& text, const std::vector<std::string>& overrides,
                              const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(source + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                      ": malformed TOML: " + std::string(e.description()));
  }
  return parse_root(std::move(root), overrides);
}

ExperimentConfig load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ConfigError("config file '" + path + "' does not exist");
  if (std::filesystem::is_directory(path, ec)) throw ConfigError("config file '" + path + "' is a folder");
  std::ifstream in(path);
  if (!in) throw ConfigError("config file '" + path + "' cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_config(buffer.str(), overrides, path);
}

std::string to_toml(const ExperimentConfig& c) {
  toml::array map;
  for (const auto& row : c.env.map) map.push_back(row);
  toml::table root{
      {"run", toml::table{{"name", c.run_name()},
                          {"output_dir", c.run.output_dir},
                          {"seed", c.run.seed},
                          {"total_steps", c.run.total_steps},
                          {"max_episodes", c.run.max_episodes},
                          {"eval_every_steps", c.run.eval_every_steps},
                          {"eval_episodes", c.run.eval_episodes},
                          {"checkpoint_every_steps", c.run.checkpoint_every_steps},
                          {"progress_every_seconds", c.run.progress_every_seconds}}},
      {"env", toml::table{{"name", c.env.name}, {"horizon", c.horizon()}}},
      {"lnt", toml::table{{"mode", to_string(c.lnt.mode)},
                          {"safety", c.lnt.safety},
                          {"q_min", c.q_min()},
                          {"reset_attempts", c.lnt.reset_attempts},
                          {"abort_rule", to_string(c.lnt.abort_rule)},
                          {"share_experience", c.lnt.share_experience},
                          {"parallel_updates", c.lnt.parallel_updates},
                          {"update_when_idle", c.lnt.update_when_idle},
                          {"explore_in_reset", c.lnt.explore_in_reset},
                          {"abort_only_if_recoverable", c.lnt.abort_only_if_recoverable},
                          {"hand_back", c.lnt.hand_back},
                          {"terminal_reset_value", c.terminal_reset_value()}}},
      {"forward", agent_table(c.forward)},
      {"reset", agent_table(c.reset)},
  };
  if (!map.empty()) root.get("env")->as_table()->insert("map", map);
  if (!c.env.reset_reward.empty()) root.get("env")->as_table()->insert("reset_reward", c.env.reset_reward);
  std::ostringstream out;
  out << "# Resolved lnt config: every value the run used, derived ones included.\n" << root << "\n";
  return out.str();
}

}  // namespace lnt
