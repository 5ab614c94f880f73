// KeepBestExport: the export of a run's best policy so far, replaced whole
// (written beside, then renamed over the old one) at each better evaluation.
#include "lnt/deploy/keep_best_export.hpp"

#include <system_error>

#include "lnt/core/error.hpp"
#include "lnt/run/run_folder.hpp"

namespace lnt {

namespace fs = std::filesystem;

KeepBestExport::KeepBestExport(fs::path out, ExportOptions options) : out_(std::move(out)), options_(options) {}

bool KeepBestExport::on_evaluation(RunContext& run, const EvalResult& result) {
  if (!best_return_ || result.mean_return > *best_return_) {
    best_return_ = result.mean_return;
    best_success_ = result.success_rate;
    best_env_steps_ = run.counters().env_steps;
    pending_ = true;
    run.request_checkpoint();  // the policy just evaluated, saved at the end of this episode's calls
  }
  return true;
}

void KeepBestExport::on_checkpoint(RunContext& run) {
  if (!pending_) return;
  pending_ = false;
  const fs::path staging = out_.string() + ".tmp";
  std::error_code ec;
  fs::remove_all(staging, ec);
  export_run(run.folder(), staging, options_);
  write_file_atomically(
      best_file(staging),
      nlohmann::json{{"mean_return", *best_return_}, {"success_rate", best_success_}, {"env_steps", best_env_steps_}}
              .dump(1) +
          "\n");
  fs::remove_all(out_, ec);
  fs::rename(staging, out_, ec);
  if (ec) throw IoError("cannot rename '" + staging.string() + "' to '" + out_.string() + "': " + ec.message());
}

nlohmann::json KeepBestExport::state() const {
  if (!best_return_) return nullptr;
  return {{"best_return", *best_return_}, {"best_success", best_success_}, {"best_env_steps", best_env_steps_}};
}

void KeepBestExport::load_state(const nlohmann::json& state) {
  if (!state.is_object()) return;
  best_return_ = state.at("best_return").get<double>();
  best_success_ = state.value("best_success", 0.0);
  best_env_steps_ = state.value("best_env_steps", int64_t{-1});
}

}  // namespace lnt
