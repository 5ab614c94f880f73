// Run folder files.
#include "lnt/run/run_folder.hpp"

#include <stdio.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "lnt/core/error.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {

namespace {

// Writes a finite value; nothing (an empty field) for NaN, "not measured".
void put(std::ostream& out, double v) {
  if (std::isfinite(v)) out << v;
}

}  // namespace

const std::vector<ProgressColumn>& progress_columns() {
  using Row = const ProgressRow&;
  using Out = std::ostream&;
  static const std::vector<ProgressColumn> columns{
      {"episode", "1-based index of the forward episode", [](Out o, Row r) { o << r.record.episode; }},
      {"env_steps", "env steps so far, both phases (cumulative)", [](Out o, Row r) { o << r.counters.env_steps; }},
      {"forward_steps", "steps of this forward episode", [](Out o, Row r) { o << r.record.forward_steps; }},
      {"reset_steps", "steps of the reset phase after it (0 if none)", [](Out o, Row r) { o << r.record.reset_steps; }},
      {"episode_return", "sum of the forward reward over this forward episode",
       [](Out o, Row r) { o << r.record.forward_return; }},
      {"early_abort", "1 if this episode ended by an early abort",
       [](Out o, Row r) { o << int(r.record.early_abort); }},
      {"reset_succeeded", "1 if the reset phase after it reached the reset set",
       [](Out o, Row r) { o << int(r.record.reset_succeeded); }},
      {"hard_reset", "1 if a hard reset followed this episode", [](Out o, Row r) { o << int(r.record.hard_reset); }},
      {"early_aborts", "early aborts so far (cumulative)", [](Out o, Row r) { o << r.counters.early_aborts; }},
      {"reset_attempts", "reset phases so far (cumulative)", [](Out o, Row r) { o << r.counters.reset_attempts; }},
      {"reset_successes", "reset phases that reached the reset set (cumulative)",
       [](Out o, Row r) { o << r.counters.reset_successes; }},
      {"hard_resets", "hard resets so far (cumulative)", [](Out o, Row r) { o << r.counters.hard_resets; }},
      {"irreversible_visits", "entries into an irreversible state so far (cumulative)",
       [](Out o, Row r) { o << r.counters.irreversible_visits; }},
      {"simulation_failures", "steps the simulator could not take so far, each answered by a hard reset (cumulative)",
       [](Out o, Row r) { o << r.counters.simulation_failures; }},
      {"lifetime_reward_per_step", "mean forward reward over every env step so far (continuing evaluation)",
       [](Out o, Row r) {
         const auto& c = r.counters;
         o << (c.env_steps ? c.lifetime_forward_reward / static_cast<double>(c.env_steps) : 0.0);
       }},
      {"eval_return", "mean return of the deployed forward policy, if evaluated after this episode",
       [](Out o, Row r) {
         if (r.eval) o << r.eval->mean_return;
       }},
      {"eval_success", "fraction of deployed episodes reaching task success, if evaluated",
       [](Out o, Row r) {
         if (r.eval) o << r.eval->success_rate;
       }},
      {"forward_loss", "mean forward critic loss over the forward phase's updates",
       [](Out o, Row r) { put(o, r.record.forward_loss); }},
      {"reset_loss", "mean reset critic loss over the reset phase's updates",
       [](Out o, Row r) { put(o, r.record.reset_loss); }},
      {"aborts_by_failure_critic", "early aborts the failure critic voted for so far (cumulative)",
       [](Out o, Row r) { o << r.counters.aborts_by_failure_critic; }},
      {"abort_to_fall_steps", "after an early abort: reset steps to the first fall of its reset phase (empty: none)",
       [](Out o, Row r) {
         if (r.record.abort_to_fall_steps >= 0) o << r.record.abort_to_fall_steps;
       }},
      {"wall_seconds", "seconds since the run started", [](Out o, Row r) { o << r.wall_seconds; }},
  };
  return columns;
}

void prepare_run_folder(const std::filesystem::path& folder, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(RunFolder(folder).progress(), ec) || fs::exists(RunFolder(folder).summary(), ec)) {
    if (!overwrite)
      throw UserError("run folder '" + folder.string() +
                      "' already holds a run; choose another run.name or output_dir, or pass --overwrite");
    fs::remove(RunFolder(folder).progress(), ec);
    fs::remove(RunFolder(folder).phases(), ec);
    fs::remove(RunFolder(folder).summary(), ec);
    fs::remove_all(RunFolder(folder).plots(), ec);
    const RunFolder run(folder);
    for (const fs::path& dir :
         {run.checkpoints(), run.previous_checkpoints(), run.staging_checkpoints(), run.damaged_checkpoints()})
      fs::remove_all(dir, ec);
  }
  fs::create_directories(folder, ec);
  if (ec) throw UserError("cannot create run folder '" + folder.string() + "': " + ec.message());
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot write '" + path.string() + "': " + std::strerror(errno));
    out << content;
    if (!out.flush()) {
      const int error = errno;
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw IoError("cannot write '" + path.string() + "': " + std::strerror(error));
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw IoError("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + std::strerror(errno));
}

ProgressCsv::ProgressCsv(const std::filesystem::path& path, bool append) : path_(path) {
  const auto& cols = progress_columns();
  std::string header;
  if (append && std::filesystem::exists(path)) {
    std::ifstream in(path);
    std::getline(in, header);
  }
  if (header.empty()) {
    for (size_t i = 0; i < cols.size(); ++i) columns_.push_back(i);
  } else {  // the file's own columns, in its order
    std::istringstream names(header);
    for (std::string name; std::getline(names, name, ',');) {
      size_t i = 0;
      while (i < cols.size() && name != cols[i].name) ++i;
      if (i == cols.size())
        throw UserError("'" + path.string() + "' has a column this lnt does not write: '" + name + "'");
      columns_.push_back(i);
    }
  }
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw IoError("cannot write '" + path.string() + "': " + std::strerror(errno));
  if (header.empty()) {
    for (size_t i = 0; i < cols.size(); ++i) out_ << (i ? "," : "") << cols[i].name;
    out_ << '\n';
    flush();
  }
}

void ProgressCsv::flush() {
  errno = 0;
  if (!out_.flush()) throw IoError("cannot write '" + path_.string() + "': " + std::strerror(errno ? errno : EIO));
}

void ProgressCsv::write(const EpisodeRecord& record, const TrainerCounters& counters,
                        const std::optional<EvalResult>& eval, double wall_seconds) {
  const ProgressRow row{record, counters, eval, wall_seconds};
  const auto& columns = progress_columns();
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) out_ << ',';
    columns[columns_[i]].write(out_, row);
  }
  out_ << '\n';
  flush();
}

}  // namespace lnt
