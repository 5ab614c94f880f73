// A run's callbacks: the context they see, the list that calls them in order
// (wrapping what one throws in a CallbackError that names it), and StopOnReturn.
#include "lnt/run/callbacks.hpp"

#include <exception>
#include <numeric>
#include <stdexcept>

#include "lnt/core/error.hpp"

namespace lnt {

RunContext::RunContext(const ExperimentConfig& config, const TrainerCounters& counters, Agent* forward,
                       std::filesystem::path folder, bool resumed)
    : config_(config), counters_(counters), forward_(forward), folder_(std::move(folder)), resumed_(resumed) {}

void RunContext::publish_evaluation(const EvalResult& result, CallbackList& callbacks) {
  evaluation_ = result;
  callbacks.on_evaluation(*this, result);
}

void RunContext::request_stop(const std::string& by, const std::string& call) {
  if (stopped_by_.empty()) stopped_by_ = "callback '" + by + "' (" + call + ")";
}

namespace {

// Run `call` on `callback`; an exception from it becomes a CallbackError naming the callback and
// `where` ("on_episode after env step 40"), with the callback's own exception nested in it.
template <class Call>
void guarded(const Callback& callback, const std::string& where, Call&& call) {
  try {
    call();
  } catch (const CallbackError&) {
    throw;  // a list inside the list has named its callback already
  } catch (const std::exception& e) {
    std::throw_with_nested(CallbackError("callback '" + callback.name() + "' threw in " + where + ": " + e.what()));
  }
}

// `call(callback)` on every callback in order: each gets it whatever the others returned; one that
// returns false asks the run to stop (the first is named), and then so does the list.
template <class Call>
bool call_each(const std::vector<std::shared_ptr<Callback>>& callbacks, RunContext& run, const char* what,
               Call&& call) {
  bool go_on = true;
  for (const auto& c : callbacks) {
    bool mine = true;
    guarded(*c, std::string(what) + " after env step " + std::to_string(run.counters().env_steps),
            [&] { mine = call(*c); });
    if (!mine) run.request_stop(c->name(), what);
    go_on = go_on && mine;
  }
  return go_on;
}

}  // namespace

void CallbackList::on_run_start(RunContext& run) {
  call_each(callbacks_, run, "on_run_start", [&](Callback& c) {
    c.on_run_start(run);
    return true;
  });
}

bool CallbackList::on_step(RunContext& run, const StepEvent& step) {
  return call_each(callbacks_, run, "on_step", [&](Callback& c) { return c.on_step(run, step); });
}

bool CallbackList::on_evaluation(RunContext& run, const EvalResult& result) {
  return call_each(callbacks_, run, "on_evaluation", [&](Callback& c) { return c.on_evaluation(run, result); });
}

bool CallbackList::on_episode(RunContext& run, const EpisodeRecord& record) {
  return call_each(callbacks_, run, "on_episode", [&](Callback& c) { return c.on_episode(run, record); });
}

void CallbackList::on_checkpoint(RunContext& run) {
  call_each(callbacks_, run, "on_checkpoint", [&](Callback& c) {
    c.on_checkpoint(run);
    return true;
  });
}

void CallbackList::on_run_end(RunContext& run, const RunSummary& summary) {
  call_each(callbacks_, run, "on_run_end", [&](Callback& c) {
    c.on_run_end(run, summary);
    return true;
  });
}

nlohmann::json CallbackList::state() const {
  nlohmann::json states = nlohmann::json::array();
  for (const auto& c : callbacks_) {
    nlohmann::json state;
    guarded(*c, "state", [&] { state = c->state(); });
    states.push_back({{"name", c->name()}, {"state", state}});
  }
  return states;
}

void CallbackList::load_state(const nlohmann::json& state) { restore(state); }

std::vector<std::string> CallbackList::restore(const nlohmann::json& state) {
  std::vector<std::string> fresh;
  for (size_t i = 0; i < callbacks_.size(); ++i) {
    const nlohmann::json* saved = state.is_array() && i < state.size() && state[i].is_object() ? &state[i] : nullptr;
    if (saved && saved->value("name", std::string()) == callbacks_[i]->name() && saved->contains("state"))
      guarded(*callbacks_[i], "load_state", [&] { callbacks_[i]->load_state((*saved)["state"]); });
    else
      fresh.push_back(callbacks_[i]->name());
  }
  return fresh;
}

StopOnReturn::StopOnReturn(double threshold, int last_k) : threshold_(threshold), last_k_(last_k) {
  if (last_k < 1) throw UserError("StopOnReturn: last_k must be at least 1, got " + std::to_string(last_k));
}

bool StopOnReturn::on_evaluation(RunContext&, const EvalResult& result) {
  returns_.push_back(result.mean_return);
  if (static_cast<int>(returns_.size()) > last_k_) returns_.pop_front();
  return !(static_cast<int>(returns_.size()) == last_k_ && *last_k_mean() >= threshold_);
}

std::optional<double> StopOnReturn::last_k_mean() const {
  if (returns_.empty()) return std::nullopt;
  return std::accumulate(returns_.begin(), returns_.end(), 0.0) / static_cast<double>(returns_.size());
}

nlohmann::json StopOnReturn::state() const { return {{"returns", returns_}}; }

void StopOnReturn::load_state(const nlohmann::json& state) {
  returns_.clear();
  if (state.is_object() && state.contains("returns"))
    for (const nlohmann::json& r : state["returns"]) returns_.push_back(r.get<double>());
}

}  // namespace lnt
