// The learner thread of the real-time loop. The trainer on the actor thread
// holds stand-ins for the forward and reset agents: they act and give critic
// values with acting copies (ActingCopies), and what they observe and the
// updates that fall due go to the learner thread, which runs those updates on
// the real agents and publishes their weights into the copy the actor is not
// reading (two copies per agent): the actor never waits for an update.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/core/agent.hpp"
#include "lnt/core/space.hpp"

namespace lnt {

class RealTimeLearner {
 public:
  // `reset` may be null. The agents must have the ActingCopies facet (ConfigError naming the one
  // that has not) and outlive the learner. `seed`: the copies' exploration (seed + 0..3).
  RealTimeLearner(Agent& forward, Agent* reset, int64_t observation_size, const Space& action_space, uint64_t seed);
  ~RealTimeLearner();
  RealTimeLearner(const RealTimeLearner&) = delete;
  RealTimeLearner& operator=(const RealTimeLearner&) = delete;

  // The stand-ins the trainer holds (reset: null without a reset agent). update() on one counts an
  // update due and returns what the learner's updates of it did since the last call; an exception of
  // the learner thread (a NaN loss) comes out of the next call.
  Agent& forward();
  Agent* reset();

  // While a Hold lives the learner thread waits between updates, and the agents hold every
  // transition sent so far: a checkpoint saves them, a resume loads them (then publish_all()).
  class Hold {
   public:
    explicit Hold(RealTimeLearner& learner);
    ~Hold();
    Hold(const Hold&) = delete;
    Hold& operator=(const Hold&) = delete;

   private:
    RealTimeLearner& learner_;
  };
  // The acting copies act as the agents do now (under a Hold).
  void publish_all();

  // What the learner did: updates per agent, updates due and not run yet, publications.
  nlohmann::json summary(int64_t env_steps) const;
  // For checkpoints: the counts summary() gives (the updates due restart from none).
  nlohmann::json state() const;
  void load_state(const nlohmann::json& state);

  class StandIn;  // The agents the trainer holds (real_time_learner.cpp).

 private:
  struct Slot;
  // One message from the actor: a transition for agent `slot` (its numbers at `offset` of the
  // floats) or, with `update`, an update due.
  struct Message {
    int slot = 0;
    bool update = false;
    double reward = 0.0;
    bool terminal = false;
    int64_t action_index = 0;
  };

  void send(int slot, const Transition& transition);
  UpdateStats due(int slot);
  void loop();
  // Hand the drained transitions to the agents (the learner thread, or a holder's).
  void apply(const std::vector<Message>& messages, const std::vector<float>& floats);
  void publish(int slot);
  void take_incoming();  // Under mutex_: incoming into draining.

  int64_t observation_size_, action_width_;
  std::vector<int64_t> due_now_;  // Scratch of apply(): the updates that fell due, per slot.
  std::vector<std::unique_ptr<Slot>> slots_;

  mutable std::mutex mutex_;  // Guards everything below but the drained buffers and the thread.
  std::condition_variable wake_, held_cv_;
  std::vector<Message> incoming_;
  std::vector<float> incoming_floats_;
  bool stopping_ = false, hold_requested_ = false, held_ = false;
  std::exception_ptr error_;  // The learner thread's, for the next stand-in call.
  int next_update_ = 0;       // Round robin over the agents with updates due.

  std::vector<Message> draining_;  // The learner thread's (or a holder's) only.
  std::vector<float> draining_floats_;
  Action action_;  // Scratch of apply().
  std::thread thread_;
};

}  // namespace lnt
