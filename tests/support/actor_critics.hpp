// Small actor-critic settings for the tests: 16-16 networks, batches of 8, a
// 500-transition buffer, learning after 20, K critics.
#pragma once

#include <cstdint>
#include <string>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/agents/ddpg.hpp"
#include "lnt/agents/sac.hpp"
#include "lnt/agents/td3.hpp"

namespace lnt::testing {

// The shared settings of whichever actor-critic `c` holds.
inline ActorCriticConfig& base_of(AgentConfig& c) {
  if (c.algo == "sac") return c.settings_as<SacConfig>().base;
  if (c.algo == "td3") return c.settings_as<Td3Config>().base;
  return c.settings_as<DdpgConfig>().base;
}

inline AgentConfig small_actor_critic(const std::string& algo, int64_t k) {
  AgentConfig c = AgentConfig::of(algo, AgentRole::forward);
  ActorCriticConfig& b = base_of(c);
  b.hidden = {16, 16};
  b.replay.batch_size = 8;
  b.replay.buffer_size = 500;
  b.replay.learning_starts = 20;
  b.replay.ensemble_size = k;
  return c;
}

}  // namespace lnt::testing
