// Field lists against TOML tables (internal to the library): a Reader reads and
// validates one table with a struct's fields(), naming "section.key" in every
// error and refusing keys the list lacks; a Writer writes the fields back; a
// KeyLister documents them (`lnt keys`). Run configs and experiment files are
// both read with them.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/fields.hpp"

namespace lnt::toml_fields {

inline std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

inline std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// "must be ..." of a range, in messages and in `lnt keys`.
inline std::string describe(IntRange r) {
  if (r.max == INT64_MAX) return ">= " + std::to_string(r.min);
  return "between " + std::to_string(r.min) + " and " + std::to_string(r.max);
}

inline std::string describe(RealRange r) {
  std::string bounds;
  if (std::isfinite(r.min)) bounds += (r.open_min ? "> " : ">= ") + format_number(r.min);
  if (std::isfinite(r.max))
    bounds += (bounds.empty() ? "" : " and ") + std::string(r.open_max ? "< " : "<= ") + format_number(r.max);
  return bounds.empty() ? "any finite number" : bounds;
}

// Reads the keys of one section with the section's field list, checking
// type and range, and remembers every key it was asked for so that anything
// else is reported as unknown.
class Reader : public FieldVisitor {
 public:
  Reader(const toml::table* table, std::string name) : table_(table), name_(std::move(name)) {}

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
    if (const auto text = n->value_exact<std::string>()) {  // "auto": derived, as if the key were absent
      if (*text != "auto") fail(key, "must be a number or \"auto\", got \"" + *text + "\"");
      out = kUnset;
      return;
    }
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

  // A key of the section that is read outside the field list (a nested table, say).
  void also(const char* key) { asked_.insert(key); }
  // Whether the section sets `key`.
  bool has(const std::string& key) const { return table_ && table_->get(key); }

  // Report keys of the section that no reader asked for.
  // `hint`, if given, says more of an unknown key (whose it is), or nothing. The message starts
  // with FILE:LINE of the key when it comes from a file, not an override.
  void finish(const std::function<std::string(const std::string&)>& hint = {}) const {
    if (!table_) return;
    for (auto&& [k, v] : *table_) {
      const std::string key(k.str());
      if (!asked_.count(key)) {
        std::vector<std::string> allowed(asked_.begin(), asked_.end());
        const std::string more = hint ? hint(key) : "";
        throw ConfigError(location(v) + name_ + "." + key + ": unknown key" + (more.empty() ? "" : ": " + more) +
                          "; allowed keys in [" + name_ + "]: " + join(allowed));
      }
    }
  }

  // "FILE:LINE: " of a value read from a file; empty for one an override set.
  static std::string location(const toml::node& n) {
    const toml::source_region& where = n.source();
    if (!where.path || where.path->empty() || where.begin.line == 0) return "";
    return *where.path + ":" + std::to_string(where.begin.line) + ": ";
  }

  // The message starts with FILE:LINE of the key when it comes from a file, as the unknown key's does.
  [[noreturn]] void fail(const char* key, const std::string& what) const {
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    throw ConfigError((n ? location(*n) : std::string()) + name_ + "." + key + " " + what);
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
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a float";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::table:
        return "a table";
      default:
        return "a date or time";
    }
  }

  const toml::table* table_;
  std::string name_;
  std::set<std::string> asked_;
};

// Writes fields into a TOML table, with the same field lists as Reader.
class Writer : public FieldVisitor {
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
    add(key, "number", is_set(v) ? format_number(v) : "unset", "any finite number, or \"auto\" (unset)", doc);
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
    keys.push_back(
        {section_, algo_, key, std::move(type), std::move(default_value), std::move(allowed), doc ? doc : ""});
  }
  std::string section_, algo_;
};

// Read `table` (null: an absent table, all defaults) into `s` with its field list; `also` are
// keys read elsewhere. Throws ConfigError naming "name.key".
template <class S>
void read(const toml::table* table, const std::string& name, S& s, const std::vector<const char*>& also = {}) {
  Reader reader(table, name);
  s.fields(reader);
  for (const char* key : also) reader.also(key);
  reader.finish();
}

// The keys of `s` (its values as the defaults) under `section`.
template <class S>
std::vector<KeyDoc> keys(const std::string& section, S s) {
  KeyLister lister(section, "");
  s.fields(lister);
  return lister.keys;
}

}  // namespace lnt::toml_fields
