// A plugin's run folder in a program linked with lnt (this test program is one): the lnt binary trains
// on an environment the plugin registers; this process loads the plugin, whose calls into lnt resolve to
// the program's own copy of lnt, then the folder's policy and abort test, and acts with them.
#include <gtest/gtest.h>

#include <filesystem>

#include "lnt/core/plugins.hpp"
#include "lnt/deploy/abort_monitor.hpp"
#include "lnt/deploy/policy.hpp"
#include "lnt/envs/registry.hpp"
#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary

TEST(Plugins, APluginsRunFolderLoadsInAProgramLinkedWithLnt) {
  const fs::path dir = temp_dir("plugin_run");
  const Output trained = lnt("--plugin '" LNT_GRID_PLUGIN "' train " LNT_SOURCE_DIR
                             "/configs/gridworld4x4-lnt.toml env.name=plugin-gridworld run.total_steps=600 "
                             "--no-plots --no-progress run.name=grid run.output_dir=" +
                             dir.string());
  ASSERT_EQ(trained.code, 0) << trained.text;
  EXPECT_EQ(EnvRegistry::global().find("plugin-gridworld"), nullptr);
  load_plugin(LNT_GRID_PLUGIN);  // registered first, as docs/deploy.md says
  ASSERT_NE(EnvRegistry::global().find("plugin-gridworld"), nullptr);
  Policy policy = Policy::load((dir / "grid").string());
  AbortMonitor monitor = AbortMonitor::load((dir / "grid").string());
  std::vector<float> obs(16, 0.0f);
  obs[0] = 1.0f;  // the start
  Action action = Action::for_space(Space::discrete(4));
  policy.act(obs, action);
  EXPECT_GE(action.index, 0);
  EXPECT_LT(action.index, 4);
  EXPECT_EQ(monitor.q_values(obs, action).size(), 3u);  // the config's reset ensemble
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
