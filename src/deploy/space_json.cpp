// Spaces to and from JSON.
#include "lnt/deploy/space_json.hpp"

#include <cmath>
#include <limits>

#include "lnt/core/error.hpp"

namespace lnt {

namespace {

nlohmann::json bounds(const std::vector<float>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (float v : values) {
    if (std::isinf(v))
      out.push_back(v > 0 ? "inf" : "-inf");
    else
      out.push_back(v);
  }
  return out;
}

std::vector<float> bounds_from(const nlohmann::json& json) {
  std::vector<float> out;
  for (const auto& v : json) {
    if (v.is_number())
      out.push_back(v.get<float>());
    else if (v == "inf" || v == "-inf")
      out.push_back(v == "inf" ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
    else
      throw UserError("a space's bound is not a number, \"inf\" or \"-inf\": " + v.dump());
  }
  return out;
}

}  // namespace

nlohmann::json space_json(const Space& space) {
  if (space.is_discrete()) return {{"kind", "discrete"}, {"n", space.n}};
  return {{"kind", "box"}, {"low", bounds(space.low)}, {"high", bounds(space.high)}};
}

Space space_from_json(const nlohmann::json& json) {
  try {
    if (json.at("kind") == "discrete") return Space::discrete(json.at("n").get<int64_t>());
    if (json.at("kind") == "box") return Space::box(bounds_from(json.at("low")), bounds_from(json.at("high")));
  } catch (const nlohmann::json::exception& e) {
    throw UserError(std::string("not a space: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("not a space: ") + e.what());
  }
  throw UserError("not a space: kind is neither \"discrete\" nor \"box\"");
}

}  // namespace lnt
