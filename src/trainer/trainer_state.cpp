// The trainer's state in a checkpoint: counters, the failed resets in a row,
// the generator, where the system is and the action due next.
#include <sstream>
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
  return counters.get<TrainerCounters>();
}

nlohmann::json Trainer::state() const {
  std::ostringstream rng;
  rng << rng_;
  nlohmann::json state{{"counters", counters_},
                       {"failed_resets_in_a_row", attempts_.failed_in_a_row()},
                       {"rng", rng.str()},
                       {"started", started_},
                       {"at_reset_state", at_reset_state_},
                       {"in_irreversible", in_irreversible_},
                       {"fresh_start", fresh_start_},
                       {"forward_action_pending", forward_action_pending_},
                       {"observation", observation_}};
  if (forward_action_pending_) {  // the action that passed at a hand-back, taken next
    state["forward_action"] = forward_action_.values;
    state["forward_action_index"] = forward_action_.index;
  }
  return state;
}

void Trainer::load_state(const nlohmann::json& state) {
  counters_ = counters_from_json(state.at("counters"));
  attempts_.set_failed_in_a_row(state.at("failed_resets_in_a_row").get<int64_t>());
  std::istringstream rng(state.at("rng").get<std::string>());
  rng >> rng_;
  started_ = state.at("started").get<bool>();
  at_reset_state_ = state.at("at_reset_state").get<bool>();
  in_irreversible_ = state.at("in_irreversible").get<bool>();
  fresh_start_ = state.value("fresh_start", false);
  forward_action_pending_ = state.value("forward_action_pending", false);
  if (forward_action_pending_) {
    auto values = state.at("forward_action").get<std::vector<float>>();
    if (values.size() != forward_action_.values.size())
      throw std::invalid_argument("Trainer::load_state: forward action size differs");
    forward_action_.values = std::move(values);
    forward_action_.index = state.at("forward_action_index").get<int64_t>();
  }
  auto obs = state.at("observation").get<std::vector<float>>();
  if (obs.size() != observation_.size())
    throw std::invalid_argument("Trainer::load_state: observation size differs");
  observation_ = std::move(obs);
}

}  // namespace lnt
