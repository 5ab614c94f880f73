// The run folder: config.toml (resolved), progress.csv (one row per forward
// episode, schema below), summary.json, checkpoints/, plots/.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "lnt/trainer/evaluation.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

// What one row of progress.csv is written from: a forward episode.
struct ProgressRow {
  const EpisodeRecord& record;
  const TrainerCounters& counters;
  const std::optional<EvalResult>& eval;  // Set when a deployed evaluation followed the episode.
  double wall_seconds;
};

// One documented column of progress.csv: its name, its doc and how its value is written.
struct ProgressColumn {
  const char* name;
  const char* doc;
  void (*write)(std::ostream& out, const ProgressRow& row);  // Writes nothing for "not measured".
};

// The progress.csv schema, in column order.
const std::vector<ProgressColumn>& progress_columns();

// Create (or, with `overwrite`, reuse) a run folder. Refuses to touch a
// folder that already holds a run unless asked, so nothing written is lost.
void prepare_run_folder(const std::filesystem::path& folder, bool overwrite);

// Write a whole file at once: to a temporary name, then renamed into place.
// Throws IoError naming the file when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Appends one flushed row per forward episode to progress.csv; throws
// IoError naming the file when a row cannot be written.
class ProgressCsv {
 public:
  // Opens `path`; writes the header unless appending to an existing file.
  // Appending to a file an older lnt began goes on with the columns of its
  // header, in its order; a column this lnt does not know is refused
  // (UserError).
  ProgressCsv(const std::filesystem::path& path, bool append);

  void write(const EpisodeRecord& record, const TrainerCounters& counters, const std::optional<EvalResult>& eval,
             double wall_seconds);

 private:
  void flush();

  std::filesystem::path path_;
  std::ofstream out_;
  std::vector<size_t> columns_;  // The file's columns, as indices into progress_columns().
};

}  // namespace lnt
