// SAC, TD3 and DDPG: the tanh log-probability, Polyak averaging, K critic
// values, action scaling, NaN detection and save-load-continue.
#include <gtest/gtest.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <numbers>
#include <random>
#include <thread>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/agents/ddpg.hpp"
#include "lnt/agents/sac.hpp"
#include "lnt/agents/td3.hpp"
#include "lnt/core/error.hpp"
#include "lnt/trainer/update_worker.hpp"
#include "support/actor_critics.hpp"
#include "support/scripted.hpp"
#include "support/work_shares.hpp"

namespace lnt {
namespace {

// An actor-critic agent from the registry, as its own type: its facets' methods are its own.
std::unique_ptr<ActorCriticAgent> make_actor_critic(const AgentConfig& config, const Space& observations,
                                                    const Space& actions, uint64_t seed, const std::string& name) {
  std::unique_ptr<Agent> agent = make_agent(config, observations, actions, seed, name);
  auto* actor_critic = dynamic_cast<ActorCriticAgent*>(agent.get());
  if (!actor_critic) throw std::logic_error("algorithm '" + config.algo + "' is no actor-critic");
  agent.release();
  return std::unique_ptr<ActorCriticAgent>(actor_critic);
}

const Space kObs = Space::box(3, -10.0f, 10.0f);
const Space kAct = Space::box({-2.0f, 0.0f}, {2.0f, 1.0f});

// log p(a) for a = tanh(u), u ~ N(mean, std), in double precision by the textbook formula.
double reference_log_prob(double u, double mean, double log_std) {
  const double z = (u - mean) / std::exp(log_std);
  const double gaussian = -0.5 * z * z - log_std - 0.5 * std::log(2.0 * std::numbers::pi);
  return gaussian - std::log(1.0 - std::tanh(u) * std::tanh(u));
}

TEST(Sac, SquashedLogProbMatchesTheChangeOfVariables) {
  for (double u : {-3.0, -0.7, 0.0, 0.4, 2.5}) {
    const double got =
        squashed_gaussian_log_prob(torch::tensor({{u}}, torch::kDouble), torch::tensor({{0.2}}, torch::kDouble),
                                   torch::tensor({{-0.5}}, torch::kDouble))
            .item<double>();
    EXPECT_NEAR(got, reference_log_prob(u, 0.2, -0.5), 1e-9) << "u = " << u;
  }
  // the density of a integrates to one over (-1, 1)
  double total = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double a = -1.0 + (i + 0.5) * 2.0 / n;
    total += std::exp(reference_log_prob(std::atanh(a), 0.2, -0.5)) * 2.0 / n;
  }
  EXPECT_NEAR(total, 1.0, 1e-3);
  // dimensions add up
  const torch::Tensor two =
      squashed_gaussian_log_prob(torch::tensor({{0.3, -1.0}}), torch::zeros({1, 2}), torch::zeros({1, 2}));
  EXPECT_NEAR(two.item<float>(), reference_log_prob(0.3, 0, 0) + reference_log_prob(-1.0, 0, 0), 1e-5);
}

TEST(ActorCritic, TargetsFollowTau) {
  torch::nn::Linear online(2, 2), target(2, 2);
  const torch::Tensor before = target->weight.clone();
  polyak_average(*target, *online, 0.25);
  EXPECT_TRUE(torch::allclose(target->weight, 0.75 * before + 0.25 * online->weight));
  polyak_average(*target, *online, 1.0);
  EXPECT_TRUE(torch::allclose(target->weight, online->weight));
}

TEST(ActorCritic, EnsemblesAverageAsTheirParametersDo) {
  // the ensembles' own overload gives what the parameter-by-parameter one gives, to the last bit
  const EnsembleMlpOptions shape{2, 3, 1, {4, 4}, 1};
  EnsembleMlp online(shape), target(EnsembleMlpOptions{2, 3, 1, {4, 4}, 2}),
      reference(EnsembleMlpOptions{2, 3, 1, {4, 4}, 2});
  polyak_average(*target, *online, 0.3);
  polyak_average(static_cast<torch::nn::Module&>(*reference), static_cast<torch::nn::Module&>(*online), 0.3);
  const auto mine = target->parameters(), theirs = reference->parameters();
  ASSERT_EQ(mine.size(), theirs.size());
  for (size_t i = 0; i < mine.size(); ++i) EXPECT_TRUE(torch::equal(mine[i], theirs[i]));
  EXPECT_FALSE(torch::equal(mine[0], online->parameters()[0]));
  EXPECT_THROW(polyak_average(*target, *EnsembleMlp(EnsembleMlpOptions{2, 3, 1, {4}, 1}), 0.3), std::invalid_argument);
}

TEST(ActorCritic, AnAveragesPiecesInAnyOrderAreTheWholeAverage) {
  const EnsembleMlpOptions shape{5, 23, 1, {128, 128}, 1};
  EnsembleMlp online(shape), whole(EnsembleMlpOptions{5, 23, 1, {128, 128}, 2}),
      cut(EnsembleMlpOptions{5, 23, 1, {128, 128}, 2});
  const int64_t pieces = polyak_pieces(*online);
  ASSERT_GT(pieces, 2);
  polyak_average(*whole, *online, 0.3);
  for (int64_t piece = pieces - 1; piece >= 0; --piece) polyak_average(*cut, *online, 0.3, piece, pieces);
  const auto mine = cut->parameters(), theirs = whole->parameters();
  for (size_t i = 0; i < mine.size(); ++i) EXPECT_TRUE(torch::equal(mine[i], theirs[i])) << "tensor " << i;
  // one piece alone leaves the rest as it was
  EnsembleMlp once(EnsembleMlpOptions{5, 23, 1, {128, 128}, 2}), untouched(EnsembleMlpOptions{5, 23, 1, {128, 128}, 2});
  polyak_average(*once, *online, 0.3, 0, pieces);
  EXPECT_FALSE(torch::equal(once->parameters()[0], untouched->parameters()[0]));
  EXPECT_TRUE(torch::equal(once->parameters().back(), untouched->parameters().back()));
}

using testing::base_of;

AgentConfig config_for(const std::string& algo, int64_t k) { return testing::small_actor_critic(algo, k); }

// The mean critic value after SAC learns from transitions that all pay 0.
double sac_value_of_nothing(bool backup_entropy) {
  AgentConfig c = config_for("sac", 2);
  SacConfig& sac = c.settings_as<SacConfig>();
  sac.base.critic_learning_rate = 3e-3;
  sac.base.replay.gamma = 0.9;
  sac.autotune = false;
  sac.backup_entropy = backup_entropy;
  auto agent = make_actor_critic(c, kObs, kAct, 3, "test");
  std::mt19937_64 rng(1);
  std::vector<float> o(3), next(3), q(2);
  Action a = Action::for_space(kAct);
  for (int t = 0; t < 1000; ++t) {
    for (float& v : next) v = std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
    agent->act(o, true, a);
    agent->observe({o, a, 0.0, next, false});
    agent->update();
    o = next;
  }
  double mean = 0.0;
  for (int i = 0; i < 20; ++i) {
    for (float& v : o) v = std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
    agent->act(o, true, a);
    agent->q_values(o, a, q);
    mean += (q[0] + q[1]) / 40.0;
  }
  return mean;
}

TEST(Sac, WithoutEntropyBackupTheCriticsEstimateThePlainReturn) {
  // nothing is ever paid: the plain return is 0, the soft one alpha * entropy / (1 - gamma)
  // (the minimum over two critics in the target pulls the plain one slightly below 0)
  const double plain = sac_value_of_nothing(false), soft = sac_value_of_nothing(true);
  EXPECT_LT(std::abs(plain), 0.4);
  EXPECT_GT(soft, 2.5);
  EXPECT_GT(soft - plain, 10.0 * std::abs(plain));
}

// FLOPs of an update from the networks, K and the batch: obs 3, act 2, 16-16
// hidden, K = 2, batch 8; an actor pass of 736 FLOPs per sample (SAC's actor
// has 4 outputs: 2 x (3*16 + 16*16 + 16*4)), 672 for a deterministic actor, a
// critic pass of 704 (2 x (5*16 + 16*16 + 16)).
TEST(ActorCritic, UpdateFlopsCountEveryPass) {
  // SAC: 4 actor passes; 6 of each critic (target 1, critic step 3, actor step 2: back to the actions only)
  EXPECT_DOUBLE_EQ(update_flops_of(*make_actor_critic(config_for("sac", 2), kObs, kAct, 1, "f")),
                   8.0 * (4 * 736 + 6 * 2 * 704));
  // TD3: the actor step (3 actor passes, 2 of the first critic alone) every other update
  EXPECT_DOUBLE_EQ(update_flops_of(*make_actor_critic(config_for("td3", 2), kObs, kAct, 1, "f")),
                   8.0 * (2.5 * 672 + (4.0 * 2 + 1.0) * 704));
  EXPECT_DOUBLE_EQ(update_flops_of(*make_actor_critic(config_for("ddpg", 2), kObs, kAct, 1, "f")),
                   8.0 * (4 * 672 + 6 * 2 * 704));
  // independent batches: the actor sees every member's batch, each critic all K of them
  AgentConfig independent = config_for("sac", 2);
  base_of(independent).replay.ensemble_batches = EnsembleBatches::independent;
  EXPECT_DOUBLE_EQ(update_flops_of(*make_actor_critic(independent, kObs, kAct, 1, "f")),
                   8.0 * (4 * 2 * 736 + (3 * 2 + 3) * 2 * 704));
}

class EveryAlgorithm : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAlgorithm, ActsInsideTheBoxAndReportsKCriticValues) {
  auto agent = make_actor_critic(config_for(GetParam(), 3), kObs, kAct, 1, "reset");
  EXPECT_EQ(agent->ensemble_size(), 3);
  std::vector<float> obs{0.5f, -1.0f, 2.0f}, q(3);
  Action a = Action::for_space(kAct);
  for (bool explore : {true, false}) {
    agent->act(obs, explore, a);
    EXPECT_GE(a.values[0], -2.0f);
    EXPECT_LE(a.values[0], 2.0f);
    EXPECT_GE(a.values[1], 0.0f);
    EXPECT_LE(a.values[1], 1.0f);
  }
  agent->q_values(obs, a, q);
  EXPECT_NE(q[0], q[1]);
  for (float v : q) EXPECT_TRUE(std::isfinite(v));
}

