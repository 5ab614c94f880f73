// `lnt envs`, `lnt keys` and `lnt check-env`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

TEST(Cli, EnvsListsTheRegistryWithDimensions) {
  const Output out = lnt("envs");
  EXPECT_EQ(out.code, 0);
  EXPECT_NE(out.text.find("gridworld-4x4"), std::string::npos);
  EXPECT_NE(out.text.find("Box(64)"), std::string::npos);
  EXPECT_NE(out.text.find("Discrete(4)"), std::string::npos);
}

// docs/configuration.md is what `lnt keys --markdown` prints: a key added to a
// field list and not to the reference (or the other way round) fails here.
TEST(Cli, TheConfigurationReferenceIsWhatLntKeysPrints) {
  const Output out = lnt("keys --markdown");
  ASSERT_EQ(out.code, 0) << out.text;
  EXPECT_EQ(out.text, read_file(LNT_SOURCE_DIR "/docs/configuration.md"))
      << "docs/configuration.md is stale: regenerate it with "
         "`lnt keys --markdown > docs/configuration.md`";
}

// The text of `doc` between `<!-- COMMAND -->` and `<!-- end of COMMAND -->`, or why there is none.
std::string generated_block(const std::string& doc, const std::string& command) {
  const std::string docs = read_file(std::string(LNT_SOURCE_DIR) + "/" + doc);
  const std::string begin = "<!-- " + command + " -->\n", end = "<!-- end of " + command + " -->";
  const size_t from = docs.find(begin), to = docs.find(end);
  if (from == std::string::npos || to == std::string::npos) return doc + " lacks the markers of " + command;
  return docs.substr(from + begin.size(), to - from - begin.size());
}

// The docs hold the tables `lnt metrics --markdown` and `lnt keys --experiment --markdown` print, between
// their markers, as they are: a metric or an experiment-file key added to the code and not to the docs (or
// the other way round) fails here.
TEST(Cli, TheDocsTablesOfMetricsAndExperimentKeysAreWhatLntPrints) {
  const Output metrics = lnt("metrics --markdown");
  ASSERT_EQ(metrics.code, 0) << metrics.text;
  EXPECT_NE(metrics.text.find("| `hard_resets` | lower | hard resets over the run |"), std::string::npos);
  for (const auto& [doc, command] : {std::pair{"docs/experiments.md", "lnt metrics --markdown"},
                                     std::pair{"docs/experiments.md", "lnt keys --experiment --markdown"},
                                     std::pair{"docs/cluster.md", "lnt keys --experiment slurm --markdown"}}) {
    const Output out = lnt(std::string(command).substr(4));
    ASSERT_EQ(out.code, 0) << command << "\n" << out.text;
    EXPECT_EQ(generated_block(doc, command), out.text)
        << "the table of " << doc << " is stale: paste `" << command << "` between its markers";
  }
  const Output slurm = lnt("keys --experiment slurm --markdown");
  EXPECT_NE(slurm.text.find("| `max_running` | `0` | between 0 and 100000 |"), std::string::npos) << slurm.text;
}

TEST(Cli, KeysListsASectionWithDefaultsRangesAndDocs) {
  const Output lnt_keys = lnt("keys lnt");
  ASSERT_EQ(lnt_keys.code, 0) << lnt_keys.text;
  EXPECT_NE(lnt_keys.text.find("reset_attempts"), std::string::npos) << lnt_keys.text;
  EXPECT_NE(lnt_keys.text.find("between 1 and 1000000"), std::string::npos) << lnt_keys.text;
  EXPECT_NE(lnt_keys.text.find("N: failed reset phases in a row before a hard reset (the public code"),
            std::string::npos);
  EXPECT_EQ(lnt_keys.text.find("[run]"), std::string::npos);
  const Output reset = lnt("keys reset");
  EXPECT_NE(reset.text.find("with algo = \"sac\""), std::string::npos) << reset.text;
  const Output bad = lnt("keys trainer");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.text.find("unknown section 'trainer'"), std::string::npos) << bad.text;
  EXPECT_NE(bad.text.find("run, env, lnt, forward, reset, failure"), std::string::npos) << bad.text;
}

