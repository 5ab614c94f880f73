// A trained corridor policy outside lnt's training, as a robot's controller
// would hold it: lnt::Policy chooses each action and lnt::AbortMonitor, the
// run's learnt abort test, stops the episode before an action the reset agent
// could not undo. Loads a run folder or a folder `corridor-lnt export` wrote.
// Usage: corridor-deploy RUN_OR_EXPORT_FOLDER
#include <iostream>

#include <lnt/lnt.hpp>

#include "corridor.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: corridor-deploy RUN_OR_EXPORT_FOLDER\n";
    return 2;
  }
  try {
    corridor::register_corridor();  // a run folder names its environment, which must be known
    const lnt::Policy policy = lnt::Policy::load(argv[1]);
    const lnt::AbortMonitor monitor = lnt::AbortMonitor::load(argv[1]);
    corridor::Corridor env;
    std::vector<float> observation(static_cast<size_t>(env.observation_space().flat_size()));
    env.reset(0, observation);
    double total = 0.0;
    int steps = 0;
    bool fallen = false;
    for (; steps < 20; ++steps) {
      const lnt::Action action = policy.act(observation);
      if (monitor.should_abort(observation, action)) {
        std::cout << "step " << steps << ": the abort test vetoes action " << action.index << "; stopping\n";
        break;
      }
      const lnt::StepResult r = env.step(action, observation);
      total += r.reward;
      if (r.irreversible && !fallen) std::cout << "step " << steps << ": fell off the cliff\n";
      fallen = r.irreversible;
    }
    std::cout << "deployed corridor episode: " << steps << " steps, return " << total << " (abort rule "
              << lnt::to_string(monitor.rule()) << ", Q_min " << monitor.q_min() << ", K = " << monitor.ensemble_size()
              << ")\n";
    // what the abort test says of stepping left from cell 1, over the cliff's edge
    std::vector<float> edge(observation.size(), 0.0f);
    edge[1] = 1.0f;
    lnt::Action left;
    left.index = 0;
    const std::vector<float> q = monitor.q_values(edge, left);
    std::cout << "at cell 1, stepping left: Q_k =";
    for (float v : q) std::cout << " " << v;
    std::cout << (monitor.should_abort(edge, left) ? ": vetoed\n" : ": allowed\n");
    return 0;
  } catch (const lnt::UserError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
