// The trainer's state in a checkpoint: counters, the failed resets in a row,
// the generator, where the system is and the action due next.
#include <sstream>
#include <string>
#include <stdexcept>

#include "lnt/trainer/trainer.hpp"

namespace lnt {

TrainerCounters counters_from_json(const nlohmann::json& written) {
  nlohmann::json counters = written;
  // before the failure critic, every early abort was the reset critics'
  if (!counters.contains("aborts_by_reset_critic")) counters["aborts_by_reset_critic"] = counters.at("early_aborts");
  for (const char* key :
       {"hand_backs", "aborts_by_failure_critic", "post_abort_falls", "reset_phase_falls", "stabilise_steps",
        "first_step_vetoes", "full_episodes"})
    if (!counters.contains(key)) counters[key] = 0;
  // before the phase records: not counted (-1, "not measured"), never taken as 0
  for (const char* key : {"empty_episodes", "stepped_reset_phases", "stepped_reset_successes"})
    if (!counters.contains(key)) counters[key] = -1;
  return counters.get<TrainerCounters>();
}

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
}

}  // namespace lnt
