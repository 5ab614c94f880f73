// Results kept as data: every results/NAME folder rebuilds its own table and headline with `lnt
// sweep --collect`, and every table the docs quote from one equals it, so a stale figure fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, scratch folders

const fs::path kResults = fs::path(LNT_SOURCE_DIR) / "results";

// The results folders that hold a sweep.
std::vector<fs::path> result_folders() {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(kResults))
    if (fs::exists(entry.path() / "sweep-plan.json")) folders.push_back(entry.path());
  return folders;
}

// The first part of a sweep's table: the line per cell, up to the first blank line.
std::string cell_lines(const std::string& table) {
  const size_t end = table.find("\n\n");
  return end == std::string::npos ? table : table.substr(0, end + 1);
}

// Each docs quote of results/NAME/FILE: NAME and the quoted text. A quote is the marker
// `<!-- results/NAME/FILE -->` then either the text up to `<!-- end of results/NAME/FILE -->`
// (headline.md, a markdown table) or the next ``` fence (table.txt).
std::vector<std::pair<std::string, std::string>> quotes_of(const fs::path& doc, const std::string& file) {
  const std::string text = read_file(doc);
  std::vector<std::pair<std::string, std::string>> quotes;
  const std::string open = "<!-- results/", close = "/" + file + " -->";
  for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const size_t name_end = text.find(close, at);
    if (name_end == std::string::npos) break;
    if (text.find('\n', at) < name_end) continue;  // a quote of another file
    const std::string name = text.substr(at + open.size(), name_end - at - open.size());
    const size_t start = name_end + close.size();
    const size_t end = text.find("<!-- end of results/" + name + "/" + file + " -->", start);
    if (end != std::string::npos && end < text.find(open, start)) {
      quotes.emplace_back(name, text.substr(start + 1, end - start - 1));  // after the marker's line end
      continue;
    }
    const size_t fence = text.find("```\n", start);
    const size_t fence_end = fence == std::string::npos ? fence : text.find("```", fence + 4);
    if (fence_end == std::string::npos) {
      quotes.emplace_back(name, "(neither an end marker nor a ``` fence)");
      break;
    }
    quotes.emplace_back(name, text.substr(fence + 4, fence_end - fence - 4));
  }
  return quotes;
}

TEST(Results, EveryResultsFolderRebuildsItsTable) {
  const std::vector<fs::path> folders = result_folders();
  ASSERT_FALSE(folders.empty()) << "no results/NAME/sweep-plan.json";
  const fs::path dir = temp_dir("results");
  for (const fs::path& folder : folders) {
    const fs::path copy = dir / folder.filename();
    fs::copy(folder, copy, fs::copy_options::recursive);
    fs::remove(copy / "table.txt");
    fs::remove(copy / "headline.md");
    const Output collect = lnt("sweep --collect " + copy.string());
    ASSERT_EQ(collect.code, 0) << folder << "\n" << collect.text;
    for (const char* file : {"table.txt", "headline.md"}) {
      EXPECT_EQ(fs::exists(copy / file), fs::exists(folder / file)) << folder << ": " << file;
      if (fs::exists(folder / file))
        EXPECT_EQ(read_file(copy / file), read_file(folder / file))
            << folder << "/" << file << " is not what `lnt sweep --collect` makes of its runs";
    }
    for (const auto& entry : fs::recursive_directory_iterator(folder))
      EXPECT_NE(entry.path().filename(), "checkpoints") << entry.path() << ": results keep no checkpoints";
  }
  fs::remove_all(dir);
}

TEST(Results, ADamagedSummaryKeepsTheTableOfEveryRun) {
  const fs::path dir = temp_dir("damaged");
  const fs::path copy = dir / "pendulum";
  fs::copy(kResults / "pendulum", copy, fs::copy_options::recursive);
  const std::string summary = read_file(copy / "pendulum-sac-seed1" / "summary.json");
  std::ofstream(copy / "pendulum-sac-seed1" / "summary.json") << summary.substr(0, summary.size() / 2);  // cut short
  const Output status = lnt("sweep --status " + copy.string());
  EXPECT_EQ(status.code, 0) << status.text;
  EXPECT_NE(status.text.find("6 runs: 5 finished, 1 damaged"), std::string::npos) << status.text;
  const Output collect = lnt("sweep --collect " + copy.string());
  EXPECT_EQ(collect.code, 1) << collect.text;
  EXPECT_NE(collect.text.find("pendulum-sac-seed1 (damaged)"), std::string::npos) << collect.text;
  EXPECT_NE(collect.text.find("are kept as they are"), std::string::npos) << collect.text;
  EXPECT_EQ(read_file(copy / "table.txt"), read_file(kResults / "pendulum" / "table.txt"));
  // the table of the five readable runs is beside it, and says so
  EXPECT_NE(collect.text.find("the table of the finished runs is in " + (copy / "partial").string()), std::string::npos)
      << collect.text;
  EXPECT_NE(read_file(copy / "partial" / "table.txt").find("pendulum-sac                  2 "), std::string::npos)
      << read_file(copy / "partial" / "table.txt");
  EXPECT_TRUE(fs::exists(copy / "partial" / "experiment.json"));
  // a table of some runs is rebuilt as more finish: here, one of the five readable ones
  fs::remove(copy / "experiment.json");
  const Output partial = lnt("sweep --collect " + copy.string());
  EXPECT_EQ(partial.code, 1) << partial.text;
  EXPECT_NE(read_file(copy / "table.txt"), read_file(kResults / "pendulum" / "table.txt"));
  EXPECT_NE(read_file(copy / "table.txt").find("pendulum-sac                  2 "), std::string::npos)
      << read_file(copy / "table.txt");
  fs::remove_all(dir);
}

TEST(Results, TheDocsQuoteEachResultsTableAsItIs) {
  std::vector<std::string> quoted;
  for (const char* doc : {"docs/results.md", "README.md"})
    for (const auto& [name, text] : quotes_of(fs::path(LNT_SOURCE_DIR) / doc, "table.txt")) {
      quoted.push_back(name);
      ASSERT_TRUE(fs::exists(kResults / name / "table.txt")) << doc << " quotes results/" << name;
      EXPECT_EQ(text, cell_lines(read_file(kResults / name / "table.txt")))
          << doc << ": the table quoted from results/" << name << " is not its table.txt";
    }
  for (const char* doc : {"docs/results.md", "README.md"})
    for (const auto& [name, text] : quotes_of(fs::path(LNT_SOURCE_DIR) / doc, "headline.md")) {
      ASSERT_TRUE(fs::exists(kResults / name / "headline.md")) << doc << " quotes results/" << name << "/headline.md";
      EXPECT_EQ(text, cell_lines(read_file(kResults / name / "headline.md")))
          << doc << ": the table quoted from results/" << name << " is not its headline.md";
    }
  for (const fs::path& folder : result_folders())
    EXPECT_NE(std::find(quoted.begin(), quoted.end(), folder.filename().string()), quoted.end())
        << "docs/results.md does not quote results/" << folder.filename().string() << "/table.txt";
}

}  // namespace
}  // namespace lnt
