// How an environment is drawn: a View turns its current state into RGB
// frames. An environment that can be drawn says how in its EnvSpec::view;
// `lnt render` asks for nothing else.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lnt {

// What a frame shows besides the state.
struct Caption {
  std::string title;     // The task's name.
  std::string phase;     // "start", "forward" or "reset".
  std::string subtitle;  // Step and reward.
};

class View {
 public:
  virtual ~View() = default;
  // The current state: width * height * 3 bytes, top row first, valid until the next call.
  virtual const std::vector<uint8_t>& draw(const Caption& caption) = 0;
  // Simulated seconds per environment step: a video's frame period.
  virtual double seconds_per_step() const = 0;
};

}  // namespace lnt
