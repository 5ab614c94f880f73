// A program built against the installed lnt package (find_package(lnt)) gets
// LNT_PACKAGE_SHARE_DIR, the package's share/lnt folder where it is now, from
// lntConfig.cmake; this header registers it once, so that the plot script is
// found however the package was installed or moved. Included by lnt/lnt.hpp
// and lnt/cli.hpp; without the definition (lnt's own build) it does nothing.
#pragma once

#include "lnt/run/run.hpp"

#ifdef LNT_PACKAGE_SHARE_DIR
namespace lnt::detail {
inline const bool package_share_dir_registered = (set_package_share_dir(LNT_PACKAGE_SHARE_DIR), true);
}  // namespace lnt::detail
#endif
