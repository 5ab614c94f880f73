// RLtools' own SAC or TD3 update at lnt bench's shapes, for bench/rltools_updates.sh: a
// synthetic task (observations of 17 standard normals, 6 actions, a normal reward, no
// terminals, as `lnt bench` fills its replay buffer) fills RLtools' replay buffer with
// 10,000 steps of its own loop, then the update part of RLtools' loop step (batch gather,
// noise, both critics, targets, actor, as in rl/algorithms/{sac,td3}/loop/core) is timed.
// Built against an RLtools source tree with OpenBLAS; the algorithm, batch and width come
// from -DLNT_BENCH_TD3, -DLNT_BENCH_BATCH=64 and -DLNT_BENCH_HIDDEN=256. Prints one JSON line.
#ifdef RL_TOOLS_BACKEND_ENABLE_BLAS
#define RL_TOOLS_NN_DISABLE_GENERIC_FORWARD_BACKWARD
#endif
#include <rl_tools/nn/operations_cpu_mux.h>
#include <rl_tools/nn/optimizers/adam/instance/operations_generic.h>
#include <rl_tools/operations/cpu_mux.h>
#ifdef LNT_BENCH_TD3
#include <rl_tools/nn/layers/td3_sampling/operations_generic.h>
#else
#include <rl_tools/nn/layers/sample_and_squash/operations_generic.h>
#endif
#include <rl_tools/nn/optimizers/adam/operations_generic.h>
#include <rl_tools/nn_models/mlp/operations_generic.h>
#include <rl_tools/nn_models/random_uniform/operations_generic.h>
#include <rl_tools/nn_models/sequential/operations_generic.h>
#include <rl_tools/rl/environments/environments.h>
#include <rl_tools/rl/environments/operations_generic.h>

#include <chrono>
#include <cstdio>

// The synthetic task: 17 observations, 6 actions, random transitions.
RL_TOOLS_NAMESPACE_WRAPPER_START
namespace rl_tools::rl::environments {
namespace synthetic {
template <typename TI>
struct Observation {
  static constexpr TI DIM = 17;
};
template <typename T, typename TI>
struct State {
  static constexpr TI DIM = 17;
  T x[DIM];
};
struct Parameters {};
}  // namespace synthetic
template <typename T_T, typename T_TI>
struct Synthetic : Environment<T_T, T_TI> {
  using T = T_T;
  using TI = T_TI;
  using State = synthetic::State<T, TI>;
  using Parameters = synthetic::Parameters;
  using Observation = synthetic::Observation<TI>;
  using ObservationPrivileged = Observation;
  static constexpr TI N_AGENTS = 1;
  static constexpr TI ACTION_DIM = 6;
  static constexpr TI EPISODE_STEP_LIMIT = 1000;
};
}  // namespace rl_tools::rl::environments
namespace rl_tools {
template <typename DEVICE, typename T, typename TI>
static void malloc(DEVICE&, const rl::environments::Synthetic<T, TI>&) {}
template <typename DEVICE, typename T, typename TI>
static void free(DEVICE&, const rl::environments::Synthetic<T, TI>&) {}
template <typename DEVICE, typename T, typename TI>
static void init(DEVICE&, const rl::environments::Synthetic<T, TI>&) {}
template <typename DEVICE, typename T, typename TI, typename RNG>
static void sample_initial_parameters(DEVICE&, const rl::environments::Synthetic<T, TI>&,
                                      rl::environments::synthetic::Parameters&, RNG&) {}
template <typename DEVICE, typename T, typename TI>
static void initial_parameters(DEVICE&, const rl::environments::Synthetic<T, TI>&,
                               rl::environments::synthetic::Parameters&) {}
template <typename DEVICE, typename T, typename TI>
static void initial_state(DEVICE&, const rl::environments::Synthetic<T, TI>&, rl::environments::synthetic::Parameters&,
                          rl::environments::synthetic::State<T, TI>& state) {
  for (TI i = 0; i < 17; ++i) state.x[i] = 0;
}
template <typename DEVICE, typename T, typename TI, typename RNG>
static void sample_initial_state(DEVICE& device, const rl::environments::Synthetic<T, TI>&,
                                 rl::environments::synthetic::Parameters&,
                                 rl::environments::synthetic::State<T, TI>& state, RNG& rng) {
  for (TI i = 0; i < 17; ++i) state.x[i] = random::normal_distribution::sample(device.random, (T)0, (T)1, rng);
}
template <typename DEVICE, typename T, typename TI, typename ACTION_SPEC, typename RNG>
T step(DEVICE& device, const rl::environments::Synthetic<T, TI>&, rl::environments::synthetic::Parameters&,
       const rl::environments::synthetic::State<T, TI>&, const Matrix<ACTION_SPEC>&,
       rl::environments::synthetic::State<T, TI>& next_state, RNG& rng) {
  for (TI i = 0; i < 17; ++i) next_state.x[i] = random::normal_distribution::sample(device.random, (T)0, (T)1, rng);
  return 0.05;
}
template <typename DEVICE, typename T, typename TI, typename ACTION_SPEC, typename RNG>
static T reward(DEVICE& device, const rl::environments::Synthetic<T, TI>&, rl::environments::synthetic::Parameters&,
                const rl::environments::synthetic::State<T, TI>&, const Matrix<ACTION_SPEC>&,
                const rl::environments::synthetic::State<T, TI>&, RNG& rng) {
  return random::normal_distribution::sample(device.random, (T)0, (T)1, rng);
}
template <typename DEVICE, typename T, typename TI, typename OBS_TYPE_SPEC, typename OBS_SPEC, typename RNG>
static void observe(DEVICE&, const rl::environments::Synthetic<T, TI>&, const rl::environments::synthetic::Parameters&,
                    const rl::environments::synthetic::State<T, TI>& state,
                    const rl::environments::synthetic::Observation<OBS_TYPE_SPEC>&, Matrix<OBS_SPEC>& observation,
                    RNG&) {
  for (TI i = 0; i < 17; ++i) set(observation, 0, i, state.x[i]);
}
template <typename DEVICE, typename T, typename TI, typename RNG>
static bool terminated(DEVICE&, const rl::environments::Synthetic<T, TI>&, rl::environments::synthetic::Parameters&,
                       const rl::environments::synthetic::State<T, TI>, RNG&) {
  return false;
}
}  // namespace rl_tools
RL_TOOLS_NAMESPACE_WRAPPER_END

