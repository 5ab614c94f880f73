// The trainer's settings: the [lnt] section (the training protocol), the
// failure critic's veto, and T.
#pragma once

#include <cstdint>
#include <string>

#include "lnt/core/abort_rule.hpp"
#include "lnt/core/fields.hpp"
#include "lnt/core/step_guard.hpp"

namespace lnt {

// Which training protocol runs.
enum class Mode {
  lnt,           // Forward and reset agents, early aborts, hard reset after N failed resets.
  status_quo,    // A hard reset after every forward episode; no reset agent.
  forward_only,  // No resets at all: the forward agent goes on from wherever it is.
};

inline const Choices<Mode> kModes{
    {"lnt", Mode::lnt}, {"status_quo", Mode::status_quo}, {"forward_only", Mode::forward_only}};
inline std::string to_string(Mode mode) { return name_of(kModes, mode); }

// Which rules of Algorithm 1 run in lnt mode: lnt's own, or the paper's public
// code's (brain-research/LeaveNoTrace, lnt.py SafetyWrapper), point by point
// in docs/configuration.md.
enum class Protocol {
  lnt,    // The online critics veto; a vetoed forward episode is a truncation; a reset phase that
          // begins in the reset set takes no step; N = reset_attempts; stalls end in hard resets.
  paper,  // The target critics veto; the forward agent stores the "teleport" transition (s, a_vetoed,
          // r, s_after_reset, not terminal); every reset phase takes at least one step;
          // q_min, unset, is the discounted value of (1 - safety) T steps at the lowest reset reward.
};

inline const Choices<Protocol> kProtocols{{"lnt", Protocol::lnt}, {"paper", Protocol::paper}};
inline std::string to_string(Protocol protocol) { return name_of(kProtocols, protocol); }

// The [lnt] section: the training protocol.
struct LntConfig {
  Mode mode = Mode::lnt;
  Protocol protocol = Protocol::lnt;
  double safety = 0.3;
  double q_min = kUnset;
  int64_t reset_attempts = 1;
  AbortRule abort_rule = AbortRule::realistic;
  bool share_experience = false;
  bool parallel_updates = true;
  double real_time_hz = 0.0;
  bool update_when_idle = false;
  bool explore_in_reset = true;
  bool abort_only_if_recoverable = false;
  bool hand_back = false;
  int64_t stall_limit = 1000;
  int64_t give_up_after = 0;
  double terminal_reset_value = kUnset;

