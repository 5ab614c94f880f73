// A run's callback (run/callbacks.hpp) that keeps the export of its best
// policy: after each periodic deployed evaluation whose mean return beats every
// one before, it asks for a checkpoint and exports it (export.hpp) into its
// folder, with best.json saying which evaluation it was.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "lnt/deploy/export.hpp"
#include "lnt/run/callbacks.hpp"

namespace lnt {

class KeepBestExport : public Callback {
 public:
  // `out`: the export folder it keeps (replaced whole at each better evaluation).
  explicit KeepBestExport(std::filesystem::path out, ExportOptions options = {});
  std::string name() const override { return "keep_best_export"; }
  bool on_evaluation(RunContext& run, const EvalResult& result) override;
  void on_checkpoint(RunContext& run) override;
  nlohmann::json state() const override;
  void load_state(const nlohmann::json& state) override;

  // The best mean return so far and the env steps of its evaluation (nullopt before the first).
  std::optional<double> best_return() const { return best_return_; }
  int64_t best_env_steps() const { return best_env_steps_; }
  // best.json in the export folder: {"mean_return", "success_rate", "env_steps"}.
  static std::filesystem::path best_file(const std::filesystem::path& out) { return out / "best.json"; }

 private:
  std::filesystem::path out_;
  ExportOptions options_;
  std::optional<double> best_return_;
  double best_success_ = 0.0;
  int64_t best_env_steps_ = -1;
  bool pending_ = false;  // A better evaluation waits for its checkpoint to be exported.
};

}  // namespace lnt
