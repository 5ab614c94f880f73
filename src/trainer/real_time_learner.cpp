// The real-time loop's learner thread and the stand-ins the actor thread acts with (real_time_learner.hpp).
#include "lnt/trainer/real_time_learner.hpp"

#include <stdexcept>

#include "lnt/core/agent_facets.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/target_critics.hpp"

namespace lnt {

// What the learner keeps of one agent: the agent, its two acting copies and the updates' counts.
struct RealTimeLearner::Slot {
  Agent* agent = nullptr;
  ActingCopies* copies = nullptr;
  std::unique_ptr<Agent> copy[2];
  std::mutex copy_lock[2];    // Held by whoever reads or writes copy[i].
  std::atomic<int> front{0};  // The copy the actor reads; the learner writes the other.
  std::unique_ptr<StandIn> stand_in;
  bool published_warming_up = true;  // The learner thread's (or a holder's) only.
  // Under the learner's mutex:
  int64_t due = 0, updates = 0, publishes = 0;
  double loss_sum = 0.0;
  int64_t losses = 0;  // Updates since the stand-in's last update().
  double busy_seconds = 0.0;
};

// The agent the trainer holds in place of a real one.
class RealTimeLearner::StandIn final : public Agent, public CriticValues, public TargetCritics, public NetworkAccess {
 public:
  StandIn(RealTimeLearner& learner, int slot) : learner_(learner), slot_(slot) {}

  void act(std::span<const float> observation, bool explore, Action& action) override {
    with_copy([&](Agent& copy) { copy.act(observation, explore, action); });
  }
  bool warming_up() const override {
    bool warming = false;
    with_copy([&](Agent& copy) { warming = copy.warming_up(); });
    return warming;
  }
  void observe(const Transition& transition) override { learner_.send(slot_, transition); }
  UpdateStats update() override { return learner_.due(slot_); }
  int64_t ensemble_size() const override {
    int64_t k = 0;
    with_copy([&](Agent& copy) { k = critic_values(copy).ensemble_size(); });
    return k;
  }
  void q_values(std::span<const float> observation, const Action& action, std::span<float> values) override {
    with_copy([&](Agent& copy) { critic_values(copy).q_values(observation, action, values); });
  }
  void target_q_values(std::span<const float> observation, const Action& action, std::span<float> values) override {
    with_copy([&](Agent& copy) {
      auto* targets = facet<TargetCritics>(copy);
      if (!targets) throw std::logic_error("real-time loop: this agent has no target critics");
      targets->target_q_values(observation, action, values);
    });
  }
  std::optional<AgentNetworks> networks() const override {
    std::optional<AgentNetworks> networks;
    with_copy([&](Agent& copy) {
      if (const auto* access = facet<NetworkAccess>(copy)) networks = access->networks();
    });
    return networks;
  }
  bool load_networks(const std::string&) override { return false; }
  void save(const std::string&) const override {
    throw std::logic_error("real-time loop: the session saves the learner's agents, not their stand-ins");
  }
  void load(const std::string&) override {
    throw std::logic_error("real-time loop: the session loads the learner's agents, not their stand-ins");
  }

 private:
  static CriticValues& critic_values(Agent& copy) {
    auto* values = facet<CriticValues>(copy);
    if (!values) throw std::logic_error("real-time loop: this agent gives no critic values");
    return *values;
  }
  // Run f on the copy in front, locked: the learner only ever writes the other one, so the lock is
  // taken at once unless a publication flipped the copies in between (then the new front is free).
  template <class F>
  void with_copy(F&& f) const {
    Slot& slot = *learner_.slots_[static_cast<size_t>(slot_)];
    for (;;) {
      const int i = slot.front.load(std::memory_order_acquire);
      if (!slot.copy_lock[i].try_lock()) continue;
      std::lock_guard<std::mutex> locked(slot.copy_lock[i], std::adopt_lock);
      if (slot.front.load(std::memory_order_acquire) != i) continue;
      f(*slot.copy[i]);
      return;
    }
  }