  void fields(FieldVisitor& v) {
    v.choice("mode", mode, kModes,
             "lnt: forward and reset agents; status_quo: a hard reset after every episode; forward_only: no resets.");
    v.choice("protocol", protocol, kProtocols,
             "lnt: lnt's own rules; paper: the paper's public code's (target-critic veto, teleport transition, "
             "reset phases of at least one step, q_min from safety in discounted units; its N = 1 is lnt's default).");
    v.number("safety", safety, {0.0, 1.0, true, true},
             "p in (0, 1), when q_min is unset: Q_min = -(1 - p) T (protocol lnt), or the reset critics' "
             "discounted value of (1 - p) T steps at the lowest reset reward (protocol paper).");
    v.optional_number("q_min", q_min,
                      "Abort when the abort rule's value of Q_reset(s, a) is below this; unset: from safety.");
    v.integer("reset_attempts", reset_attempts, {1, 1000000},
              "N: failed reset phases in a row before a hard reset (the public code's: 1).");
    v.choice("abort_rule", abort_rule, kAbortRules,
             "How the K reset critics vote: optimistic (all below Q_min), realistic (mean), pessimistic (any).");
    v.boolean("share_experience", share_experience, "Each agent also learns from the other's steps, relabelled.");
    v.boolean("parallel_updates", parallel_updates,
              "Update on two threads: both agents at once with shared experience; a lone agent's critic members "
              "split across the two.");
    v.number("real_time_hz", real_time_hz, {0.0, 100000.0},
             "0: the synchronous loop (each env step waits for its updates). Above 0: the real-time loop: an "
             "actor thread steps the environment at this control rate (sleeping to each tick) with acting copies "
             "of the agents, and a learner thread updates them beside it and publishes their weights between "
             "ticks (sac, td3 and ddpg agents; not with the failure critic; not reproducible step for step).");
    // Otherwise a reset critic that vetoes the first step from the start cannot change its mind.
    v.boolean("update_when_idle", update_when_idle,
              "After a forward episode vetoed before its first step, the reset agent still makes one update.");
    // A reset phase starts where a fall may be close, and exploration noise there can be the push over.
    // The warm-up stays random: an untrained actor's "best" action is one arbitrary action, held.
    v.boolean("explore_in_reset", explore_in_reset,
              "The reset agent samples exploring actions in reset phases; off: its best action after warm-up.");
    // Without it, an unskilled reset agent takes over exactly where it expects to fail.
    v.boolean("abort_only_if_recoverable", abort_only_if_recoverable,
              "No early abort where the reset critic values the reset agent's own best action below Q_min too.");
    // The reset agent then only steers the system away from where the critic expects trouble. A hand-back
    // counts as a successful reset phase; reset phases after an episode that was not aborted still go home.
    v.boolean("hand_back", hand_back,
              "After an early abort, the forward agent takes over once, after a reset step, its action passes.");
    // A hopper on its back or a cheetah on its roof does not get up: the rest of T steps is only spent.
    v.integer("give_up_after", give_up_after, {0},
              "A reset phase ends, failed, after this many steps in a row in irreversible states (0: it runs "
              "to T, as in the paper).");
    v.integer("stall_limit", stall_limit, {1},
              "Episodes in a row without an env step before a hard reset (right after one: the run stops).");
    // A terminal state needs a hard reset, so for the reset task it is absorbing at the worst reset reward.
    // Without it, a reset reward below 0 would make a fall look like a good way to stop paying it.
    v.optional_number("terminal_reset_value", terminal_reset_value,
                      "Q_reset of a terminal state, added to the reset reward of a step into one; "
                      "unset: gamma r_low / (1 - gamma), r_low the lowest reset reward.");
  }
};

// How a failure estimator's values veto forward actions: the trainer's half
// of the [failure] section (config/config.hpp has the learning half).
struct FailureAbortConfig {
  double epsilon = 0.2;
  AbortRule abort_rule = AbortRule::realistic;
  int64_t abort_starts = 10000;
  int64_t stabilise_steps = 0;        // 0: the reset agent takes over at once after the failure critic's abort.
  int64_t stabilise_candidates = 16;  // Actions compared per stabilising step (box action spaces).

  void fields(FieldVisitor& v) {
    v.number("epsilon", epsilon, {0.0, 1.0, true, true},
             "Abort when the abort rule's value of Q_fail(s, a) is above this (0.1-0.35 in Recovery RL).");
    v.choice("abort_rule", abort_rule, kAbortRules,
             "How the K failure heads vote: optimistic (all above epsilon), realistic (mean), pessimistic (any).");
    // An untrained head says about 0.5 everywhere, which would veto every action.
    v.integer("abort_starts", abort_starts, {0},
              "Env steps before the failure critic may veto an action (it never does in the reset set).");
    v.integer("stabilise_steps", stabilise_steps, {0},
              "After an abort by the failure critic, at most this many steps of the reset phase take the action of "
              "lowest Q_fail until it is below epsilon / 2; then the reset agent acts. 0: off.");
    v.integer("stabilise_candidates", stabilise_candidates, {1, 4096},
              "Actions a stabilising step compares on a box action space: both agents' best actions and uniform "
              "draws (a discrete space compares all of its actions).");
  }
};

// The trainer's settings: the [lnt] section, resolved (q_min set; an unset
// terminal_reset_value adds nothing), T, and the failure critic's veto.
struct TrainerConfig : LntConfig {
  int64_t horizon = 30;          // T: most steps of one forward and of one reset phase ([env] horizon).
  double reset_discount = 0.99;  // The reset agent's gamma: the phase records' discounted reset return.
  NonFinitePolicy non_finite = NonFinitePolicy::stop;  // [run] non_finite: a step with a value that is not finite.
  FailureAbortConfig failure;                          // Read when the trainer is given a failure estimator.
  // With share_experience: the forward agent learns from the reset agent's steps too. Off for a forward
  // learner outside lnt (a safety wrapper's caller), which learns from its own steps only.
  bool forward_learns_reset_steps = true;
};

}  // namespace lnt
