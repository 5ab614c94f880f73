// The subcommands `lnt sweep` and `lnt demo` on the command line: their
// options (the --slurm-* ones made from SlurmOptions' field list), bound to
// SweepOptions, and what they run (sweep.cpp).
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/fields.hpp"
#include "subcommand.hpp"

namespace lnt::cli {

namespace {

// Command-line options made from a field list, each bound to its field:
// `--<prefix><key, with - for _>`, with the field's range and doc.
class FieldFlags : public FieldVisitor {
 public:
  FieldFlags(CLI::App* cmd, std::string prefix, std::string help)
      : cmd_(cmd), prefix_(std::move(prefix)), help_(std::move(help)) {}

  void integer(const char* key, int64_t& v, IntRange r, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc)->check(CLI::Range(r.min, r.max)));
  }
  void number(const char* key, double& v, RealRange, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc));
  }
  void optional_number(const char* key, double& v, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc));
  }
  void boolean(const char* key, bool& v, const char* doc) override { add(cmd_->add_flag(flag(key), v, help_ + doc)); }
  void string(const char* key, std::string& v, bool, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc));
  }
  void integer_list(const char* key, std::vector<int64_t>& v, IntRange, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc + " (repeat)")->allow_extra_args(false));
  }
  void string_list(const char* key, std::vector<std::string>& v, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc + " (repeat)")->allow_extra_args(false));
  }
  void choice_index(const char* key, size_t& index, const std::vector<std::string>& names, const char* doc) override {
    add(cmd_->add_option_function<std::string>(
                flag(key),
                [&index, names](const std::string& name) {
                  index = static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
                },
                help_ + doc)
            ->check(CLI::IsMember(names)));
  }
  void require(bool, const char*, const std::string&) override {}

  // Whether any of the options was given.
  bool any() const {
    return std::any_of(options_.begin(), options_.end(), [](const CLI::Option* o) { return o->count() > 0; });
  }

 private:
  std::string flag(const char* key) const {
    std::string name = prefix_ + key;
    std::replace(name.begin(), name.end(), '_', '-');
    return name;
  }
  void add(CLI::Option* option) { options_.push_back(option); }

  CLI::App* cmd_;
  std::string prefix_, help_;
  std::vector<CLI::Option*> options_;
};

// The options `lnt sweep` and `lnt demo` share.
void add_sweep_options(CLI::App* cmd, SweepOptions& o) {
  cmd->add_option("--seeds", o.seeds, "seeds per cell (default: the experiment's, or 3)")->check(CLI::Range(1, 1000));
  cmd->add_option("--jobs", o.jobs, "runs at once")->check(CLI::Range(1, 64));
  cmd->add_option("--out", o.out, "output folder (default: runs/sweep, or runs/NAME/TIER for an experiment)");
  // one value each, repeatable: `--set K=V CONFIG` leaves CONFIG to the configs
  cmd->add_option("--set", o.overrides, "section.key=value applied to every run (repeat)")->allow_extra_args(false);
  cmd->add_option("--grid", o.grid, "section.key=v1,v2,...: run every value (repeat for a grid)")
      ->allow_extra_args(false);
  cmd->add_flag("--overwrite", o.overwrite, "start every run again, even those finished");
}

class SweepCommand : public Subcommand {
 public:
  explicit SweepCommand(CLI::App& app)
      : Subcommand(
            app.add_subcommand("sweep", "run configs, or an experiment file's grid, over seeds and compare them")),
        slurm_(command_, "--slurm-", "Slurm: ") {
    command_->add_option("configs", o_.configs, "config files, or one experiment file (experiments/*.toml)");
    command_->add_option("--tier", o_.tier, "budget tier of the experiment file (quick, local, paper, ...)");
    add_sweep_options(command_, o_);
    command_->add_option("--backend", o_.backend, "local: child processes here; slurm: one job array (sbatch)")
        ->check(CLI::IsMember({"local", "slurm"}));
    o_.slurm.fields(slurm_);
    command_->add_option("--status", o_.status, "instead: the state of each run of the sweep in this folder");
    command_->add_option("--collect", o_.collect, "instead: the table and figures of the sweep in this folder");
    command_->add_option("--archive", o_.archive,
                         "instead: copy the sweep in this folder, without checkpoints, --into a results folder");
    command_->add_option("--into", o_.into, "where --archive copies to (results/NAME): --collect rebuilds it there");
    command_->add_option("--task", o_.task, "instead: make run number N of the sweep in --out (a Slurm task)")
        ->check(CLI::Range(0, 10000000));
  }
  int run() override {
    if (slurm_.any() && o_.backend != "slurm") throw UserError("--slurm-* options need --backend slurm");
    return run_sweep(o_);
  }
  // a Slurm task runs a run of the sweep: the code its folder records
  std::string run_folder() const override { return o_.task >= 0 ? o_.out.string() : ""; }

 private:
  SweepOptions o_;
  FieldFlags slurm_;  // --slurm-*, from SlurmOptions::fields, bound to o_.slurm.
};

class DemoCommand : public Subcommand {
 public:
  explicit DemoCommand(CLI::App& app)
      : Subcommand(app.add_subcommand("demo", "LNT, status quo and forward-only on the 4x4 gridworld, 3 seeds each")) {
    o_.out = "runs/demo";
    add_sweep_options(command_, o_);
    command_->get_option("--out")->description("output folder (default: runs/demo)");
  }
  int run() override {
    const std::string dir = bundled_config_dir();
    o_.configs = {dir + "/gridworld4x4-lnt.toml", dir + "/gridworld4x4-status_quo.toml",
                  dir + "/gridworld4x4-forward_only.toml"};
    return run_sweep(o_);
  }

 private:
  SweepOptions o_;
};

}  // namespace

std::unique_ptr<Subcommand> add_sweep(CLI::App& app) { return std::make_unique<SweepCommand>(app); }
std::unique_ptr<Subcommand> add_demo(CLI::App& app) { return std::make_unique<DemoCommand>(app); }

}  // namespace lnt::cli
