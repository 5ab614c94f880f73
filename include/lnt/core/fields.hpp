// Config keys declared once. Each section struct ([run], [env], [lnt], an
// agent's settings) lists its fields in a member `fields(FieldVisitor&)`
// beside its members: the key, its allowed range or choices and a one-line
// doc; the default is the member's own initial value. One visitor reads and
// validates a TOML section with that list, one writes the resolved config
// back, one documents every key (`lnt keys`).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lnt/core/error.hpp"

namespace lnt {

// Inclusive bounds of an integer key.
struct IntRange {
  int64_t min = INT64_MIN;
  int64_t max = INT64_MAX;
};

// Bounds of a real key; `open_min`/`open_max` exclude the bound itself.
struct RealRange {
  double min = -HUGE_VAL;
  double max = HUGE_VAL;
  bool open_min = false;
  bool open_max = false;
};

// The value of a real key that is left unset (the doc of each such key says
// what unset means). A config cannot hold NaN, so it is never a real value.
inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
inline bool is_set(double value) { return !std::isnan(value); }

// The names an enumeration takes in configs, in the order they are listed.
template <class E>
using Choices = std::vector<std::pair<std::string, E>>;

// The config name of `value` in `choices` ("?" if it has none).
template <class E>
std::string name_of(const Choices<E>& choices, E value) {
  for (const auto& [name, v] : choices)
    if (v == value) return name;
  return "?";
}

// The value named `name` in `choices`; nullopt when it has none.
template <class E>
std::optional<E> value_of(const Choices<E>& choices, const std::string& name) {
  for (const auto& [n, v] : choices)
    if (n == name) return v;
  return std::nullopt;
}

// Visits the fields of one section. Values are passed by reference: a
// reader stores what the TOML says, a writer or documenter only looks.
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;

  virtual void integer(const char* key, int64_t& value, IntRange range, const char* doc) = 0;
  // Integers are accepted where a real is asked for.
  virtual void number(const char* key, double& value, RealRange range, const char* doc) = 0;
  // A real that may stay unset (kUnset); the doc says what unset means.
  virtual void optional_number(const char* key, double& value, const char* doc) = 0;
  virtual void boolean(const char* key, bool& value, const char* doc) = 0;
  virtual void string(const char* key, std::string& value, bool allow_empty, const char* doc) = 0;
  virtual void integer_list(const char* key, std::vector<int64_t>& value, IntRange each, const char* doc) = 0;
  virtual void string_list(const char* key, std::vector<std::string>& value, const char* doc) = 0;
  // One of `names`; `index` is the position of the value among them.
  virtual void choice_index(const char* key, size_t& index, const std::vector<std::string>& names, const char* doc) = 0;
  // A rule across fields: a reader rejects the section with "section.key what"
  // when `holds` is false; other visitors ignore it.
  virtual void require(bool holds, const char* key, const std::string& what) = 0;

  // An enumeration key, by the names of `choices`.
  template <class E>
  void choice(const char* key, E& value, const Choices<E>& choices, const char* doc) {
    std::vector<std::string> names;
    size_t index = 0;
    for (size_t i = 0; i < choices.size(); ++i) {
      names.push_back(choices[i].first);
      if (choices[i].second == value) index = i;
    }
    choice_index(key, index, names, doc);
    value = choices[index].second;
  }
};

// Checks a field list's integer ranges and rules (its `require` lines) on
// values that no reader read: set by code or by command-line flags. Throws ConfigError
// "<where><key> <what>" at the first rule that does not hold; after a flag
// prefix ("--slurm-") the key is written as its flag, with - for _.
class RuleChecker : public FieldVisitor {
 public:
  explicit RuleChecker(std::string where) : where_(std::move(where)) {}
  void integer(const char* key, int64_t& v, IntRange r, const char*) override {
    if (v < r.min || v > r.max)
      throw ConfigError(name(key) + " = " + std::to_string(v) + " is out of range: must be " +
                        (r.max == INT64_MAX ? ">= " + std::to_string(r.min)
                                            : "between " + std::to_string(r.min) + " and " + std::to_string(r.max)));
  }
  void number(const char*, double&, RealRange, const char*) override {}
  void optional_number(const char*, double&, const char*) override {}
  void boolean(const char*, bool&, const char*) override {}
  void string(const char*, std::string&, bool, const char*) override {}
  void integer_list(const char*, std::vector<int64_t>&, IntRange, const char*) override {}
  void string_list(const char*, std::vector<std::string>&, const char*) override {}
  void choice_index(const char*, size_t&, const std::vector<std::string>&, const char*) override {}
  void require(bool holds, const char* key, const std::string& what) override {
    if (!holds) throw ConfigError(name(key) + " " + what);
  }

 private:
  std::string name(const char* key) const {
    std::string out = where_ + key;
    if (where_.rfind("--", 0) == 0)
      for (size_t i = where_.size(); i < out.size(); ++i)
        if (out[i] == '_') out[i] = '-';
    return out;
  }

  std::string where_;
};

}  // namespace lnt
