// TOML loading, overrides and validation of the experiment config.
#include "lnt/config/config_loader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "lnt/core/error.hpp"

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

// "must be ..." of a range, in messages and in `lnt keys`.
std::string describe(IntRange r) {
  if (r.max == INT64_MAX) return ">= " + std::to_string(r.min);
  return "between " + std::to_string(r.min) + " and " + std::to_string(r.max);
}

std::string describe(RealRange r) {
  std::string bounds;
  if (std::isfinite(r.min)) bounds += (r.open_min ? "> " : ">= ") + format_number(r.min);
  if (std::isfinite(r.max))
    bounds += (bounds.empty() ? "" : " and ") + std::string(r.open_max ? "< " : "<= ") + format_number(r.max);
  return bounds.empty() ? "any finite number" : bounds;
}

// Reads the keys of one section with the section's field list, checking
// type and range, and remembers every key it was asked for so that anything
// else is reported as unknown.
class Section : public FieldVisitor {
 public:
  Section(const toml::table* table, std::string name) : table_(table), name_(std::move(name)) {}

  void integer(const char* key, int64_t& out, IntRange range, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    const auto v = n->value_exact<int64_t>();
    if (!v) fail(key, "must be an integer, got " + type_name(*n));
    if (*v < range.min || *v > range.max)
      fail(key, "= " + std::to_string(*v) + " is out of range: must be " + describe(range));
    out = *v;
  }

  void number(const char* key, double& out, RealRange range, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    out = read_number(key, *n, range);
  }

  void optional_number(const char* key, double& out, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    out = read_number(key, *n, RealRange{});
  }

  void boolean(const char* key, bool& out, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    const auto v = n->value_exact<bool>();
    if (!v) fail(key, "must be true or false, got " + type_name(*n));
    out = *v;
  }

  void string(const char* key, std::string& out, bool allow_empty, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    const auto v = n->value_exact<std::string>();
    if (!v) fail(key, "must be a string, got " + type_name(*n));
    if (!allow_empty && v->empty()) fail(key, "must not be empty");
    out = *v;
  }

  void choice_index(const char* key, size_t& index, const std::vector<std::string>& names, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    std::vector<std::string> quoted;
    for (const auto& name : names) quoted.push_back("\"" + name + "\"");
    const auto v = n->value_exact<std::string>();
    if (!v) fail(key, "must be one of " + join(quoted) + ", got " + type_name(*n));
    for (size_t i = 0; i < names.size(); ++i)
      if (*v == names[i]) {
        index = i;
        return;
      }
    fail(key, "= \"" + *v + "\" is not allowed; allowed values: " + join(quoted));
  }

  void integer_list(const char* key, std::vector<int64_t>& out, IntRange each, const char*) override {
    const toml::node* n = get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail(key, "must be an array of integers, e.g. [64, 64], got " + type_name(*n));
    std::vector<int64_t> values;
    for (const toml::node& e : *a) {
      const auto v = e.value_exact<int64_t>();
      if (!v) fail(key, "must be an array of integers, e.g. [64, 64]; found " + type_name(e));
      if (*v < each.min || *v > each.max)
        fail(key, "has " + std::to_string(*v) + ", out of range: each entry must be " + describe(each));
      values.push_back(*v);
    }
    out = std::move(values);
  }

