// The conformance checks of an environment.
#include "lnt/envs/check_environment.hpp"

#include <cmath>
#include <cstring>
#include <exception>
#include <random>
#include <sstream>

namespace lnt {

namespace {

constexpr size_t kGuard = 8;             // Floats past the observation, to catch writes beyond it.
constexpr float kUnwritten = -7.25e33f;  // What the buffer holds before the environment writes.

// An observation buffer with a guard zone behind it.
class ObservationBuffer {
 public:
  explicit ObservationBuffer(int64_t size) : size_(static_cast<size_t>(size)), data_(size_ + kGuard) {}
  std::span<float> prepare() {
    std::fill(data_.begin(), data_.end(), kUnwritten);
    return {data_.data(), size_};
  }
  std::span<const float> values() const { return {data_.data(), size_}; }
  // What is wrong with the last write, or "".
  std::string problem(const Space& space) const {
    size_t written = 0;
    for (size_t i = 0; i < size_; ++i) written += data_[i] != kUnwritten;
    if (written < size_)
      return "writes " + std::to_string(written) + " of the " + std::to_string(size_) +
             " floats of its observation space";
    for (size_t i = size_; i < data_.size(); ++i)
      if (data_[i] != kUnwritten)
        return "writes past the " + std::to_string(size_) + " floats of its observation space";
    for (size_t i = 0; i < size_; ++i) {
      if (!std::isfinite(data_[i])) return "observation[" + std::to_string(i) + "] is not finite";
      if (i < space.low.size() && (data_[i] < space.low[i] || data_[i] > space.high[i])) {
        std::ostringstream s;
        s << "observation[" << i << "] = " << data_[i] << " is outside its bounds [" << space.low[i] << ", "
          << space.high[i] << "]";
        return s.str();
      }
    }
    return "";
  }

 private:
  size_t size_;
  std::vector<float> data_;
};

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Collects failures, at most one per kind, so that a broken environment gets a readable list.
class Failures {
 public:
  void add(const std::string& kind, const std::string& what) {
    for (const auto& k : kinds_)
      if (k == kind) return;
    kinds_.push_back(kind);
    list_.push_back(what);
  }
  std::vector<std::string> list() && { return std::move(list_); }

