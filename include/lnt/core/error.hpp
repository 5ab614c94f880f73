// Error types: a user mistake (bad config, unknown name, missing file) is a
// lnt::UserError with one message naming the problem; the CLI turns it into exit 2.
// A diverging learner is a NumericalError, a failing environment an
// EnvironmentError: the run stops, its files kept.
// A file that cannot be written (a full disk) is an IoError naming the file:
// the run stops, its last complete checkpoint and the rows before it kept.
#pragma once

#include <stdexcept>
#include <string>

namespace lnt {

// A mistake in what the user gave us: the message names the key, value or file.
class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A config value that is malformed, unknown or out of range.
class ConfigError : public UserError {
 public:
  using UserError::UserError;
};

// A loss or value that stopped being finite; the message names the agent and update.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An environment that failed a step: it threw, or returned a value that is not
// finite (under run.non_finite = "stop"). The message names the environment's
// field and index, or its own exception's; the trainer adds the env step and phase.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run's callback (run/callbacks.hpp) that threw: the message names the callback, the call and the
// env step; its own exception is nested in it.
class CallbackError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller ended a run in the middle of an episode (a safety wrapper closed between two steps): the run
// stops there, status "stopped", without an evaluation or a checkpoint of a state inside an episode; the last
// checkpoint is kept.
class RunAbandoned : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file that could not be written or renamed; the message names it and says why.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lnt