  RealTimeLearner& learner_;
  int slot_;
};

RealTimeLearner::RealTimeLearner(Agent& forward, Agent* reset, int64_t observation_size, const Space& action_space,
                                 uint64_t seed)
    : observation_size_(observation_size),
      action_width_(action_space.is_discrete() ? 0 : action_space.flat_size()),
      action_(Action::for_space(action_space)) {
  int n = 0;
  for (Agent* agent : {&forward, reset}) {
    if (!agent) continue;
    auto slot = std::make_unique<Slot>();
    slot->agent = agent;
    slot->copies = facet<ActingCopies>(*agent);
    if (!slot->copies)
      throw ConfigError(std::string("lnt.real_time_hz: the real-time loop acts with copies of the agents, and the ") +
                        (agent == &forward ? "forward" : "reset") +
                        " agent's algorithm makes none (ActingCopies: sac, td3 and ddpg do)");
    for (int i = 0; i < 2; ++i) slot->copy[i] = slot->copies->acting_copy(seed + static_cast<uint64_t>(2 * n + i));
    slot->published_warming_up = agent->warming_up();
    slot->stand_in = std::make_unique<StandIn>(*this, n);
    slots_.push_back(std::move(slot));
    ++n;
  }
  thread_ = std::thread([this] { loop(); });
}

RealTimeLearner::~RealTimeLearner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

Agent& RealTimeLearner::forward() { return *slots_.front()->stand_in; }
Agent* RealTimeLearner::reset() { return slots_.size() > 1 ? slots_[1]->stand_in.get() : nullptr; }

void RealTimeLearner::send(int slot, const Transition& t) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Message message;
    message.slot = slot;
    message.reward = t.reward;
    message.terminal = t.terminal;
    message.action_index = t.action.index;
    incoming_.push_back(message);
    incoming_floats_.insert(incoming_floats_.end(), t.observation.begin(), t.observation.end());
    incoming_floats_.insert(incoming_floats_.end(), t.action.values.begin(),
                            t.action.values.begin() + static_cast<std::ptrdiff_t>(action_width_));
    incoming_floats_.insert(incoming_floats_.end(), t.next_observation.begin(), t.next_observation.end());
  }
  wake_.notify_one();
}

UpdateStats RealTimeLearner::due(int slot) {
  UpdateStats stats;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) std::rethrow_exception(error_);
    Slot& s = *slots_[static_cast<size_t>(slot)];
    Message message;
    message.slot = slot;
    message.update = true;
    incoming_.push_back(message);  // after the transitions sent before it
    if (s.losses > 0) {
      stats.updated = true;
      stats.loss = s.loss_sum / static_cast<double>(s.losses);
    }
    s.loss_sum = 0.0;
    s.losses = 0;
  }
  wake_.notify_one();
  return stats;
}

void RealTimeLearner::take_incoming() {
  draining_.swap(incoming_);
  draining_floats_.swap(incoming_floats_);
  incoming_.clear();
  incoming_floats_.clear();
}

void RealTimeLearner::apply(const std::vector<Message>& messages, const std::vector<float>& floats) {
  const auto obs = static_cast<size_t>(observation_size_), width = static_cast<size_t>(action_width_);
  size_t offset = 0;
  due_now_.assign(slots_.size(), 0);
  for (const Message& m : messages) {
    Slot& slot = *slots_[static_cast<size_t>(m.slot)];
    if (m.update) {  // counted here, added under one lock below
      ++due_now_[static_cast<size_t>(m.slot)];
      continue;
    }
    const std::span<const float> observation(floats.data() + offset, obs);
    std::copy_n(floats.data() + offset + obs, width, action_.values.data());
    action_.index = m.action_index;
    const std::span<const float> next(floats.data() + offset + obs + width, obs);
    offset += 2 * obs + width;
    slot.agent->observe({observation, action_, m.reward, next, m.terminal});
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t k = 0; k < slots_.size(); ++k) slots_[k]->due += due_now_[k];
  }
  for (size_t k = 0; k < slots_.size(); ++k)  // the copies leave the warm-up when their agent does
    if (slots_[k]->agent->warming_up() != slots_[k]->published_warming_up) publish(static_cast<int>(k));
}

void RealTimeLearner::publish(int index) {
  Slot& slot = *slots_[static_cast<size_t>(index)];
  const int back = 1 - slot.front.load(std::memory_order_acquire);
  {
    std::lock_guard<std::mutex> lock(slot.copy_lock[back]);  // the actor may still finish a call on it
    slot.copies->publish(*slot.copy[back]);
  }
  slot.front.store(back, std::memory_order_release);
  slot.published_warming_up = slot.agent->warming_up();
  std::lock_guard<std::mutex> lock(mutex_);
  ++slot.publishes;
}

void RealTimeLearner::publish_all() {
  for (size_t k = 0; k < slots_.size(); ++k)
    for (int twice = 0; twice < 2; ++twice) publish(static_cast<int>(k));  // both copies
}