TEST_P(EveryAlgorithm, WarmsUpUntilLearningStartsTransitionsAreStored) {
  auto agent = make_actor_critic(config_for(GetParam(), 2), kObs, kAct, 1, "reset");
  std::vector<float> obs{0.5f, -1.0f, 2.0f};
  Action a = Action::for_space(kAct);
  for (int t = 0; t < 20; ++t) {  // learning_starts = 20
    EXPECT_TRUE(agent->warming_up()) << t;
    agent->act(obs, true, a);
    agent->observe({obs, a, 0.0, obs, false});
  }
  EXPECT_FALSE(agent->warming_up());
}

TEST_P(EveryAlgorithm, RejectsDiscreteActions) {
  EXPECT_THROW(make_actor_critic(config_for(GetParam(), 2), kObs, Space::discrete(3), 1, "forward"), ConfigError);
}

TEST_P(EveryAlgorithm, RejectsAReplayBufferLargerThanTheMachine) {
  AgentConfig c = config_for(GetParam(), 2);
  base_of(c).replay.buffer_size = int64_t{1} << 40;
  try {
    make_actor_critic(c, kObs, kAct, 1, "reset");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reset.buffer_size = 1099511627776 needs"), std::string::npos) << e.what();
  }
}

TEST_P(EveryAlgorithm, NonFiniteLossIsReported) {
  auto agent = make_actor_critic(config_for(GetParam(), 2), kObs, kAct, 1, "forward");
  std::vector<float> o{0, 0, 0};
  Action a = Action::for_space(kAct);
  for (int i = 0; i < 20; ++i) agent->observe({o, a, std::nan(""), o, false});
  EXPECT_THROW(agent->update(), NumericalError);
}

