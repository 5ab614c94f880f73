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
  virtual void choice_index(const char* key, size_t& index, const std::vector<std::string>& names,
                            const char* doc) = 0;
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

}  // namespace lnt
