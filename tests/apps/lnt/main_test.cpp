// The command line as a whole: every malformed config and every usage error
// exits 2 with one message naming the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

TEST(Cli, EveryMalformedFixtureExitsTwoWithItsMessage) {
  const fs::path cwd = temp_dir("fixtures");  // where a run would land if a fixture were accepted
  for (const auto& entry : fs::directory_iterator(fs::path(LNT_SOURCE_DIR) / "tests/fixtures/bad_configs")) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string expect = first.substr(std::string("# expect: ").size());
    const Output out = lnt("train '" + entry.path().string() + "'", cwd);
    EXPECT_EQ(out.code, 2) << entry.path() << "\n" << out.text;
    EXPECT_NE(out.text.find("error: "), std::string::npos) << out.text;
    EXPECT_NE(out.text.find(expect), std::string::npos) << entry.path() << "\n" << out.text;
    EXPECT_EQ(out.text.find("terminate called"), std::string::npos) << out.text;
  }
  EXPECT_TRUE(fs::is_empty(cwd)) << "a malformed config started a run";
  fs::remove_all(cwd);
}

TEST(Cli, AnUnknownCommandIsNamedWithTheNearestOne) {
  const Output typo = lnt("trian configs/gridworld4x4-lnt.toml");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.text.find("error: unknown command 'trian'; did you mean 'train'?"), std::string::npos) << typo.text;
  const Output far = lnt("foo");
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.text.find("error: unknown command 'foo'\ncommands: train, eval,"), std::string::npos) << far.text;
  const Output version = lnt("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.text.rfind("lnt ", 0), 0u) << version.text;
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(lnt("").code, 2);
  EXPECT_EQ(lnt("fly").code, 2);
  EXPECT_EQ(lnt("train").code, 2);
  const Output missing = lnt("train /nonexistent/config.toml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.text.find("'/nonexistent/config.toml' does not exist"), std::string::npos);
  const Output bad_override = lnt("train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml lnt.safety=2");
  EXPECT_EQ(bad_override.code, 2);
  EXPECT_NE(bad_override.text.find("lnt.safety = 2 is out of range"), std::string::npos);
  const Output huge = lnt("train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml forward.buffer_size=4294967296");
  EXPECT_EQ(huge.code, 2);
  EXPECT_NE(huge.text.find("forward.buffer_size = 4294967296 needs"), std::string::npos) << huge.text;
  const Output ddqn_on_box = lnt("train " LNT_SOURCE_DIR "/configs/pendulum-sac.toml forward.algo=ddqn");
  EXPECT_EQ(ddqn_on_box.code, 2);
  EXPECT_NE(ddqn_on_box.text.find("forward.algo = \"ddqn\" needs a discrete action space"), std::string::npos)
      << ddqn_on_box.text;
  const Output sac_on_grid = lnt("train " LNT_SOURCE_DIR "/configs/pendulum-sac.toml env.name=gridworld-4x4");
  EXPECT_EQ(sac_on_grid.code, 2);
  EXPECT_NE(sac_on_grid.text.find("needs a box action space"), std::string::npos) << sac_on_grid.text;
  EXPECT_EQ(lnt("plot /nonexistent-run").code, 2);
  EXPECT_EQ(lnt("eval /nonexistent-run").code, 2);
  EXPECT_EQ(lnt("--help").code, 0);
}

}  // namespace
}  // namespace lnt
