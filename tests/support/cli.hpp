// Helpers of the tests that run the lnt binary: run it (or a shell command), make a scratch
// folder, read a run folder's progress.csv, and the resume and signal checks
// several commands share.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/files.hpp"

namespace lnt::testing {

namespace fs = std::filesystem;

struct Output {
  int code;
  std::string text;
};

// Run a shell command, capturing stdout and stderr.
inline Output shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string text;
  std::array<char, 4096> buffer{};
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) text.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// Run the lnt binary with arguments (shell syntax), capturing stdout and stderr.
inline Output lnt(const std::string& args, const std::filesystem::path& cwd = {}) {
  std::string command = std::string(LNT_BINARY) + " " + args;
  if (!cwd.empty()) command = "cd '" + cwd.string() + "' && " + command;
  return shell(command);
}

inline std::vector<std::string> csv_header(const fs::path& file) {
  std::ifstream in(file);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> out;
  std::stringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

inline int64_t csv_rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  int64_t n = -1;
  while (std::getline(in, line)) ++n;
  return n;
}

// The rows of progress.csv without the wall-clock column.
inline std::vector<std::string> rows_without_time(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

// Train `common` straight to `total` steps and, as "stopped", to `half`, then
// resume "stopped" to `total`; expect the same rows and counters. Returns the
// two summaries (straight, resumed).
inline std::pair<nlohmann::json, nlohmann::json> expect_resume_equals_straight(const fs::path& dir,
                                                                               const std::string& common, int total,
                                                                               int half) {
  const std::string budget = " run.total_steps=" + std::to_string(total);
  EXPECT_EQ(lnt(common + " run.name=straight" + budget).code, 0);
  EXPECT_EQ(lnt(common + " run.name=stopped run.total_steps=" + std::to_string(half)).code, 0);
  const Output resumed = lnt("train --resume " + (dir / "stopped").string() + budget + " --no-plots");
  EXPECT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_EQ(rows_without_time(dir / "stopped" / "progress.csv"), rows_without_time(dir / "straight" / "progress.csv"));
  std::ifstream a(dir / "straight" / "summary.json"), b(dir / "stopped" / "summary.json");
  const nlohmann::json sa = nlohmann::json::parse(a), sb = nlohmann::json::parse(b);
  EXPECT_EQ(sa["counters"], sb["counters"]);
  return {sa, sb};
}

// Run lnt in the background, SIGTERM it once `started` exists (waiting at
// most 30 s), and append its exit code as "exit=N".
inline Output lnt_stopped_by_sigterm(const std::string& args, const fs::path& started) {
  return lnt(args + " & pid=$!; for i in $(seq 300); do [ -s " + started.string() +
             " ] && break; sleep 0.1; done; sleep 0.5; kill -TERM $pid; wait $pid; echo exit=$?");
}

}  // namespace lnt::testing
