// lnt::Policy and lnt::AbortMonitor against the agents that trained them: a
// short Leave No Trace run on the 4x4 gridworld (Double DQN) and on the
// pendulum (SAC), loaded from the run folder and from its export.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/deploy/abort_monitor.hpp"
#include "lnt/deploy/export.hpp"
#include "lnt/deploy/policy.hpp"
#include "lnt/run/run.hpp"
#include "lnt/run/session.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

// A finished run of `config` with `overrides`, in a fresh folder.
fs::path trained(const std::string& name, const std::string& config, std::vector<std::string> overrides) {
  const fs::path dir = testing::temp_dir("deploy_" + name);
  overrides.insert(overrides.end(),
                   {"run.output_dir=" + dir.string(), "run.name=" + name, "lnt.parallel_updates=false"});
  RunOptions options;
  options.progress = false;
  options.plots = false;
  const RunResult result = train_run(load_config(LNT_SOURCE_DIR "/configs/" + config, overrides), options);
  EXPECT_TRUE(result.ok);
  return result.folder;
}

struct Case {
  std::string name, config;
  std::vector<std::string> overrides;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Deployed : public ::testing::TestWithParam<Case> {};

float largest_gap(const Action& a, const Action& b) {
  if (a.values.empty()) return a.index == b.index ? 0.0f : INFINITY;
  float gap = 0.0f;
  for (size_t i = 0; i < a.values.size(); ++i) gap = std::max(gap, std::abs(a.values[i] - b.values[i]));
  return gap;
}

// On every step of recorded episodes (the forward policy's actions on even steps,
// random proposals on odd ones), the policies act as the agents do, and the monitor
// says what the trainer's test says: should_abort(rule, the reset agent's K values, Q_min).
TEST_P(Deployed, PolicyAndAbortMonitorAnswerAsTheTrainersAgents) {
  const Case c = GetParam();
  const fs::path run = trained(c.name, c.config, c.overrides);
  Session session(load_config((run / "config.toml").string()));
  session.load_checkpoint(run);
  const Policy forward = Policy::load(run.string()), reset = Policy::load(run.string(), "reset");
  const AbortMonitor monitor = AbortMonitor::load(run.string());
  CriticValues& critics = *facet<CriticValues>(*session.reset);
  EXPECT_EQ(monitor.ensemble_size(), critics.ensemble_size());
  EXPECT_EQ(monitor.q_min(), session.config.q_min());

  Environment& env = *session.env;
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  std::vector<float> q(static_cast<size_t>(critics.ensemble_size()));
  Action agent_action = Action::for_space(env.action_space()), proposed = agent_action;
  std::mt19937_64 rng(7);
  int steps = 0, vetoes = 0;
  float action_gap = 0.0f, q_gap = 0.0f;
  for (uint64_t episode = 0; steps < 200; ++episode) {
    env.reset(episode, obs);
    for (int64_t t = 0; t < session.config.horizon() && steps < 200; ++t, ++steps) {
      session.forward->act(obs, false, agent_action);
      action_gap = std::max(action_gap, largest_gap(forward.act(obs), agent_action));
      session.reset->act(obs, false, proposed);
      action_gap = std::max(action_gap, largest_gap(reset.act(obs), proposed));
      if (steps % 2 == 0)
        proposed = agent_action;
      else
        random_action(env.action_space(), rng, proposed);
      critics.q_values(obs, proposed, q);
      const std::vector<float> monitored = monitor.q_values(obs, proposed);
      for (size_t k = 0; k < q.size(); ++k)
        q_gap = std::max(q_gap, std::abs(monitored[k] - q[k]) / std::max(1.0f, std::abs(q[k])));
      const bool trainer_vetoes = should_abort(session.config.lnt.abort_rule, q, session.config.q_min());
      ASSERT_EQ(monitor.should_abort(obs, proposed), trainer_vetoes) << "step " << steps;
      vetoes += trainer_vetoes;
      const StepResult r = env.step(proposed, obs);
      if (r.terminated || r.failure) break;
    }
  }
  EXPECT_LE(action_gap, 1e-5f);
  EXPECT_LE(q_gap, 1e-5f);
  // both verdicts were met, so the comparison tested each
  EXPECT_GT(vetoes, 0);
  EXPECT_LT(vetoes, steps);

  // the export holds the same networks: the same answers, to the bit
  const fs::path out = run / "export";
  export_run(run, out, {.check_rows = 20});
  const Policy exported = Policy::load(out.string());
  const AbortMonitor exported_monitor = AbortMonitor::load(out.string());
  EXPECT_EQ(exported_monitor.rule(), monitor.rule());
  EXPECT_EQ(exported_monitor.q_min(), monitor.q_min());
  env.reset(0, obs);
  EXPECT_EQ(largest_gap(exported.act(obs), forward.act(obs)), 0.0f);
  EXPECT_EQ(exported_monitor.q_values(obs, forward.act(obs)), monitor.q_values(obs, forward.act(obs)));
  fs::remove_all(run.parent_path());
}

INSTANTIATE_TEST_SUITE_P(
    Runs, Deployed,
    ::testing::Values(Case{"gridworld", "gridworld4x4-lnt.toml", {"run.total_steps=3000", "lnt.q_min=-9"}},
                      Case{"pendulum",
                           "pendulum-lnt-sac.toml",
                           {"run.total_steps=600", "forward.learning_starts=300", "reset.learning_starts=300",
                            "forward.batch_size=32", "reset.batch_size=32", "run.eval_every_steps=0",
                            "lnt.q_min=-0.07"}}),
    [](const auto& info) { return info.param.name; });

TEST(Deployed, BadInputIsNamed) {
  EXPECT_THROW(Policy::load("/nonexistent/run"), UserError);
  const fs::path run = trained("status_quo", "gridworld4x4-status_quo.toml", {"run.total_steps=200"});
  const Policy policy = Policy::load(run.string());
  try {
    AbortMonitor::load(run.string());
    ADD_FAILURE() << "a status-quo run has no abort test";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("has no reset agent"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Policy::load(run.string(), "reset"), UserError);
  EXPECT_THROW(Policy::load(run.string(), "backward"), UserError);
  const std::vector<float> wrong(3, 0.0f);
  EXPECT_THROW(policy.act(wrong), std::invalid_argument);
  // a damaged export model is named
  export_run(run, run / "export", {.check_rows = 5});
  { std::ofstream(run / "export" / "forward_policy.onnx", std::ios::trunc) << "not a model"; }
  try {
    Policy::load((run / "export").string());
    ADD_FAILURE() << "a damaged model was read";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("forward_policy.onnx"), std::string::npos) << e.what();
  }
  fs::remove_all(run.parent_path());
}

}  // namespace
}  // namespace lnt