  void string_list(const char* key, std::vector<std::string>& out, const char*) override {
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

  void require(bool holds, const char* key, const std::string& what) override {
    if (!holds) fail(key, what);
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

  double read_number(const char* key, const toml::node& n, RealRange range) {
    double v;
    if (auto f = n.value_exact<double>())
      v = *f;
    else if (auto i = n.value_exact<int64_t>())
      v = static_cast<double>(*i);
    else
      fail(key, "must be a number, got " + type_name(n));
    if (!std::isfinite(v)) fail(key, "must be a finite number, got " + format_number(v));
    const bool low = range.open_min ? v <= range.min : v < range.min;
    const bool high = range.open_max ? v >= range.max : v > range.max;
    if (low || high) fail(key, "= " + format_number(v) + " is out of range: must be " + describe(range));
    return v;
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

const std::vector<std::string> kSections{"run", "env", "lnt", "forward", "reset", "failure"};

const toml::table* section_table(const toml::table& root, const std::string& name) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) throw ConfigError(name + ": must be a section [" + name + "], not a value");
  return n->as_table();
}

// Writes fields into a TOML table, with the same field lists as Section.
class TableWriter : public FieldVisitor {
 public:
  void integer(const char* key, int64_t& v, IntRange, const char*) override { table.insert(key, v); }
  void number(const char* key, double& v, RealRange, const char*) override { table.insert(key, v); }
  void optional_number(const char* key, double& v, const char*) override {
    if (is_set(v)) table.insert(key, v);
  }
  void boolean(const char* key, bool& v, const char*) override { table.insert(key, v); }
  void string(const char* key, std::string& v, bool, const char*) override { table.insert(key, v); }
  void integer_list(const char* key, std::vector<int64_t>& v, IntRange, const char*) override {
    toml::array a;
    for (auto x : v) a.push_back(x);
    table.insert(key, a);
  }
  void string_list(const char* key, std::vector<std::string>& v, const char*) override {
    if (v.empty()) return;  // an empty list is the default: left out
    toml::array a;
    for (const auto& x : v) a.push_back(x);
    table.insert(key, a);
  }
  void choice_index(const char* key, size_t& index, const std::vector<std::string>& names, const char*) override {
    table.insert(key, names[index]);
  }
  void require(bool, const char*, const std::string&) override {}
  toml::table table;
};

// Documents fields: key, type, default (the visited value), allowed values, doc.
class KeyLister : public FieldVisitor {
 public:
  KeyLister(std::string section, std::string algo) : section_(std::move(section)), algo_(std::move(algo)) {}

  void integer(const char* key, int64_t& v, IntRange r, const char* doc) override {
    add(key, "integer", std::to_string(v), describe(r), doc);
  }
  void number(const char* key, double& v, RealRange r, const char* doc) override {
    add(key, "number", format_number(v), describe(r), doc);
  }
  void optional_number(const char* key, double& v, const char* doc) override {
    add(key, "number", is_set(v) ? format_number(v) : "unset", "any finite number, or unset", doc);
  }
  void boolean(const char* key, bool& v, const char* doc) override {
    add(key, "boolean", v ? "true" : "false", "true or false", doc);
  }
  void string(const char* key, std::string& v, bool allow_empty, const char* doc) override {
    add(key, "string", "\"" + v + "\"", allow_empty ? "any string" : "a non-empty string", doc);
  }
  void integer_list(const char* key, std::vector<int64_t>& v, IntRange r, const char* doc) override {
    std::string text;
    for (auto x : v) text += (text.empty() ? "" : ", ") + std::to_string(x);
    add(key, "integer array", "[" + text + "]", "each " + describe(r), doc);
  }
  void string_list(const char* key, std::vector<std::string>& v, const char* doc) override {
    std::string text;
    for (const auto& x : v) text += (text.empty() ? "" : ", ") + ("\"" + x + "\"");
    add(key, "string array", "[" + text + "]", "strings", doc);
  }
  void choice_index(const char* key, size_t& index, const std::vector<std::string>& names, const char* doc) override {
    add(key, "string", "\"" + names[index] + "\"", "one of " + join(names), doc);
  }
  void require(bool, const char*, const std::string&) override {}

  std::vector<KeyDoc> keys;

 private:
  void add(const char* key, std::string type, std::string default_value, std::string allowed, const char* doc) {
    keys.push_back({section_, algo_, key, std::move(type), std::move(default_value), std::move(allowed),
                    doc ? doc : ""});
  }
  std::string section_, algo_;
};

// Where AgentConfig::kDefaultAlgo stands among the registered algorithms.
size_t default_algo_index(const std::vector<std::string>& algos) {
  return static_cast<size_t>(std::find(algos.begin(), algos.end(), AgentConfig::kDefaultAlgo) - algos.begin());
}

// An agent section: `algo` first, then the defaults of that algorithm for the
// role, read over with its field list.
AgentConfig read_agent(const toml::table* table, const std::string& name, AgentRole role) {
  Section s(table, name);
  const std::vector<std::string> algos = AgentRegistry::global().names();
  size_t index = default_algo_index(algos);
  s.choice_index("algo", index, algos, nullptr);
  AgentConfig agent = AgentConfig::of(algos[index], role);
  AgentRegistry::global().get(agent.algo).fields(s, agent.settings);
  s.finish();
  return agent;
}

toml::table agent_table(const AgentConfig& a) {
  TableWriter w;
  w.table.insert("algo", a.algo);
  std::any settings = a.settings;
  AgentRegistry::global().get(a.algo).fields(w, settings);
  return std::move(w.table);
}

// Read one section of plain fields ([run], [env], [lnt], [failure]).
template <class S>
void read_section(const toml::table& root, const std::string& name, S& section) {
  Section s(section_table(root, name), name);
  section.fields(s);
  s.finish();
}

template <class S>
toml::table section_toml(S section) {
  TableWriter w;
  section.fields(w);
  return std::move(w.table);
}

ExperimentConfig from_table(const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(kSections.begin(), kSections.end(), key) == kSections.end())
      throw ConfigError(key + ": unknown section or key at the top level; allowed sections: [" + join(kSections) +
                        "]");
  }
  ExperimentConfig c;
  read_section(root, "run", c.run);
  read_section(root, "env", c.env);
  read_section(root, "lnt", c.lnt);
  c.forward = read_agent(section_table(root, "forward"), "forward", AgentRole::forward);
  c.reset = read_agent(section_table(root, "reset"), "reset", AgentRole::reset);
  read_section(root, "failure", c.failure);
  resolve_config(c);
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

std::string to_toml(const ExperimentConfig& config) {
  ExperimentConfig c = config;
  resolve_config(c);
  const toml::table root{{"run", section_toml(c.run)},
                         {"env", section_toml(c.env)},
                         {"lnt", section_toml(c.lnt)},
                         {"forward", agent_table(c.forward)},
                         {"reset", agent_table(c.reset)},
                         {"failure", section_toml(c.failure)}};
  std::ostringstream out;
  out << "# Resolved lnt config: every value the run used, derived ones included.\n" << root << "\n";
  return out.str();
}

std::vector<KeyDoc> config_keys() {
  ExperimentConfig c;
  std::vector<KeyDoc> keys;
  auto add = [&keys](const std::string& name, auto section) {
    KeyLister lister(name, "");
    section.fields(lister);
    keys.insert(keys.end(), lister.keys.begin(), lister.keys.end());
  };
  add("run", c.run);
  add("env", c.env);
  add("lnt", c.lnt);
  for (const auto& [name, role] : {std::pair{"forward", AgentRole::forward}, std::pair{"reset", AgentRole::reset}}) {
    KeyLister algo(name, "");
    std::vector<std::string> algos = AgentRegistry::global().names();
    size_t index = default_algo_index(algos);
    algo.choice_index("algo", index, algos, "Learning algorithm; the keys below depend on it.");
    keys.insert(keys.end(), algo.keys.begin(), algo.keys.end());
    for (const AgentSpec& spec : AgentRegistry::global().all()) {
      KeyLister lister(name, spec.name);
      std::any settings = spec.defaults(role);
      spec.fields(lister, settings);
      keys.insert(keys.end(), lister.keys.begin(), lister.keys.end());
    }
  }
  add("failure", c.failure);
  return keys;
}

}  // namespace lnt