#ifdef LNT_BENCH_TD3
#include <rl_tools/rl/algorithms/td3/loop/core/config.h>
#include <rl_tools/rl/algorithms/td3/loop/core/operations_generic.h>
namespace algo = rl_tools::rl::algorithms::td3;
#define LNT_BENCH_ALGO_PARAMETERS TD3_PARAMETERS
#else
#include <rl_tools/rl/algorithms/sac/loop/core/config.h>
#include <rl_tools/rl/algorithms/sac/loop/core/operations_generic.h>
namespace algo = rl_tools::rl::algorithms::sac;
#define LNT_BENCH_ALGO_PARAMETERS SAC_PARAMETERS
#endif

namespace rlt = rl_tools;
using DEVICE = rlt::devices::DEVICE_FACTORY<>;
using RNG = DEVICE::SPEC::RANDOM::ENGINE<>;
using T = float;
using TYPE_POLICY = rlt::numeric_types::Policy<T>;
using TI = typename DEVICE::index_t;
using ENVIRONMENT = rlt::rl::environments::Synthetic<T, TI>;
constexpr TI kBatch = LNT_BENCH_BATCH;
constexpr TI kFill = 10000;

struct LOOP_CORE_PARAMETERS : algo::loop::core::DefaultParameters<TYPE_POLICY, TI, ENVIRONMENT> {
  struct LNT_BENCH_ALGO_PARAMETERS
      : algo::loop::core::DefaultParameters<TYPE_POLICY, TI, ENVIRONMENT>::LNT_BENCH_ALGO_PARAMETERS {
    static constexpr TI ACTOR_BATCH_SIZE = kBatch;
    static constexpr TI CRITIC_BATCH_SIZE = kBatch;
  };
  static constexpr TI STEP_LIMIT = 1000000000;
  static constexpr TI REPLAY_BUFFER_CAP = kFill;
  static constexpr TI N_WARMUP_STEPS = kFill;  // the loop only collects: the updates are called below
  static constexpr TI N_WARMUP_STEPS_CRITIC = STEP_LIMIT;
  static constexpr TI N_WARMUP_STEPS_ACTOR = STEP_LIMIT;
  static constexpr TI ACTOR_NUM_LAYERS = 3;
  static constexpr TI ACTOR_HIDDEN_DIM = LNT_BENCH_HIDDEN;
  static constexpr TI CRITIC_NUM_LAYERS = 3;
  static constexpr TI CRITIC_HIDDEN_DIM = LNT_BENCH_HIDDEN;
};
using CONFIG = algo::loop::core::Config<TYPE_POLICY, TI, RNG, ENVIRONMENT, LOOP_CORE_PARAMETERS>;
using STATE = CONFIG::State<CONFIG>;
using PARAMETERS = LOOP_CORE_PARAMETERS::LNT_BENCH_ALGO_PARAMETERS;

