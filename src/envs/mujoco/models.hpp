// The MJCF text of every bundled model, compiled into the library from the
// .xml file next to each task's code (see lnt_embed_model in CMakeLists.txt).
#pragma once

namespace lnt::models {

extern const char* const cliff_cheetah;
extern const char* const cliff_walker;
extern const char* const pusher;
extern const char* const peg_insertion;
extern const char* const ball_in_cup;

}  // namespace lnt::models