TEST(Cli, CheckEnvSaysWhetherAnEnvironmentConforms) {
  const Output ok = lnt("check-env gridworld-4x4 pendulum --steps 500");
  EXPECT_EQ(ok.code, 0) << ok.text;
  EXPECT_NE(ok.text.find("gridworld-4x4: conforms"), std::string::npos) << ok.text;
  EXPECT_NE(ok.text.find("pendulum: conforms"), std::string::npos) << ok.text;
  const Output unknown = lnt("check-env gridworld-5x5");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.text.find("unknown environment 'gridworld-5x5'"), std::string::npos) << unknown.text;
}

// The baseline table of docs/environments.md is what `lnt baseline --markdown`
// prints, between its two markers: a task added or changed without
// regenerating the table fails here.
TEST(Cli, TheDocsBaselineTableIsWhatLntBaselinePrints) {
  const Output out = lnt("baseline --markdown");
  ASSERT_EQ(out.code, 0) << out.text;
  const std::string docs = read_file(LNT_SOURCE_DIR "/docs/environments.md");
  const std::string begin = "<!-- lnt baseline --markdown -->\n", end = "<!-- end of lnt baseline -->";
  const size_t from = docs.find(begin), to = docs.find(end);
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(docs.substr(from + begin.size(), to - from - begin.size()), out.text + "\n")
      << "docs/environments.md's baseline table is stale: regenerate it with `lnt baseline --markdown`";
}

TEST(Cli, BaselinePrintsIdleAndRandomWithIntervalsAndJson) {
  const fs::path dir = fs::temp_directory_path() / "lnt_baseline_test";
  fs::create_directories(dir);
  const Output out = lnt("baseline cliff-cheetah gridworld-4x4 --episodes 4 --json " + (dir / "b.json").string());
  ASSERT_EQ(out.code, 0) << out.text;
  // standing still on the platform: 1 - tolerance(0; [9, 11], 7) = 0.0147 per step, 500 steps
  EXPECT_NE(out.text.find("cliff-cheetah             500     idle    7.33"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("gridworld-4x4             30      random  -30.000 [-30.000, -30.000]"), std::string::npos)
      << out.text;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "b.json"));
  ASSERT_EQ(j.size(), 4u);
  EXPECT_EQ(j[0]["env"], "cliff-cheetah");
  EXPECT_EQ(j[0]["policy"], "idle");
  EXPECT_EQ(j[0]["episodes"], 4);
  EXPECT_LE(j[0]["mean_return_low"].get<double>(), j[0]["mean_return"].get<double>());
  EXPECT_GE(j[0]["mean_return_high"].get<double>(), j[0]["mean_return"].get<double>());
  const Output unknown = lnt("baseline gridworld-5x5");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.text.find("unknown environment 'gridworld-5x5'"), std::string::npos) << unknown.text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt

namespace lnt {
namespace {

// The README's list of subcommands is the binary's, and help texts say what the commands do.
TEST(Cli, TheReadmeListsEverySubcommandAndHelpTellsTheDefaults) {
  const Output help = lnt("--help");
  ASSERT_EQ(help.code, 0) << help.text;
  const std::string readme = read_file(LNT_SOURCE_DIR "/README.md");
  std::istringstream lines(help.text.substr(help.text.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  int listed = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string name;
    if (!(words >> name)) continue;
    ++listed;
    EXPECT_NE(readme.find("`" + name + "`"), std::string::npos) << "the README does not list `lnt " << name << "`";
  }
  EXPECT_GE(listed, 14);
  // the demo's folder, as the demo uses it
  EXPECT_NE(lnt("demo --help").text.find("(default: runs/demo)"), std::string::npos);
  // plot: --out is needed with several run folders, as the help says
  const Output plot_help = lnt("plot --help");
  EXPECT_NE(plot_help.text.find("(needed with several runs)"), std::string::npos) << plot_help.text;
  const fs::path dir = temp_dir("plot_two");
  for (const char* run : {"a", "b"}) {
    fs::create_directories(dir / run);
    std::ofstream(dir / run / "progress.csv") << "episode\n";
  }
  const Output two = lnt("plot " + (dir / "a").string() + " " + (dir / "b").string());
  EXPECT_EQ(two.code, 2) << two.text;
  EXPECT_NE(two.text.find("several run folders need --out"), std::string::npos) << two.text;
}

}  // namespace
}  // namespace lnt