// The update part of RLtools' loop step for update number `i` (its intervals and shared batch).
void update(DEVICE& device, STATE& ts, TI i) {
  static_assert(CONFIG::CORE_PARAMETERS::SHARED_BATCH);
#ifdef LNT_BENCH_TD3
  const bool train_actor = i % PARAMETERS::ACTOR_TRAINING_INTERVAL == 0;
  rlt::gather_batch(device, ts.off_policy_runner, ts.critic_batch, ts.rng);
  auto noise = rlt::matrix_view(device, ts.critic_training_buffers.target_next_action_noise);
  rlt::target_action_noise(device, ts.actor_critic, noise, ts.rng);
  for (int c = 0; c < 2; ++c)
    rlt::train_critic(device, ts.actor_critic, ts.actor_critic.critics[c], ts.critic_batch,
                      ts.actor_critic.critic_optimizers[c], ts.actor_buffers[c], ts.actor_target_buffers[c],
                      ts.critic_buffers[c], ts.critic_target_buffers[c], ts.critic_training_buffers, ts.rng);
  if (i % PARAMETERS::CRITIC_TARGET_UPDATE_INTERVAL == 0) rlt::update_critic_targets(device, ts.actor_critic);
  if (train_actor)
    rlt::train_actor(device, ts.actor_critic, ts.critic_batch, ts.actor_critic.actor_optimizer, ts.actor_buffers[0],
                     ts.critic_buffers[0], ts.actor_training_buffers, ts.rng);
  if (i % PARAMETERS::ACTOR_TARGET_UPDATE_INTERVAL == 0) rlt::update_actor_target(device, ts.actor_critic);
#else
  static_assert(PARAMETERS::CRITIC_TRAINING_INTERVAL == 1 && PARAMETERS::ACTOR_TRAINING_INTERVAL == 1 &&
                PARAMETERS::CRITIC_TARGET_UPDATE_INTERVAL == 1);
  (void)i;
  rlt::gather_batch(device, ts.off_policy_runner, ts.critic_batch, ts.rng);
  rlt::randn(device, ts.action_noise_critic, ts.rng);
  for (int c = 0; c < 2; ++c)
    rlt::train_critic(device, ts.actor_critic, ts.actor_critic.critics[c], ts.critic_batch,
                      ts.actor_critic.critic_optimizers[c], ts.actor_target_buffers[c], ts.critic_buffers[c],
                      ts.critic_target_buffers[c], ts.critic_training_buffers[c], ts.action_noise_critic, ts.rng);
  rlt::update_critic_targets(device, ts.actor_critic);
  rlt::randn(device, ts.action_noise_actor, ts.rng);
  rlt::train_actor(device, ts.actor_critic, ts.critic_batch, ts.actor_critic.actor_optimizer, ts.actor_buffers[0],
                   ts.critic_buffers[0], ts.actor_training_buffers, ts.action_noise_actor, ts.rng);
#endif
}

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  DEVICE device;
  static STATE ts;  // large: its replay buffer and networks are static arrays
  rlt::malloc(device, ts);
  rlt::init(device, ts, 1);
  for (TI s = 0; s < kFill; ++s) rlt::step(device, ts);
  TI n = 0;
  for (; n < 10; ++n) update(device, ts, n);  // warm-up, as `lnt bench` does
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  TI timed = 0;
  while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) update(device, ts, n + timed++);
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
#ifdef LNT_BENCH_TD3
  const char* name = "td3";
#else
  const char* name = "sac";
#endif
  std::printf("{\"algo\": \"%s\", \"batch\": %d, \"hidden\": %d, \"updates_per_second\": %.3f}\n", name, int(kBatch),
              int(LNT_BENCH_HIDDEN), timed / elapsed);
  rlt::free(device, ts);
  return 0;
}
