// A user-defined environment outside the lnt source tree: a corridor with a
// cliff at its left end. The task rewards standing at the far right end; the
// reset task is to come back to the start; falling off the cliff is forever.
// Usage: corridor CONFIG.toml [section.key=value ...]
#include <iostream>

#include <lnt/lnt.hpp>

namespace {

class Corridor : public lnt::Environment {
 public:
  static constexpr int64_t kLength = 8, kStart = 2;  // cells 0..7; cell 0 is the cliff

  const lnt::Space& observation_space() const override { return obs_; }
  const lnt::Space& action_space() const override { return act_; }

  void reset(uint64_t, std::span<float> o) override {
    cell_ = kStart;
    write(o);
  }

  lnt::StepResult step(const lnt::Action& a, std::span<float> o) override {
    if (cell_ != 0) cell_ = std::clamp<int64_t>(cell_ + (a.index == 1 ? 1 : -1), 0, kLength - 1);
    write(o);
    lnt::StepResult r;
    r.success = cell_ == kLength - 1;
    r.reward = r.success ? 0.0 : -1.0;
    r.reset_done = cell_ == kStart;
    r.reset_reward = r.reset_done ? 0.0 : -1.0;
    r.irreversible = cell_ == 0;
    return r;
  }

 private:
  void write(std::span<float> o) const {
    std::fill(o.begin(), o.end(), 0.0f);
    o[static_cast<size_t>(cell_)] = 1.0f;
  }

  lnt::Space obs_ = lnt::Space::box(kLength, 0.0f, 1.0f);
  lnt::Space act_ = lnt::Space::discrete(2);  // 0 left, 1 right
  int64_t cell_ = kStart;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: corridor CONFIG.toml [section.key=value ...]\n";
    return 2;
  }
  // register the environment, then everything else is lnt's: config, training, run folder
  lnt::EnvSpec spec;
  spec.name = "corridor";
  spec.description = "a corridor with a cliff at its left end";
  spec.tags = {"example", "discrete"};
  spec.default_horizon = 20;
  // its two actions both leave the start, so no first step from reset() stays in the reset set
  spec.starts_in_reset_set = false;
  spec.make = [](const lnt::EnvConfig&) { return std::make_unique<Corridor>(); };
  lnt::EnvRegistry::global().add(spec);

  // the conformance checks lnt's own environments pass, before any training
  const std::vector<std::string> problems = lnt::check_environment(spec);
  for (const auto& p : problems) std::cerr << "corridor: " << p << "\n";
  if (!problems.empty()) return 1;

  try {
    const lnt::ExperimentConfig config = lnt::load_config(argv[1], {argv + 2, argv + argc});
    const lnt::RunResult result = lnt::train_run(config);
    const lnt::RunSummary& s = result.summary;
    std::cout << "run folder " << result.folder.string() << ": hard resets " << s.counters.hard_resets << " in "
              << s.counters.episodes << " episodes, final deployed success " << s.final_eval.success_rate << "\n";
    return result.ok ? 0 : 3;
  } catch (const lnt::UserError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
