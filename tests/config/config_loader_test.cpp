// Config loading: defaults, overrides, round trip of the resolved config, the
// bundled configs, and every malformed-config fixture giving its message.
#include "lnt/config/config_loader.hpp"

#include <gtest/gtest.h>

#include "lnt/agents/ddqn.hpp"
#include "lnt/agents/sac.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "lnt/core/error.hpp"
#include "lnt/envs/registry.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_config(text, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// The message of parse_config on `text` read from a file called FILE.
std::string error_of_file(const std::string& text) {
  try {
    parse_config(text, {}, "FILE");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigLoader, EmptyConfigGivesTheDefaults) {
  const ExperimentConfig c = parse_config("");
  EXPECT_EQ(c.env.name, "gridworld-4x4");
  EXPECT_EQ(c.horizon(), 30);
  EXPECT_DOUBLE_EQ(c.q_min(), -0.7 * 30);
  EXPECT_EQ(c.lnt.mode, Mode::lnt);
  EXPECT_EQ(c.run_name(), "gridworld-4x4-lnt-seed0");
}

TEST(ConfigLoader, DerivedValuesFollowTheFinalValues) {
  // Q_min comes from the horizon and safety after overrides, never a stale default
  const ExperimentConfig c = parse_config("[env]\nname = \"gridworld-8x8\"\n", {"lnt.safety=0.5"});
  EXPECT_EQ(c.horizon(), 100);
  EXPECT_DOUBLE_EQ(c.q_min(), -50.0);
  const ExperimentConfig d = parse_config("[lnt]\nq_min = -7\n", {"env.horizon=12"});
  EXPECT_EQ(d.trainer_config().horizon, 12);
  EXPECT_DOUBLE_EQ(d.trainer_config().q_min, -7.0);
}

TEST(ConfigLoader, ThePaperProtocolsQMinIsTheDiscountedValueOfSafetyTimesTSteps) {
  // r_low (1 - gamma^((1 - p) T)) / (1 - gamma): inside [r_low / (1 - gamma), 0] whatever T is
  EXPECT_NEAR(discounted_q_min(0.3, 500, 0.99, -1.0), -(1.0 - std::pow(0.99, 350.0)) / 0.01, 1e-9);
  EXPECT_NEAR(discounted_q_min(0.3, 500, 0.99, -1.0), -97.03, 0.01);
  EXPECT_NEAR(discounted_q_min(0.5, 30, 0.99, -1.0), -(1.0 - std::pow(0.99, 15.0)) / 0.01, 1e-9);
  EXPECT_GT(discounted_q_min(0.0, 1000000, 0.99, -1.0), -100.0 - 1e-9);
  const std::string cheetah = "[env]\nname = \"cliff-cheetah\"\n[reset]\nalgo = \"sac\"\n";
  const ExperimentConfig paper = parse_config(cheetah, {"lnt.protocol=paper", "lnt.reset_attempts=2"});
  EXPECT_EQ(paper.lnt.protocol, Protocol::paper);
  EXPECT_NEAR(paper.q_min(), discounted_q_min(0.3, 500, 0.99, -1.0), 1e-9);
  EXPECT_EQ(paper.trainer_config().reset_attempts, 2);  // N is the user's, as in the paper's own sweep
  EXPECT_EQ(parse_config(cheetah, {"lnt.protocol=paper"}).trainer_config().reset_attempts, 1);  // the code's
  EXPECT_DOUBLE_EQ(paper.trainer_config().reset_discount, 0.99);
  // an explicit q_min is kept; "auto" derives it
  EXPECT_DOUBLE_EQ(parse_config(cheetah, {"lnt.protocol=paper", "lnt.q_min=-60"}).q_min(), -60.0);
  EXPECT_NEAR(parse_config("[lnt]\nq_min = -60\n", {"lnt.q_min=auto"}).q_min(), -0.7 * 30, 1e-9);
  EXPECT_NE(error_of("", {"lnt.q_min=often"}).find("\"auto\""), std::string::npos);
  EXPECT_NE(error_of("", {"lnt.protocol=mine"}).find("lnt.protocol"), std::string::npos);
}

TEST(ConfigLoader, TerminalResetValueIsStayingAtTheLowestResetRewardForever) {
  // gamma * r_low / (1 - gamma), with r_low of the chosen reset reward and gamma of the reset agent
  const std::string walker = "[env]\nname = \"bipedal-walker\"\n[reset]\nalgo = \"sac\"\n";
  EXPECT_NEAR(parse_config(walker).trainer_config().terminal_reset_value, 0.99 * -5.6 / 0.01, 1e-9);
  EXPECT_NEAR(parse_config(walker, {"env.reset_reward=hull_high", "reset.gamma=0.9"}).terminal_reset_value(),
              0.9 * (-5.0 - 5.0 * 3.14159265358979) / 0.1, 1e-6);
  EXPECT_NEAR(parse_config(walker, {"env.reset_reward=stand_still"}).terminal_reset_value(), 0.99 * -4.0 / 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(parse_config(walker, {"lnt.terminal_reset_value=-3"}).trainer_config().terminal_reset_value, -3.0);
  // a gridworld's reset reward is at least -1; DDQN's gamma is 0.99
  EXPECT_NEAR(parse_config("").terminal_reset_value(), -99.0, 1e-9);
  EXPECT_NE(error_of("", {"lnt.terminal_reset_value=low"}).find("lnt.terminal_reset_value"), std::string::npos);
}

TEST(ConfigLoader, ASacResetCriticLeavesOutTheEntropyBonus) {
  const std::string sac = "[forward]\nalgo = \"sac\"\n[reset]\nalgo = \"sac\"\n";
  const ExperimentConfig c = parse_config(sac);
  EXPECT_TRUE(c.forward.settings_as<SacConfig>().backup_entropy);
  EXPECT_FALSE(c.reset.settings_as<SacConfig>().backup_entropy);
  EXPECT_NE(to_toml(c).find("backup_entropy = false"), std::string::npos);
  EXPECT_TRUE(parse_config(sac, {"reset.backup_entropy=true"}).reset.settings_as<SacConfig>().backup_entropy);
}

TEST(ConfigLoader, OverridesTakeTomlValuesOrBareStrings) {
  const ExperimentConfig c = parse_config("[forward]\nhidden = [8]\n",
                                          {"forward.hidden=[32, 16]", "lnt.mode=status_quo", "run.name=my run",
                                           "reset.learning_rate=1e-3", "lnt.share_experience=true", "run.seed=4"});
  EXPECT_EQ(c.forward.settings_as<DdqnConfig>().hidden, (std::vector<int64_t>{32, 16}));
  EXPECT_EQ(c.lnt.mode, Mode::status_quo);
  EXPECT_EQ(c.run.name, "my run");
  EXPECT_DOUBLE_EQ(c.reset.settings_as<DdqnConfig>().learning_rate, 1e-3);
  EXPECT_TRUE(c.lnt.share_experience);
  EXPECT_EQ(c.run.seed, 4);
}

// A string key takes an override's text as written, whatever TOML would make of it.
TEST(ConfigLoader, AStringKeyTakesTheOverridesTextAsWritten) {
  EXPECT_EQ(parse_config("", {"run.name=2024"}).run.name, "2024");
  EXPECT_EQ(parse_config("", {"run.name=nan"}).run.name, "nan");
  EXPECT_EQ(parse_config("", {"run.name=true"}).run.name, "true");
  EXPECT_EQ(parse_config("", {"run.output_dir=1e3"}).run.output_dir, "1e3");
  EXPECT_EQ(parse_config("", {"run.name=\"quoted\""}).run.name, "quoted");  // a TOML string stays one
  EXPECT_EQ(parse_config("", {"run.seed=7"}).run.seed, 7);                  // other keys: TOML values
}

// A value of the wrong type in a file is named with its FILE:LINE, as an unknown key is.
TEST(ConfigLoader, AWrongTypeNamesItsFileAndLine) {
  EXPECT_EQ(error_of_file("[run]\ntotal_steps = \"many\"\n"),
            "FILE:2: run.total_steps must be an integer, got a string");
  EXPECT_EQ(error_of("", {"run.total_steps=many"}), "run.total_steps must be an integer, got a string");
}

TEST(ConfigLoader, TheResetAgentExploresInResetPhasesUnlessToldNotTo) {
  EXPECT_TRUE(parse_config("").trainer_config().explore_in_reset);
  const ExperimentConfig c = parse_config("", {"lnt.explore_in_reset=false"});
  EXPECT_FALSE(c.trainer_config().explore_in_reset);
  EXPECT_NE(to_toml(c).find("explore_in_reset = false"), std::string::npos);
  EXPECT_NE(error_of("", {"lnt.explore_in_reset=2"}).find("lnt.explore_in_reset"), std::string::npos);
}

TEST(ConfigLoader, AbortsNeedNotBeRecoverableNorHandBackUnlessAsked) {
  const std::vector<std::pair<std::string, bool TrainerConfig::*>> keys{
      {"abort_only_if_recoverable", &TrainerConfig::abort_only_if_recoverable},
      {"hand_back", &TrainerConfig::hand_back}};
  for (const auto& [key, field] : keys) {
    EXPECT_FALSE(parse_config("").trainer_config().*field) << key;
    const ExperimentConfig c = parse_config("", {"lnt." + key + "=true"});
    EXPECT_TRUE(c.trainer_config().*field) << key;
    EXPECT_NE(to_toml(c).find(key + " = true"), std::string::npos) << key;
  }
}

TEST(ConfigLoader, BadOverridesNameTheProblem) {
  EXPECT_NE(error_of("", {"seed"}).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(error_of("", {"seed=3"}).find("the key must be section.key"), std::string::npos);
  EXPECT_NE(error_of("", {"a.b.c=3"}).find("the key must be section.key"), std::string::npos);
  EXPECT_NE(error_of("", {"trainer.seed=3"}).find("unknown section 'trainer'"), std::string::npos);
  EXPECT_NE(error_of("", {"run.sead=3"}).find("run.sead: unknown key"), std::string::npos);
  EXPECT_NE(error_of("", {"run.seed=three"}).find("run.seed must be an integer"), std::string::npos);
}

TEST(ConfigLoader, AnUnknownKeyInAFileIsNamedWithItsLine) {
  EXPECT_EQ(error_of("[run]\nseed = 1\nsead = 3\n", {}).rfind("config:3: run.sead: unknown key", 0), 0u)
      << error_of("[run]\nseed = 1\nsead = 3\n", {});
  EXPECT_EQ(error_of("", {"run.sead=3"}).rfind("run.sead: unknown key", 0), 0u);  // an override has no line
  // a key of another algorithm, left over by a switch of algo, says whose it is
  const std::string switched =
      error_of("[forward]\nalgo = \"ddqn\"\nepsilon_decay_steps = 100\n", {"forward.algo=sac"});
  EXPECT_NE(switched.find("config:3: forward.epsilon_decay_steps: unknown key: it belongs to algo = \"ddqn\", and this "
                          "[forward] has algo = \"sac\""),
            std::string::npos)
      << switched;
}

TEST(ConfigLoader, MissingFileIsNamed) {
  try {
    load_config("/nonexistent/lnt.toml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/lnt.toml' does not exist"), std::string::npos);
  }
}

TEST(ConfigLoader, ResolvedConfigRoundTrips) {
  ExperimentConfig c = parse_config("[env]\nmap = [\"SFH\", \"FFG\"]\n[reset]\nensemble_size = 5\n",
                                    {"lnt.abort_rule=pessimistic", "run.total_steps=123"});
  const ExperimentConfig again = parse_config(to_toml(c));
  EXPECT_EQ(to_toml(again), to_toml(c));
  EXPECT_EQ(again.env.map, c.env.map);
  EXPECT_EQ(again.reset.settings_as<DdqnConfig>().replay.ensemble_size, 5);
  EXPECT_EQ(again.lnt.abort_rule, AbortRule::pessimistic);
  EXPECT_DOUBLE_EQ(again.q_min(), c.q_min());
  EXPECT_DOUBLE_EQ(again.terminal_reset_value(), c.terminal_reset_value());
  EXPECT_EQ(again.run.total_steps, 123);
  EXPECT_EQ(again.run_name(), c.run_name());
}

TEST(ConfigLoader, AResolvedConfigEditedByCodeIsValidatedAgainButNotRederived) {
  ExperimentConfig c = parse_config("", {"env.horizon=40"});
  const double q_min = c.q_min();
  c.lnt.safety = 0.0;  // derived values stay as resolved
  resolve_config(c);
  EXPECT_DOUBLE_EQ(c.q_min(), q_min);
  c.env.name = "no-such-env";
  EXPECT_THROW(resolve_config(c), ConfigError);
  c = parse_config("", {"lnt.mode=status_quo"});
  c.failure.enabled = true;
  try {
    resolve_config(c);
    ADD_FAILURE() << "an enabled failure critic outside lnt mode was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("failure.enabled"), std::string::npos) << e.what();
  }
}

TEST(ConfigLoader, BundledConfigsLoad) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(LNT_SOURCE_DIR) / "configs")) {
    EXPECT_NO_THROW(load_config(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

// The documented rule for Q_min (docs/results.md): every bundled LNT config of a continuous task on
// the paper's protocol sets the fraction 0.7 of the lowest value of a T-step reset phase.
TEST(ConfigLoader, TheLocomotionAndArmConfigsFollowLntsRuleForQMin) {
  EXPECT_NEAR(value_fraction_q_min(0.3, 500, 0.99, -1.0), -0.7 * (1.0 - std::pow(0.99, 500.0)) / 0.01, 1e-9);
  EXPECT_NEAR(value_fraction_q_min(0.3, 500, 0.99, -1.0), -69.54, 0.01);
  int checked = 0;
  for (const char* task : {"cliff-cheetah", "cliff-walker", "hopper", "pusher", "peg-insertion"}) {
    const ExperimentConfig c = load_config(std::string(LNT_SOURCE_DIR) + "/configs/" + task + "-lnt.toml");
    ASSERT_EQ(c.lnt.protocol, Protocol::paper) << task;
    const EnvSpec& spec = check_env_config(c.env);
    const double rule =
        value_fraction_q_min(0.3, c.env.horizon, discount(c.reset), spec.lowest_reset_reward(c.env.reset_reward));
    EXPECT_NEAR(c.q_min(), rule, 0.05) << task << ": q_min " << c.q_min() << ", the rule says " << rule;
    EXPECT_EQ(c.lnt.give_up_after, 100) << task;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

// The expected message of a fixture: its first line, "# expect: ...".
std::string expected_message(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  return first.rfind(tag, 0) == 0 ? first.substr(tag.size()) : "";
}

TEST(ConfigLoader, EveryMalformedFixtureFailsWithItsMessage) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(LNT_SOURCE_DIR) / "tests/fixtures/bad_configs")) {
    const std::string expect = expected_message(entry.path());
    ASSERT_FALSE(expect.empty()) << entry.path() << " has no '# expect:' line";
    try {
      load_config(entry.path().string());
      ADD_FAILURE() << entry.path() << " loaded without error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos)
          << entry.path() << "\n  message: " << e.what() << "\n  expected: " << expect;
    }
    ++n;
  }
  EXPECT_GE(n, 15);
}

// Every key of every section, and of every algorithm, documents itself.
TEST(ConfigKeys, EveryKeyHasADocADefaultAndItsAllowedValues) {
  const std::vector<KeyDoc> keys = config_keys();
  ASSERT_GT(keys.size(), 60u);
  for (const KeyDoc& k : keys) {
    const std::string where = k.section + (k.algo.empty() ? "" : "(" + k.algo + ")") + "." + k.key;
    EXPECT_GT(k.doc.size(), 10u) << where << " has no doc";
    EXPECT_FALSE(k.default_value.empty()) << where;
    EXPECT_FALSE(k.allowed.empty()) << where;
  }
  for (const std::string section : {"run", "env", "lnt", "forward", "reset", "failure"})
    EXPECT_TRUE(std::any_of(keys.begin(), keys.end(), [&](const KeyDoc& k) { return k.section == section; }))
        << section;
}

// The defaults `lnt keys` shows are the ones a run gets: a reset SAC agent
// leaves out the entropy bonus, a forward one keeps it.
TEST(ConfigKeys, AgentDefaultsAreThoseOfTheirRole) {
  auto default_of = [](const std::string& section, const std::string& algo, const std::string& key) {
    for (const KeyDoc& k : config_keys())
      if (k.section == section && k.algo == algo && k.key == key) return k.default_value;
    return std::string("missing");
  };
  EXPECT_EQ(default_of("forward", "sac", "backup_entropy"), "true");
  EXPECT_EQ(default_of("reset", "sac", "backup_entropy"), "false");
  EXPECT_EQ(default_of("forward", "ddqn", "batch_size"), "32");
  EXPECT_EQ(default_of("forward", "ddpg", "hidden"), "[400, 300]");
  EXPECT_EQ(default_of("lnt", "", "q_min"), "unset");
}

}  // namespace
}  // namespace lnt

