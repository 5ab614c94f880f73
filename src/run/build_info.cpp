// The build's facts, from the source cmake/build_info.cmake generates at every build.
#include "lnt/run/build_info.hpp"

namespace lnt::build {
extern const char* const commit;
extern const char* const build_type;
extern const char* const compiler;
}  // namespace lnt::build

namespace lnt {

nlohmann::json build_info() {
  return {{"commit", build::commit}, {"build_type", build::build_type}, {"compiler", build::compiler}};
}

}  // namespace lnt
