// Results kept as data: every results/NAME folder rebuilds its own table with `lnt sweep
// --collect`, and every table the docs quote from one equals it, so a stale figure fails.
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

// Each docs block `<!-- results/NAME/table.txt -->` followed by a ``` fence: NAME and the fence's text.
std::vector<std::pair<std::string, std::string>> quoted_tables(const fs::path& doc) {
  const std::string text = read_file(doc);
  std::vector<std::pair<std::string, std::string>> quotes;
  const std::string open = "<!-- results/", close = "/table.txt -->";
  for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const size_t name_end = text.find(close, at);
    if (name_end == std::string::npos) break;
    const std::string name = text.substr(at + open.size(), name_end - at - open.size());
    const size_t fence = text.find("```\n", name_end);
    const size_t fence_end = fence == std::string::npos ? fence : text.find("```", fence + 4);
    if (fence_end == std::string::npos) break;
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
    const Output collect = lnt("sweep --collect " + copy.string());
    ASSERT_EQ(collect.code, 0) << folder << "\n" << collect.text;
    EXPECT_EQ(read_file(copy / "table.txt"), read_file(folder / "table.txt"))
        << folder << "/table.txt is not what `lnt sweep --collect` makes of its runs";
    for (const auto& entry : fs::recursive_directory_iterator(folder))
      EXPECT_NE(entry.path().filename(), "checkpoints") << entry.path() << ": results keep no checkpoints";
  }
  fs::remove_all(dir);
}

TEST(Results, TheDocsQuoteEachResultsTableAsItIs) {
  std::vector<std::string> quoted;
  for (const char* doc : {"docs/results.md", "README.md"})
    for (const auto& [name, text] : quoted_tables(fs::path(LNT_SOURCE_DIR) / doc)) {
      quoted.push_back(name);
      ASSERT_TRUE(fs::exists(kResults / name / "table.txt")) << doc << " quotes results/" << name;
      EXPECT_EQ(text, cell_lines(read_file(kResults / name / "table.txt")))
          << doc << ": the table quoted from results/" << name << " is not its table.txt";
    }
  for (const fs::path& folder : result_folders())
    EXPECT_NE(std::find(quoted.begin(), quoted.end(), folder.filename().string()), quoted.end())
        << "docs/results.md does not quote results/" << folder.filename().string() << "/table.txt";
}

}  // namespace
}  // namespace lnt