void RealTimeLearner::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto any_due = [&] {
    for (const auto& s : slots_)
      if (s->due > 0) return true;
    return false;
  };
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || hold_requested_ || (!error_ && (!incoming_.empty() || any_due())); });
    if (stopping_) return;
    if (hold_requested_) {
      held_ = true;
      held_cv_.notify_all();
      wake_.wait(lock, [&] { return stopping_ || !hold_requested_; });
      held_ = false;
      continue;
    }
    take_incoming();
    lock.unlock();
    int updated = -1;
    UpdateStats stats;
    double seconds = 0.0;
    try {
      apply(draining_, draining_floats_);
      // one update of the next agent with one due, then its weights go to the actor
      lock.lock();
      for (size_t tried = 0; tried < slots_.size() && updated < 0; ++tried) {
        const int k = next_update_;
        next_update_ = (next_update_ + 1) % static_cast<int>(slots_.size());
        if (slots_[static_cast<size_t>(k)]->due > 0) {
          --slots_[static_cast<size_t>(k)]->due;
          updated = k;
        }
      }
      lock.unlock();
      if (updated >= 0) {
        const Clock::time_point start = Clock::now();
        stats = slots_[static_cast<size_t>(updated)]->agent->update();
        if (stats.updated) publish(updated);
        seconds = seconds_since(start);
      }
      lock.lock();
    } catch (...) {
      if (!lock.owns_lock()) lock.lock();
      error_ = std::current_exception();  // the actor's next call to a stand-in's update() throws it
      continue;
    }
    if (updated >= 0) {
      Slot& s = *slots_[static_cast<size_t>(updated)];
      s.busy_seconds += seconds;
      if (stats.updated) {
        ++s.updates;
        s.loss_sum += stats.loss;
        ++s.losses;
      }
    }
  }
}

RealTimeLearner::Hold::Hold(RealTimeLearner& learner) : learner_(learner) {
  std::unique_lock<std::mutex> lock(learner.mutex_);
  learner.hold_requested_ = true;
  learner.wake_.notify_all();
  learner.held_cv_.wait(lock, [&] { return learner.held_; });
  learner.take_incoming();
  lock.unlock();
  learner.apply(learner.draining_, learner.draining_floats_);  // every transition sent so far, in the agents
}

RealTimeLearner::Hold::~Hold() {
  {
    std::lock_guard<std::mutex> lock(learner_.mutex_);
    learner_.hold_requested_ = false;
  }
  learner_.wake_.notify_all();
}

nlohmann::json RealTimeLearner::summary(int64_t env_steps) const {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json agents = nlohmann::json::object();
  int64_t updates = 0, not_run = 0;
  const char* names[2] = {"forward", "reset"};
  auto per_step = [&](int64_t n) {
    return env_steps > 0 ? static_cast<double>(n) / static_cast<double>(env_steps) : 0.0;
  };
  for (size_t k = 0; k < slots_.size(); ++k) {
    const Slot& s = *slots_[k];
    updates += s.updates;
    not_run += s.due;
    agents[names[k]] = {{"updates", s.updates},
                        {"updates_per_env_step", per_step(s.updates)},
                        {"updates_due_not_run", s.due},
                        {"publications", s.publishes},
                        {"update_seconds", s.busy_seconds}};
  }
  // the synchronous loop runs every update that falls due: 1 here means as many updates as it
  return {{"agents", agents},
          {"updates_per_env_step", per_step(updates)},
          {"share_of_due_updates_run",
           updates + not_run > 0 ? static_cast<double>(updates) / static_cast<double>(updates + not_run) : 1.0}};
}

nlohmann::json RealTimeLearner::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json agents = nlohmann::json::array();
  for (const auto& s : slots_)
    agents.push_back({{"updates", s->updates}, {"publications", s->publishes}, {"update_seconds", s->busy_seconds}});
  return agents;
}

void RealTimeLearner::load_state(const nlohmann::json& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!state.is_array() || state.size() != slots_.size())
    throw std::invalid_argument("RealTimeLearner::load_state: not the state of this many agents");
  for (size_t k = 0; k < slots_.size(); ++k) {
    slots_[k]->updates = state[k].at("updates").get<int64_t>();
    slots_[k]->publishes = state[k].at("publications").get<int64_t>();
    slots_[k]->busy_seconds = state[k].at("update_seconds").get<double>();
  }
}

}  // namespace lnt