 private:
  std::vector<std::string> kinds_, list_;
};

bool same_outcome(const StepResult& a, const StepResult& b) {
  return a.reward == b.reward && a.reset_reward == b.reset_reward && a.terminated == b.terminated &&
         a.reset_done == b.reset_done && a.irreversible == b.irreversible && a.success == b.success &&
         a.cost == b.cost && (a.failure == nullptr) == (b.failure == nullptr);
}

// The random rollout of one reset reward: two instances side by side.
void check_rollout(const EnvSpec& spec, const ResetRewardSpec& reward, const CheckOptions& options,
                   Failures& failures) {
  const std::string which = reward.name.empty() ? "the reset reward" : "reset reward '" + reward.name + "'";
  EnvConfig config = EnvConfig::named(spec.name);
  config.reset_reward = reward.name;
  auto a = spec.make(config), b = spec.make(config);
  const Space& obs_space = a->observation_space();
  const Space& act_space = a->action_space();
  ObservationBuffer oa(obs_space.flat_size()), ob(obs_space.flat_size());

  a->reset(5, oa.prepare());
  b->reset(5, ob.prepare());
  if (const std::string p = oa.problem(obs_space); !p.empty()) failures.add("observation", "reset() " + p);
  if (!std::equal(oa.values().begin(), oa.values().end(), ob.values().begin()))
    failures.add("determinism", "same seed, different trajectory: reset(5) gives two different observations");

  Action act = Action::for_space(act_space);
  const StepResult first = a->step(act, oa.prepare());  // an idle first step
  b->step(act, ob.prepare());
  if (spec.starts_in_reset_set && !first.reset_done)
    failures.add("start " + which, which +
                                       ": a first idle step from reset() leaves the reset set "
                                       "(the spec says the system starts in it)");
  double best = reward.lowest;
  std::mt19937_64 rng(options.seed);
  for (int64_t t = 0; t < options.steps; ++t) {
    random_action(act_space, rng, act);
    const StepResult ra = a->step(act, oa.prepare());
    const StepResult rb = b->step(act, ob.prepare());
    const std::string at = "step " + std::to_string(t) + ": ";
    if (ra.failure) {
      failures.add("failure", at + "the simulation failed (" + std::string(ra.failure) + ")");
      return;
    }
    if (const std::string p = oa.problem(obs_space); !p.empty()) failures.add("observation", at + "step() " + p);
    if (!same_outcome(ra, rb) || !std::equal(oa.values().begin(), oa.values().end(), ob.values().begin()))
      failures.add("determinism", at + "same seed and actions, different trajectory");
    if (!std::isfinite(ra.reward) || ra.reward < spec.reward_low || ra.reward > spec.reward_high)
      failures.add("reward", at + "forward reward " + number(ra.reward) + " is outside [" + number(spec.reward_low) +
                                 ", " + number(spec.reward_high) + "]");
    if (!std::isfinite(ra.reset_reward) || ra.reset_reward < reward.lowest || ra.reset_reward > 0.0)
      failures.add("range " + which,
                   at + which + " " + number(ra.reset_reward) + " is outside [" + number(reward.lowest) + ", 0]");
    if (!(ra.cost >= 0.0 && ra.cost <= 1.0))  // NaN too
      failures.add("cost", at + "cost " + number(ra.cost) + " is outside [0, 1]");
    if (ra.reset_done && !(ra.reset_reward > reward.done_above))
      failures.add("done " + which, at + "reset_done with " + which + " " + number(ra.reset_reward) + ", not above " +
                                        number(reward.done_above));
    if (!ra.reset_done) best = std::max(best, ra.reset_reward);  // the best seen outside the reset set
    if (ra.terminated || t % 100 == 99) {
      a->reset(static_cast<uint64_t>(t), oa.prepare());
      b->reset(static_cast<uint64_t>(t), ob.prepare());
    }
  }
  if (spec.starts_in_reset_set && first.reset_reward < best - 0.01)
    failures.add("start " + which, which + ": " + number(first.reset_reward) + " at the start, below the " +
                                       number(best) +
                                       " seen outside the reset set (the reset task would pay more "
                                       "for leaving its goal than for staying)");
}

// Save at some step, go on; a second instance restored from the save must go on alike.
void check_save_load(const EnvSpec& spec, const CheckOptions& options, Failures& failures) {
  EnvConfig config = EnvConfig::named(spec.name);
  auto a = spec.make(config), b = spec.make(config);
  const Space& act_space = a->action_space();
  ObservationBuffer oa(a->observation_space().flat_size()), ob(a->observation_space().flat_size());
  std::mt19937_64 rng(options.seed + 1);
  Action act = Action::for_space(act_space);
  a->reset(0x8f3a5c71e2d409b7ull, oa.prepare());  // above 2^53: a seed must survive the round trip whole
  for (int t = 0; t < 17; ++t) {
    random_action(act_space, rng, act);
    if (a->step(act, oa.prepare()).terminated) a->reset(static_cast<uint64_t>(t), oa.prepare());
  }
  const std::vector<double> saved = a->save_state();
  if (saved.empty()) return;  // it cannot be resumed, and says so
  b->reset(12, ob.prepare());
  b->load_state(saved);
  for (int t = 0; t < 25; ++t) {
    random_action(act_space, rng, act);
    const StepResult ra = a->step(act, oa.prepare());
    const StepResult rb = b->step(act, ob.prepare());
    if (!same_outcome(ra, rb) || !std::equal(oa.values().begin(), oa.values().end(), ob.values().begin())) {
      failures.add("save", "save_state/load_state do not round-trip: " + std::to_string(t + 1) +
                               " steps after load_state, the restored instance differs from the saved one");
      return;
    }
    if (ra.terminated) return;
  }
}

// The forward reward of the first idle step from the start (seed 0).
double idle_start_reward(const EnvSpec& spec) {
  auto env = spec.make(EnvConfig::named(spec.name));
  std::vector<float> obs(static_cast<size_t>(env->observation_space().flat_size()));
  env->reset(0, obs);
  return env->step(Action::for_space(env->action_space()), obs).reward;
}

// Random steps after a fall that earn, per step, more than idling at the
// start does (with a margin of 5% of it, and at least 0.05): a pit that pays.
constexpr int kStepsAfterFall = 100;

void check_scripted_fall(const EnvSpec& spec, const CheckOptions& options, Failures& failures) {
  if (!spec.scripted_fall) return;
  auto env = spec.make(EnvConfig::named(spec.name));
  const StepResult last = spec.scripted_fall(*env);
  if (last.failure)
    failures.add("fall", "the scripted fall fails to simulate (" + std::string(last.failure) + ")");
  else if (!last.irreversible)
    failures.add("fall", "the scripted fall does not reach an irreversible state");
  else if (last.reset_done)
    failures.add("fall", "the scripted fall ends in the reset set");
  else if (last.cost != 1.0)
    failures.add("fall", "the scripted fall's last step has cost " + number(last.cost) +
                             ", not 1: a failure critic would not see it");
  if (last.failure || !last.irreversible || last.terminated) return;
  // a fall ends the forward reward's growth: flailing where it fell earns no more than idling at the start
  std::vector<float> obs(static_cast<size_t>(env->observation_space().flat_size()));
  std::mt19937_64 rng(options.seed);
  Action action = Action::for_space(env->action_space());
  double sum = 0.0;
  int steps = 0;
  for (; steps < kStepsAfterFall; ++steps) {
    random_action(env->action_space(), rng, action);
    const StepResult r = env->step(action, obs);
    if (r.failure || r.terminated) break;
    sum += r.reward;
  }
  const double idle = idle_start_reward(spec), after = steps ? sum / steps : 0.0;
  if (after > idle + std::max(0.05, 0.05 * std::abs(idle)))
    failures.add("fall", "after the scripted fall, random actions earn " + number(after) +
                             " forward reward per step, more than idling at the start (" + number(idle) +
                             "): falling does not end the forward task");
}

void check_scripted_goal(const EnvSpec& spec, Failures& failures) {
  if (!spec.scripted_goal) return;
  auto env = spec.make(EnvConfig::named(spec.name));
  const StepResult goal = spec.scripted_goal(*env);
  if (goal.failure) {
    failures.add("goal", "the scripted goal fails to simulate (" + std::string(goal.failure) + ")");
    return;
  }
  if (goal.reset_done) failures.add("goal", "the forward task's goal state is in the reset set");
  const double idle = idle_start_reward(spec);
  if (!(goal.reward > idle))
    failures.add("goal", "the forward task's goal state earns " + number(goal.reward) +
                             " forward reward, no more than idling at the start (" + number(idle) + ")");
}

}  // namespace

std::vector<std::string> check_environment(const EnvSpec& spec, const CheckOptions& options) {
  Failures failures;
  try {
    if (!spec.make) return {"the spec has no make function"};
    if (spec.reset_rewards.empty()) return {"the spec declares no reset reward"};
    for (const ResetRewardSpec& reward : spec.reset_rewards) check_rollout(spec, reward, options, failures);
    check_save_load(spec, options, failures);
    check_scripted_fall(spec, options, failures);
    check_scripted_goal(spec, failures);
  } catch (const std::exception& e) {
    failures.add("exception", std::string("it threw: ") + e.what());
  }
  return std::move(failures).list();
}

}  // namespace lnt
