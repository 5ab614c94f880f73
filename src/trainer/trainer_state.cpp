// The trainer's state in a checkpoint: counters, the failed resets in a row,
// the generator, where the system is and the action due next.
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "lnt/trainer/trainer.hpp"

namespace lnt {

void to_json(nlohmann::json& j, const TrainerCounters& c) {
  j = nlohmann::json::object();
  visit_counters(c, [&](const char* key, const auto& value, MissingCounter missing) {
    if (!(missing == MissingCounter::not_measured && value < 0)) j[key] = value;
  });
}

void from_json(const nlohmann::json& j, TrainerCounters& c) {
  visit_counters(c, [&](const char* key, auto& value, MissingCounter missing) {
    using Value = std::decay_t<decltype(value)>;
    if (j.contains(key) || missing == MissingCounter::required)
      value = j.at(key).template get<Value>();  // throws, naming the key, when a required one is missing
    else
      value = missing == MissingCounter::not_measured ? Value{-1} : Value{0};
  });
  // before the failure critic, every early abort was the reset critics'
  if (!j.contains("aborts_by_reset_critic")) c.aborts_by_reset_critic = c.early_aborts;
}

TrainerCounters counters_from_json(const nlohmann::json& written) { return written.get<TrainerCounters>(); }

template <class Self, class Visit>
void Trainer::visit_state(Self& self, Visit&& visit) {
  visit("counters", self.counters_);
  visit("started", self.started_);
  visit("at_reset_state", self.at_reset_state_);
  visit("in_irreversible", self.in_irreversible_);
  visit("fresh_start", self.fresh_start_, false);
  visit("forward_action_pending", self.forward_action_pending_, false);
  visit("observation", self.observation_);
}

namespace {

// Reading one member back: counters through their older forms, vectors of the size they had.
void read_member(const char*, const nlohmann::json& value, TrainerCounters& member) {
  member = counters_from_json(value);
}
void read_member(const char*, const nlohmann::json& value, bool& member) { member = value.get<bool>(); }
void read_member(const char* key, const nlohmann::json& value, std::vector<float>& member) {
  auto values = value.get<std::vector<float>>();
  if (values.size() != member.size())
    throw std::invalid_argument(std::string("Trainer::load_state: the ") + key + "'s size differs");
  member = std::move(values);
}

}  // namespace

nlohmann::json Trainer::state() const {
  nlohmann::json state;
  visit_state(*this, [&](const char* key, const auto& member, auto... /*fallback*/) { state[key] = member; });
  std::ostringstream rng;
  rng << rng_;
  state["rng"] = rng.str();
  state["failed_resets_in_a_row"] = attempts_.failed_in_a_row();
  if (forward_action_pending_) {  // the action that passed at a hand-back, taken next
    state["forward_action"] = forward_action_.values;
    state["forward_action_index"] = forward_action_.index;
  }
  if (clock_) state["control_clock"] = clock_->state();
  return state;
}

void Trainer::load_state(const nlohmann::json& state) {
  visit_state(*this, [&](const char* key, auto& member, auto... fallback) {
    if constexpr (sizeof...(fallback) > 0) {
      if (!state.contains(key)) {
        ((member = fallback), ...);
        return;
      }
    }
    read_member(key, state.at(key), member);
  });
  std::istringstream rng(state.at("rng").get<std::string>());
  rng >> rng_;
  attempts_.set_failed_in_a_row(state.at("failed_resets_in_a_row").get<int64_t>());
  if (forward_action_pending_) {
    read_member("forward_action", state.at("forward_action"), forward_action_.values);
    forward_action_.index = state.at("forward_action_index").get<int64_t>();
  }
  if (clock_ && state.contains("control_clock")) clock_->load_state(state.at("control_clock"));
}

}  // namespace lnt