namespace lnt {
namespace {

// A gridworld with two parameters of its own, for the tests of [env]'s declared keys.
const std::string& parametrised_gridworld() {
  static const std::string name = [] {
    EnvSpec spec = EnvRegistry::global().get("gridworld-4x4");
    spec.name = "test-parametrised-gridworld";
    spec.parameters = {{.name = "drop_at", .value = 2.0, .range = {.min = 0.0, .max = 10.0}, .doc = "a number"},
                       {.name = "rows",
                        .value = 4,
                        .type = EnvParameter::Type::integer,
                        .range = {.min = 2, .max = 9},
                        .doc = "an integer"}};
    EnvRegistry::global().add(spec);
    return spec.name;
  }();
  return name;
}

TEST(EnvParameters, AreKeysOfEnvCheckedAndResolvedLikeEveryOther) {
  const std::string head = "[env]\nname = \"" + parametrised_gridworld() + "\"\n";
  const ExperimentConfig defaults = parse_config(head);
  EXPECT_EQ(defaults.env.parameter("drop_at"), 2.0);  // the declared defaults, once resolved
  EXPECT_EQ(defaults.env.parameters.at("rows"), 4.0);
  const ExperimentConfig set = parse_config(head + "drop_at = 3.5\n", {"env.rows=7"});
  EXPECT_EQ(set.env.parameter("drop_at"), 3.5);
  EXPECT_EQ(set.env.parameter("rows"), 7.0);
  EXPECT_THROW(set.env.parameter("nothing"), std::invalid_argument);
  // the resolved config holds them, and reads back the same
  const std::string toml = to_toml(set);
  EXPECT_NE(toml.find("drop_at = 3.5"), std::string::npos) << toml;
  EXPECT_NE(toml.find("rows = 7"), std::string::npos) << toml;
  EXPECT_EQ(to_toml(parse_config(toml)), toml);
  // out of range, of the wrong type, or not declared: one message naming the key
  EXPECT_NE(error_of(head + "drop_at = 11.0\n").find("env.drop_at = 11 is out of range"), std::string::npos)
      << error_of(head + "drop_at = 11.0\n");
  EXPECT_NE(error_of(head, {"env.rows=2.5"}).find("env.rows"), std::string::npos);
  const std::string unknown = error_of(head, {"env.drop=1"});
  EXPECT_NE(unknown.find("env.drop: unknown key"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("drop_at"), std::string::npos) << unknown;  // named among the allowed keys
  // another environment's parameter is not this one's
  EXPECT_NE(error_of("[env]\nname = \"gridworld-4x4\"\ndrop_at = 1.0\n").find("env.drop_at: unknown key"),
            std::string::npos);
}

TEST(EnvParameters, ARegistrationRefusesAKeyOfEnvItselfATwinOrADefaultOutOfRange) {
  EnvRegistry registry;
  EnvSpec spec = EnvRegistry::global().get("gridworld-4x4");
  spec.parameters = {{.name = "horizon", .value = 1}};
  EXPECT_THROW(registry.add(spec), std::invalid_argument);
  spec.parameters = {{.name = "a", .value = 1}, {.name = "a", .value = 2}};
  EXPECT_THROW(registry.add(spec), std::invalid_argument);
  spec.parameters = {{.name = "a", .value = 5, .range = {.min = 0, .max = 1}}};
  EXPECT_THROW(registry.add(spec), std::invalid_argument);
  spec.parameters = {{.name = "a", .value = 0.5, .range = {.min = 0, .max = 1}}};
  EXPECT_NO_THROW(registry.add(spec));
}

}  // namespace
}  // namespace lnt
