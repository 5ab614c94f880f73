// A user's own environment trained with Leave No Trace through the library:
// the corridor (corridor.hpp) registered, checked, then one run of a config.
// Usage: corridor CONFIG.toml [section.key=value ...]
#include <iostream>

#include <lnt/lnt.hpp>

#include "corridor.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: corridor CONFIG.toml [section.key=value ...]\n";
    return 2;
  }
  // register the environment, then everything else is lnt's: config, training, run folder
  const lnt::EnvSpec spec = corridor::register_corridor();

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
