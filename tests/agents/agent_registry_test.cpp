// The algorithm registry: names, defaults by role, errors, and a user's own algorithm.
#include "lnt/agents/agent_registry.hpp"

#include <gtest/gtest.h>

#include "lnt/agents/ddqn.hpp"
#include "lnt/agents/sac.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

TEST(AgentRegistry, BuiltinsInOrder) {
  EXPECT_EQ(AgentRegistry::global().names(), (std::vector<std::string>{"ddqn", "sac", "td3", "ddpg"}));
}

TEST(AgentRegistry, DefaultsDependOnTheRole) {
  EXPECT_TRUE(AgentConfig::of("sac", AgentRole::forward).settings_as<SacConfig>().backup_entropy);
  EXPECT_FALSE(AgentConfig::of("sac", AgentRole::reset).settings_as<SacConfig>().backup_entropy);
  EXPECT_DOUBLE_EQ(discount(AgentConfig::defaults(AgentRole::reset)), 0.99);
  EXPECT_THROW(AgentConfig::of("ppo", AgentRole::forward), ConfigError);
  EXPECT_THROW(AgentConfig::of("sac", AgentRole::forward).settings_as<DdqnConfig>(), std::logic_error);
}

// A user's own algorithm: its config struct with a field list, its agent, one add().
struct ConstantConfig {
  int64_t action = 1;
  double gamma = 0.5;
  void fields(FieldVisitor& v) {
    v.integer("action", action, {0, 3}, "The action it always takes.");
    v.number("gamma", gamma, {0.0, 1.0, false, true}, "Discount factor.");
  }
  double discount() const { return gamma; }
};

class ConstantAgent : public testing::ScriptedAgent {
 public:
  ConstantAgent(const ConstantConfig& c, const Space&, const Space&, uint64_t, const std::string&)
      : ScriptedAgent([a = c.action](float) { return a; }) {}
};

TEST(AgentRegistry, AUsersOwnAlgorithmIsConfiguredLikeTheBuiltins) {
  if (!AgentRegistry::global().find("constant"))
    AgentRegistry::global().add(agent_spec<ConstantConfig, ConstantAgent>("constant", "always the same action"));
  EXPECT_THROW(AgentRegistry::global().add(agent_spec<ConstantConfig, ConstantAgent>("constant", "again")),
               std::invalid_argument);
  const ExperimentConfig c = parse_config("[forward]\nalgo = \"constant\"\naction = 3\n");
  EXPECT_EQ(c.forward.settings_as<ConstantConfig>().action, 3);
  EXPECT_NE(to_toml(c).find("action = 3"), std::string::npos);
  try {
    parse_config("[forward]\nalgo = \"constant\"\naction = 9\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("forward.action = 9 is out of range: must be between 0 and 3"),
              std::string::npos)
        << e.what();
  }
  auto agent = make_agent(c.forward, Space::box(1, -1, 1), Space::discrete(4), 0, "forward");
  Action a = Action::for_space(Space::discrete(4));
  std::vector<float> o{0.0f};
  agent->act(o, true, a);
  EXPECT_EQ(a.index, 3);
}

}  // namespace
}  // namespace lnt
