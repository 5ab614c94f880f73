// Run folder files.
#include "lnt/experiment/run_folder.hpp"

#include <cmath>

#include "lnt/core/error.hpp"

namespace lnt {

const std::vector<ProgressColumn>& progress_columns() {
  static const std::vector<ProgressColumn> columns{
      {"episode", "1-based index of the forward episode"},
      {"env_steps", "env steps so far, both phases (cumulative)"},
      {"forward_steps", "steps of this forward episode"},
      {"reset_steps", "steps of the reset phase after it (0 if none)"},
      {"episode_return", "sum of the forward reward over this forward episode"},
      {"early_abort", "1 if this episode ended by an early abort"},
      {"reset_succeeded", "1 if the reset phase after it reached the reset set"},
      {"hard_reset", "1 if a hard reset followed this episode"},
      {"early_aborts", "early aborts so far (cumulative)"},
      {"reset_attempts", "reset phases so far (cumulative)"},
      {"reset_successes", "reset phases that reached the reset set (cumulative)"},
      {"hard_resets", "hard resets so far (cumulative)"},
      {"irreversible_visits", "entries into an irreversible state so far (cumulative)"},
      {"simulation_failures", "steps the simulator could not take so far, each answered by a hard reset (cumulative)"},
      {"lifetime_reward_per_step", "mean forward reward over every env step so far (continuing evaluation)"},
      {"eval_return", "mean return of the deployed forward policy, if evaluated after this episode"},
      {"eval_success", "fraction of deployed episodes reaching task success, if evaluated"},
      {"forward_loss", "mean forward critic loss over the forward phase's updates"},
      {"reset_loss", "mean reset critic loss over the reset phase's updates"},
      {"wall_seconds", "seconds since the run started"},
  };
  return columns;
}

void prepare_run_folder(const std::filesystem::path& folder, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(folder / "progress.csv", ec) || fs::exists(folder / "summary.json", ec)) {
    if (!overwrite)
      throw UserError("run folder '" + folder.string() +
                      "' already holds a run; choose another run.name or output_dir, or pass --overwrite");
    fs::remove(folder / "progress.csv", ec);
    fs::remove(folder / "summary.json", ec);
    fs::remove_all(folder / "plots", ec);
    fs::remove_all(folder / "checkpoints", ec);
  }
  fs::create_directories(folder / "checkpoints", ec);
  if (ec) throw UserError("cannot create run folder '" + folder.string() + "': " + ec.message());
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw UserError("cannot write '" + tmp.string() + "'");
    out << content;
    if (!out.flush()) throw UserError("cannot write '" + tmp.string() + "'");
  }
  std::filesystem::rename(tmp, path);
}

ProgressCsv::ProgressCsv(const std::filesystem::path& path, bool append) {
  const bool had_rows = append && std::filesystem::exists(path);
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw UserError("cannot write '" + path.string() + "'");
  if (!had_rows) {
    const auto& cols = progress_columns();
    for (size_t i = 0; i < cols.size(); ++i) out_ << (i ? "," : "") << cols[i].name;
    out_ << '\n';
    out_.flush();
  }
}

namespace {
void put(std::ofstream& out, double v) {
  if (std::isfinite(v)) out << v;  // empty field for "not measured"
}
}  // namespace

void ProgressCsv::write(const EpisodeRecord& r, const TrainerCounters& c, const std::optional<EvalResult>& eval,
                        double wall_seconds) {
  out_ << r.episode << ',' << c.env_steps << ',' << r.forward_steps << ',' << r.reset_steps << ','
       << r.forward_return << ',' << int(r.early_abort) << ',' << int(r.reset_succeeded) << ','
       << int(r.hard_reset) << ',' << c.early_aborts << ',' << c.reset_attempts << ',' << c.reset_successes << ','
       << c.hard_resets << ',' << c.irreversible_visits << ',' << c.simulation_failures << ','
       << (c.env_steps ? c.lifetime_forward_reward / static_cast<double>(c.env_steps) : 0.0) << ',';
  if (eval) out_ << eval->mean_return;
  out_ << ',';
  if (eval) out_ << eval->success_rate;
  out_ << ',';
  put(out_, r.forward_loss);
  out_ << ',';
  put(out_, r.reset_loss);
  out_ << ',' << wall_seconds << '\n';
  out_.flush();
}

}  // namespace lnt
