// Every registered algorithm, with no edit here when one is added: it learns a
// one-step task (the right action pays +1, the other -1; a box action pays its
// value), saves and loads to the same actions and critic values, and, where it
// gives its networks (NetworkAccess), reads them back alone to the same
// actions. An algorithm that can be a reset agent gives critic values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/fields.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> registered_algorithms() {
  std::vector<std::string> names;
  for (const AgentSpec& spec : AgentRegistry::global().all()) names.push_back(spec.name);
  return names;
}

// Small settings for a fast test, for the keys an algorithm has (the others keep their defaults).
class SmallSettings : public FieldVisitor {
 public:
  void integer(const char* key, int64_t& v, IntRange, const char*) override {
    const std::string k = key;
    if (k == "learning_starts" || k == "batch_size") v = 32;
    if (k == "buffer_size") v = 2000;
    if (k == "ensemble_size") v = 2;
    if (k == "target_update_period") v = 20;
  }
  void number(const char* key, double& v, RealRange, const char*) override {
    if (std::string(key) == "gamma") v = 0.5;
  }
  void optional_number(const char*, double&, const char*) override {}
  void boolean(const char*, bool&, const char*) override {}
  void string(const char*, std::string&, bool, const char*) override {}
  void integer_list(const char* key, std::vector<int64_t>& v, IntRange, const char*) override {
    if (std::string(key) == "hidden") v = {32};
  }
  void string_list(const char*, std::vector<std::string>&, const char*) override {}
  void choice_index(const char*, size_t&, const std::vector<std::string>&, const char*) override {}
  void require(bool, const char*, const std::string&) override {}
};

const Space kObservations = Space::box({0.0f, 0.0f}, {1.0f, 1.0f});

// The algorithm `name` for `role`, on a discrete or a box action space, whichever it takes.
std::unique_ptr<Agent> make(const std::string& name, AgentRole role, Space& actions, uint64_t seed) {
  AgentConfig config = AgentConfig::of(name, role);
  SmallSettings small;
  AgentRegistry::global().get(name).fields(small, config.settings);
  for (const Space& space : {Space::discrete(2), Space::box({-1.0f}, {1.0f})}) {
    try {
      std::unique_ptr<Agent> agent = make_agent(config, kObservations, space, seed, "conformance");
      actions = space;
      return agent;
    } catch (const ConfigError&) {
      // this algorithm takes the other kind of action
    }
  }
  throw std::logic_error("algorithm '" + name + "' takes neither a discrete nor a box action");
}

// The one-step task's reward: action 1 (a box action's value) pays, the other costs; `sign` -1 swaps them.
double reward_of(const Space& actions, const Action& a, double sign = 1.0) {
  return sign * (actions.is_discrete() ? (a.index == 1 ? 1.0 : -1.0) : static_cast<double>(a.values[0]));
}

class AgentConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(AgentConformance, LearnsSavesLoadsAndGivesItsNetworks) {
  Space actions = Space::discrete(1);
  const std::vector<float> observation{0.5f, 0.5f};
  std::unique_ptr<Agent> agent;
  for (const double sign : {-1.0, 1.0}) {  // both ways round: an agent that happens to start right learns one only
    agent = make(GetParam(), AgentRole::forward, actions, 7);
    Action a = Action::for_space(actions);
    for (int step = 0; step < 1500; ++step) {  // a one-step task: every transition is terminal
      agent->act(observation, /*explore=*/true, a);
      agent->observe({observation, a, reward_of(actions, a, sign), observation, /*terminal=*/true});
      agent->update();
    }
    agent->act(observation, /*explore=*/false, a);
    EXPECT_GT(reward_of(actions, a, sign), 0.5) << GetParam() << " did not learn the one-step task, sign " << sign;
  }

  // saved and loaded into another of its kind (another seed): the same greedy actions and critic values
  const fs::path dir = testing::temp_dir("conformance_" + GetParam());
  const std::string path = (dir / "agent.pt").string();
  agent->save(path);
  Space same = actions;
  std::unique_ptr<Agent> loaded = make(GetParam(), AgentRole::forward, same, 99);
  loaded->load(path);
  const std::vector<std::vector<float>> probes{{0.0f, 0.0f}, {0.5f, 0.5f}, {0.9f, 0.1f}};
  Action mine = Action::for_space(actions), theirs = mine;
  for (const auto& o : probes) {
    agent->act(o, false, mine);
    loaded->act(o, false, theirs);
    EXPECT_EQ(mine.index, theirs.index);
    EXPECT_EQ(mine.values, theirs.values);
  }
  if (CriticValues* critics = facet<CriticValues>(*agent)) {
    std::vector<float> q(static_cast<size_t>(critics->ensemble_size())), q_loaded = q;
    critics->q_values(observation, mine, q);
    ASSERT_NE(facet<CriticValues>(*loaded), nullptr);
    facet<CriticValues>(*loaded)->q_values(observation, mine, q_loaded);
    EXPECT_EQ(q, q_loaded);
  }

  // its networks alone, read into a fresh one: the same actions (what eval, export and Policy load)
  if (NetworkAccess* access = facet<NetworkAccess>(*agent)) {
    ASSERT_TRUE(access->networks()) << GetParam();
    std::unique_ptr<Agent> networks_only = make(GetParam(), AgentRole::forward, same, 5);
    ASSERT_TRUE(facet<NetworkAccess>(*networks_only)->load_networks(path));
    for (const auto& o : probes) {
      agent->act(o, false, mine);
      networks_only->act(o, false, theirs);
      EXPECT_EQ(mine.index, theirs.index);
      EXPECT_EQ(mine.values, theirs.values);
    }
  }
  fs::remove_all(dir);
}

// What the trainer asks of a reset agent: critic values, K of them.
TEST_P(AgentConformance, AsAResetAgentItGivesCriticValues) {
  Space actions = Space::discrete(1);
  std::unique_ptr<Agent> agent = make(GetParam(), AgentRole::reset, actions, 3);
  CriticValues* critics = facet<CriticValues>(*agent);
  ASSERT_NE(critics, nullptr) << GetParam() << " cannot be a reset agent";
  EXPECT_EQ(critics->ensemble_size(), 2);
  std::vector<float> q(2);
  critics->q_values(std::vector<float>{0.5f, 0.5f}, Action::for_space(actions), q);
  for (float v : q) EXPECT_TRUE(std::isfinite(v));
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredAlgorithm, AgentConformance, ::testing::ValuesIn(registered_algorithms()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace lnt