// Stream of transitions from a fixed generator, acting and learning as training does.
void feed(Agent& agent, std::mt19937_64& rng, int n) {
  std::vector<float> o(3), next(3);
  Action a = Action::for_space(kAct);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    for (auto& x : o) x = u(rng);
    for (auto& x : next) x = u(rng);
    agent.act(o, true, a);
    agent.observe({o, a, static_cast<double>(a.values[0] - o[0]), next, i % 9 == 0});
    agent.update();
  }
}

TEST_P(EveryAlgorithm, SaveLoadContinueIsBitIdentical) {
  torch::set_num_threads(1);
  const auto path = (std::filesystem::temp_directory_path() / ("lnt_ac_" + GetParam() + ".pt")).string();
  auto straight = make_actor_critic(config_for(GetParam(), 2), kObs, kAct, 5, "forward");
  std::mt19937_64 data(9);
  feed(*straight, data, 60);
  straight->save(path);
  feed(*straight, data, 60);

  auto resumed = make_actor_critic(config_for(GetParam(), 2), kObs, kAct, 77, "forward");
  resumed->load(path);
  std::filesystem::remove(path);
  std::mt19937_64 replay(9);
  {
    auto scratch = make_actor_critic(config_for(GetParam(), 2), kObs, kAct, 5, "forward");
    feed(*scratch, replay, 60);  // the same data stream position as at the save
  }
  feed(*resumed, replay, 60);

  std::vector<float> obs{0.1f, 0.2f, -0.3f}, qa(2), qb(2);
  Action aa = Action::for_space(kAct), ab = Action::for_space(kAct);
  straight->act(obs, false, aa);
  resumed->act(obs, false, ab);
  EXPECT_EQ(aa.values, ab.values);
  straight->q_values(obs, aa, qa);
  resumed->q_values(obs, ab, qb);
  EXPECT_EQ(qa, qb);
  straight->act(obs, true, aa);  // the exploration noise continues identically too
  resumed->act(obs, true, ab);
  EXPECT_EQ(aa.values, ab.values);
}

// The critics' passes shared member range by member range, on one thread or two, give the
// numbers of the whole ensemble on one thread, bit for bit, with shared and independent batches;
// at width 96 the critics' Adam step and target average are cut into pieces that the threads share.
TEST_P(EveryAlgorithm, SharedCriticWorkGivesTheNumbersOfOneThread) {
  torch::set_num_threads(1);
  for (const auto& [batches, width] :
       {std::pair{EnsembleBatches::shared, int64_t{16}}, std::pair{EnsembleBatches::independent, int64_t{16}},
        std::pair{EnsembleBatches::shared, int64_t{96}}}) {
    AgentConfig config = config_for(GetParam(), 5);
    base_of(config).replay.ensemble_batches = batches;
    base_of(config).hidden = {width, width};
    if (width == 96) ASSERT_GT(polyak_pieces(*EnsembleMlp(EnsembleMlpOptions{5, 3 + 2, 1, {96, 96}, 0})), 1);
    auto whole = make_actor_critic(config, kObs, kAct, 5, "forward");
    auto cut = make_actor_critic(config, kObs, kAct, 5, "forward");
    auto concurrent = make_actor_critic(config, kObs, kAct, 5, "forward");
    auto helped = make_actor_critic(config, kObs, kAct, 5, "forward");
    testing::MemberByMember member_by_member;
    testing::OddMembersElsewhere odd_members_elsewhere;
    UpdateWorker worker;
    testing::ScriptedAgent idle([](float) { return int64_t{0}; });  // its update returns at once: the worker helps
    cut->share_work(&member_by_member);
    concurrent->share_work(&odd_members_elsewhere);
    helped->share_work(&worker);
    const std::vector<ActorCriticAgent*> sharing{cut.get(), concurrent.get(), helped.get()};
    std::mt19937_64 rng(9);
    std::vector<float> o(3), next(3);
    Action a = Action::for_space(kAct), other = Action::for_space(kAct);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 60; ++i) {
      for (auto& x : o) x = u(rng);
      for (auto& x : next) x = u(rng);
      whole->act(o, true, a);
      for (ActorCriticAgent* agent : sharing) {
        agent->act(o, true, other);
        ASSERT_EQ(a.values, other.values) << "step " << i;
      }
      const double reward = a.values[0] - o[0];
      whole->observe({o, a, reward, next, i % 9 == 0});
      for (Agent* agent : sharing) agent->observe({o, a, reward, next, i % 9 == 0});
      const UpdateStats expected = whole->update();
      ASSERT_EQ(cut->update().loss, expected.loss) << "step " << i;
      ASSERT_EQ(concurrent->update().loss, expected.loss) << "step " << i;
      worker.start(idle);
      while (!worker.helping(1)) std::this_thread::yield();  // the worker helps from the first piece on
      const UpdateStats helped_stats = helped->update();
      worker.wait();
      ASSERT_EQ(helped_stats.loss, expected.loss) << "step " << i;
    }
    std::vector<float> q_whole(5), q(5);
    whole->q_values(o, a, q_whole);
    for (ActorCriticAgent* agent : sharing) {
      agent->q_values(o, a, q);
      EXPECT_EQ(q, q_whole);
    }
    helped->share_work(nullptr);
  }
}

INSTANTIATE_TEST_SUITE_P(Algorithms, EveryAlgorithm, ::testing::Values("sac", "td3", "ddpg"),
                         [](const auto& info) { return info.param; });

// The batched policy gives, row by row, the actions act() gives without exploration.
TEST(ActorCritic, ActBatchIsActWithoutExplorationRowByRow) {
  for (const std::string algo : {"sac", "td3", "ddpg"}) {
    auto agent = make_actor_critic(config_for(algo, 2), kObs, kAct, 3, "test");
    const std::vector<float> observations{0.5f, -1.0f, 2.0f, 3.0f, 0.0f, -7.0f, -0.1f, 9.0f, 1.0f};
    std::vector<float> batched(3 * 2);
    ASSERT_TRUE(agent->act_batch(observations, batched)) << algo;
    Action one = Action::for_space(kAct);
    for (size_t i = 0; i < 3; ++i) {
      agent->act(std::span<const float>(observations).subspan(3 * i, 3), /*explore=*/false, one);
      EXPECT_NEAR(batched[2 * i], one.values[0], 1e-6) << algo << " row " << i;
      EXPECT_NEAR(batched[2 * i + 1], one.values[1], 1e-6) << algo << " row " << i;
      EXPECT_GE(batched[2 * i + 1], 0.0f);  // env scale: the second action lies in [0, 1]
    }
  }
}

}  // namespace
}  // namespace lnt
