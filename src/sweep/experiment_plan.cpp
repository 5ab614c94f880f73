// Experiment files and their expansion into runs.
#include "lnt/sweep/experiment_plan.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "config/toml_fields.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/sweep/run_metrics.hpp"

namespace lnt {

namespace fs = std::filesystem;

namespace {

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// Reads one experiment file, naming it and the key in every error.
class SpecReader {
 public:
  explicit SpecReader(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const { throw ConfigError(file_.string() + ": " + what); }

  toml::table parse() const {
    std::error_code ec;
    if (!fs::exists(file_, ec)) throw ConfigError("experiment file '" + file_.string() + "' does not exist");
    if (fs::is_directory(file_, ec)) throw ConfigError("experiment file '" + file_.string() + "' is a folder");
    try {
      return toml::parse_file(file_.string());
    } catch (const toml::parse_error& e) {
      const auto& where = e.source().begin;
      throw ConfigError(file_.string() + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                        ": malformed TOML: " + std::string(e.description()));
    }
  }

  // Refuse keys of `table` outside `allowed` (a typo would otherwise be ignored).
  void only_keys(const toml::table& table, const std::string& where, const std::vector<std::string>& allowed) const {
    for (const auto& [key, node] : table) {
      const std::string k(key.str());
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        fail("unknown key '" + where + k + "'; allowed: " + join(allowed));
    }
  }

  const toml::table& table(const toml::table& parent, const std::string& key, const std::string& where) const {
    const toml::node* node = parent.get(key);
    if (!node || !node->is_table()) fail("'" + where + key + "' must be a table [" + where + key + "]");
    return *node->as_table();
  }

  // Read `t` (null: absent) into `s` with its field list, naming the file in an error.
  template <class S>
  void fields(const toml::table* t, const std::string& name, S& s, const std::vector<const char*>& also = {}) const {
    try {
      toml_fields::read(t, name, s, also);
    } catch (const ConfigError& e) {
      if (std::string(e.what()).rfind(file_.string() + ":", 0) == 0) throw;  // it names the file and line already
      fail(e.what());
    }
  }

  // The optional table `key` of `parent`, null when absent.
  const toml::table* optional_table(const toml::table& parent, const std::string& key, const std::string& where) const {
    return parent.contains(key) ? &table(parent, key, where) : nullptr;
  }

  // Overrides from a table of config keys; nested tables and dotted keys both
  // give "section.key". In the file's order.
  std::vector<std::pair<std::string, const toml::node*>> config_keys(const toml::table& t,
                                                                     const std::string& where) const {
    std::vector<std::pair<std::string, const toml::node*>> out;
    flatten(t, "", where, out);
    std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
      const auto& x = a.second->source().begin;
      const auto& y = b.second->source().begin;
      return x.line != y.line ? x.line < y.line : x.column < y.column;
    });
    return out;
  }

  // Config files named relative to the experiment file's folder.
  std::string config_path(const std::string& name, const std::string& key) const {
    fs::path p(name);
    if (p.is_relative()) p = file_.parent_path() / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) fail("'" + key + "': config file '" + p.string() + "' does not exist");
    return p.lexically_normal().string();
  }

 private:
  void flatten(const toml::table& t, const std::string& prefix, const std::string& where,
               std::vector<std::pair<std::string, const toml::node*>>& out) const {
    for (const auto& [key, node] : t) {
      const std::string k = prefix + std::string(key.str());
      if (const toml::table* inner = node.as_table()) {
        if (!prefix.empty()) fail("'" + where + k + "': a config key is section.key");
        flatten(*inner, k + ".", where, out);
      } else {
        if (std::count(k.begin(), k.end(), '.') != 1) fail("'" + where + k + "': a config key is section.key");
        out.emplace_back(k, &node);
      }
    }
  }

  fs::path file_;
};

// The shortest text that reads back as the same double (0.3, not 0.29999999999999999).
std::string shortest(double v) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

// A string as a TOML basic string, so that an override keeps it a string whatever it looks like.
std::string toml_string_of(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A TOML value as override text: floats keep a decimal point, strings are quoted.
std::string value_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return toml_string_of(s->get());
  if (const auto* f = node.as_floating_point()) {
    std::string text = shortest(f->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";  // n: inf, nan
    return text;
  }
  if (const auto* a = node.as_array()) {
    std::string text = "[";
    for (const auto& item : *a) {
      if (text.size() > 1) text += ", ";
      text += value_text(item);
    }
    return text + "]";
  }
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });
  return out.str();
}

// The same value in names and tables: 0.3, -30, realistic, 64x64.
std::string value_label(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* f = node.as_floating_point()) return shortest(f->get());
  if (const auto* a = node.as_array()) {
    std::string text;
    for (const auto& item : *a) {
      if (!text.empty()) text += 'x';
      text += value_label(item);
    }
    return text;
  }
  return value_text(node);
}

// Run folder names keep to letters, digits and ._=+-.
std::string folder_safe(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' || c == '+' || c == '-'))
      c = '_';
  return out;
}

std::string override_of(const std::string& key, const toml::node& node) { return key + "=" + value_text(node); }

}  // namespace

std::string toml_string(const std::string& value) { return toml_string_of(value); }

void ExperimentSpec::fields(FieldVisitor& f) {
  f.string("name", name, false, "folder and titles; default: the file's stem");
  f.require(folder_safe(name) == name, "name", "must be a folder name of letters, digits and ._=+-");
  f.string("title", title, true, "what the experiment shows, one line; empty: the name");
  f.string("paper", paper, true, "the paper's numbers to set beside the table");
  f.string_list("configs", configs, "base configs, relative to the experiment file, each run over the whole grid");
  f.require(!configs.empty(), "configs", "must name at least one config file");
  f.string_list("baselines", baselines, "configs run once per seed, not over the grid");
  int64_t n = seeds;
  f.integer("seeds", n, {1, 1000}, "seeds per cell: runs with run.seed = 0, 1, ...");
  seeds = static_cast<int>(n);
  f.string_list("metrics", metrics, "figures to table and plot (`lnt metrics`); empty: the default columns");
  f.string_list("trade_off", trade_off, "two metrics plotted against each other (x, then y), or none");
  f.require(trade_off.empty() || trade_off.size() == 2, "trade_off",
            "must name two metrics (x, then y), e.g. [\"hard_resets\", \"eval_return\"]");
  f.string_list("headline", headline, "headline.md's metrics against the status quo; empty: trade_off");
  for (const auto* list : {&metrics, &trade_off, &headline})
    for (const std::string& m : *list)
      if (!find_run_metric(m)) {
        std::vector<std::string> names;
        for (const RunMetric& known : run_metrics()) names.push_back(known.name);
        f.require(false, "metrics", "names an unknown metric '" + m + "'; known metrics: " + join(names));
      }
}

void ExperimentTier::fields(FieldVisitor& f) {
  f.string("description", description, true, "what the tier is for, one line");
  int64_t n = seeds;
  f.integer("seeds", n, {0, 1000}, "seeds per cell at this tier; 0: the experiment's");
  seeds = static_cast<int>(n);
}

const ExperimentTier* ExperimentSpec::find_tier(const std::string& tier_name) const {
  for (const ExperimentTier& t : tiers)
    if (t.name == tier_name) return &t;
  return nullptr;
}

bool is_experiment_file(const fs::path& file) {
  try {
    const toml::table root = toml::parse_file(file.string());
    return root.contains("experiment");
  } catch (const toml::parse_error&) {
    return false;  // read again as a config, which names the error
  }
}

namespace {

// [experiment]: what the experiment runs and shows.
void read_experiment_table(const SpecReader& r, const toml::table& e, const fs::path& file, ExperimentSpec& spec) {
  spec.name = file.stem().string();
  r.fields(&e, "experiment", spec, {"set"});
  if (spec.title.empty()) spec.title = spec.name;
  for (std::string& c : spec.configs) c = r.config_path(c, "experiment.configs");
  for (std::string& c : spec.baselines) c = r.config_path(c, "experiment.baselines");
  if (spec.metrics.empty()) spec.metrics = default_table_metrics();
  if (e.contains("set"))
    for (const auto& [key, node] : r.config_keys(r.table(e, "set", "experiment."), "experiment.set."))
      spec.overrides.push_back(override_of(key, *node));
}

// [grid]: one axis per key, in the file's order.
std::vector<GridAxis> read_grid(const SpecReader& r, const toml::table& grid) {
  std::vector<GridAxis> axes;
  for (const auto& [key, node] : r.config_keys(grid, "grid.")) {
    const toml::array* values = node->as_array();
    if (!values) r.fail("'grid." + key + "' must be an array of the values the key takes, e.g. [1, 2, 4]");
    if (values->empty()) r.fail("'grid." + key + "' is an empty list: give at least one value");
    GridAxis axis;
    axis.key = key;
    std::set<std::string> seen;
    for (const auto& v : *values) {
      if (v.is_table()) r.fail("'grid." + key + "': a value must be a number, string, boolean or array, not a table");
      if (!seen.insert(value_text(v)).second) r.fail("'grid." + key + "' lists " + value_text(v) + " twice");
      axis.values.push_back(value_text(v));
      axis.labels.push_back(value_label(v));
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

// [tiers.NAME]: the budgets, in the file's order.
std::vector<ExperimentTier> read_tiers(const SpecReader& r, const toml::table& tiers) {
  std::vector<ExperimentTier> out;
  for (const auto& [key, node] : tiers) {
    const std::string name(key.str());
    const std::string where = "tiers." + name + ".";
    if (!node.is_table()) r.fail("'tiers." + name + "' must be a table [tiers." + name + "]");
    const toml::table& t = *node.as_table();
    ExperimentTier tier;
    tier.name = name;
    r.fields(&t, "tiers." + name, tier, {"set", "slurm"});
    if (t.contains("set"))
      for (const auto& [k, v] : r.config_keys(r.table(t, "set", where), where + "set."))
        tier.overrides.push_back(override_of(k, *v));
    r.fields(r.optional_table(t, "slurm", where), where + "slurm", tier.slurm);
    out.push_back(std::move(tier));
  }
  std::stable_sort(out.begin(), out.end(), [&](const ExperimentTier& a, const ExperimentTier& b) {
    return tiers.get(a.name)->source().begin.line < tiers.get(b.name)->source().begin.line;
  });
  if (out.empty()) r.fail("[tiers] is empty: give at least one budget tier, e.g. [tiers.quick]");
  return out;
}

}  // namespace

ExperimentSpec load_experiment_spec(const fs::path& file) {
  const SpecReader r(file);
  const toml::table root = r.parse();
  r.only_keys(root, "", {"experiment", "grid", "tiers", "slurm"});
  ExperimentSpec spec;
  spec.file = file;
  read_experiment_table(r, r.table(root, "experiment", ""), file, spec);
  if (root.contains("grid")) spec.grid = read_grid(r, r.table(root, "grid", ""));
  r.fields(r.optional_table(root, "slurm", ""), "slurm", spec.slurm);
  if (!root.contains("tiers")) r.fail("no [tiers]: give at least one budget tier, e.g. [tiers.quick]");
  spec.tiers = read_tiers(r, r.table(root, "tiers", ""));
  spec.default_tier = spec.find_tier("local") ? "local" : spec.tiers.front().name;
  return spec;
}

GridAxis parse_grid_option(const std::string& option) {
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--grid '" + option + "': expected section.key=v1,v2,..., e.g. lnt.reset_attempts=1,2,4,8");
  GridAxis axis;
  axis.key = option.substr(0, eq);
  std::stringstream values(option.substr(eq + 1));
  std::string value;
  std::set<std::string> seen;
  while (std::getline(values, value, ',')) {
    if (value.empty()) throw ConfigError("--grid '" + option + "': an empty value");
    if (!seen.insert(value).second) throw ConfigError("--grid '" + option + "' lists " + value + " twice");
    axis.values.push_back(value);  // bare words become strings, as in any override
    axis.labels.push_back(value);
  }
  if (axis.values.empty()) throw ConfigError("--grid '" + option + "' gives no values");
  return axis;
}

namespace {

// Each grid key's name in labels and folders: its last part, unless two keys share it.
std::vector<std::string> short_grid_keys(const std::vector<GridAxis>& grid) {
  for (size_t i = 0; i < grid.size(); ++i)
    for (size_t j = i + 1; j < grid.size(); ++j)
      if (grid[i].key == grid[j].key) throw ConfigError("the grid names '" + grid[i].key + "' twice");
  std::vector<std::string> short_keys;
  for (const GridAxis& axis : grid) {
    const std::string last = axis.key.substr(axis.key.find('.') + 1);
    const bool shared = std::count_if(grid.begin(), grid.end(),
                                      [&](const GridAxis& a) { return a.key.substr(a.key.find('.') + 1) == last; }) > 1;
    short_keys.push_back(shared ? axis.key : last);
  }
  return short_keys;
}

// Every combination of grid values (their indices), the last key varying fastest.
std::vector<std::vector<size_t>> grid_cells(const std::vector<GridAxis>& grid) {
  std::vector<std::vector<size_t>> cells{{}};
  for (const GridAxis& axis : grid) {
    std::vector<std::vector<size_t>> next;
    for (const auto& cell : cells)
      for (size_t v = 0; v < axis.values.size(); ++v) {
        next.push_back(cell);
        next.back().push_back(v);
      }
    cells = std::move(next);
  }
  return cells;
}

// The runs of one config in one cell, a run per seed, each config loaded to check it.
class RunPlanner {
 public:
  RunPlanner(const ExperimentSpec& spec, std::vector<std::string> common, int seeds, const fs::path& out,
             bool check_configs)
      : spec_(spec),
        common_(std::move(common)),
        seeds_(seeds),
        out_(out),
        short_keys_(short_grid_keys(spec.grid)),
        check_configs_(check_configs) {
    std::set<std::string> stems;
    for (const auto* list : {&spec.configs, &spec.baselines})
      for (const auto& config : *list)
        if (!stems.insert(fs::path(config).stem().string()).second)
          throw ConfigError("two configs are named '" + fs::path(config).stem().string() +
                            "'; their runs would share folders: rename one");
  }

  void add(const std::string& config, bool baseline, const std::vector<size_t>& cell) {
    const std::string stem = fs::path(config).stem().string();
    std::string label = stem, folder = stem;
    std::vector<std::string> overrides = common_;
    std::vector<std::pair<std::string, std::string>> grid;
    for (size_t a = 0; a < cell.size(); ++a) {
      const GridAxis& axis = spec_.grid[a];
      label += " " + short_keys_[a] + "=" + axis.labels[cell[a]];
      folder += "-" + short_keys_[a] + "=" + axis.labels[cell[a]];
      overrides.push_back(axis.key + "=" + axis.values[cell[a]]);
      grid.emplace_back(axis.key, axis.labels[cell[a]]);
    }
    folder = folder_safe(folder);
    for (int seed = 0; seed < seeds_; ++seed) {
      PlannedRun run{.cell = label,
                     .config = config,
                     .config_name = stem,
                     .baseline = baseline,
                     .grid = grid,
                     .seed = seed,
                     .name = folder + "-seed" + std::to_string(seed),
                     .overrides = overrides};
      if (!names_.insert(run.name).second)
        throw ConfigError("two runs would share the folder '" + run.name + "': rename a config");
      run.overrides.insert(run.overrides.end(),
                           {"run.seed=" + std::to_string(seed), "run.output_dir=" + toml_string(out_.string()),
                            "run.name=" + toml_string(run.name)});
      try {
        if (check_configs_) load_config(config, run.overrides);
      } catch (const ConfigError& error) {
        const std::string where = spec_.file.empty() ? "" : spec_.file.string() + ": ";
        throw ConfigError(where + "run " + run.name + ": " + error.what());
      }
      runs_.push_back(std::move(run));
    }
  }

  std::vector<PlannedRun> runs() && { return std::move(runs_); }

 private:
  const ExperimentSpec& spec_;
  const std::vector<std::string> common_;
  const int seeds_;
  const fs::path out_;
  const std::vector<std::string> short_keys_;
  std::vector<PlannedRun> runs_;
  std::set<std::string> names_;
  bool check_configs_;
};

}  // namespace

std::vector<PlannedRun> plan_runs(const ExperimentSpec& spec, const ExperimentTier* tier,
                                  const std::vector<std::string>& extra, const fs::path& out, bool check_configs) {
  std::vector<std::string> common = spec.overrides;
  if (tier) common.insert(common.end(), tier->overrides.begin(), tier->overrides.end());
  common.insert(common.end(), extra.begin(), extra.end());
  RunPlanner planner(spec, std::move(common), tier && tier->seeds > 0 ? tier->seeds : spec.seeds, out, check_configs);
  for (const auto& config : spec.configs)
    for (const auto& cell : grid_cells(spec.grid)) planner.add(config, false, cell);
  for (const auto& config : spec.baselines) planner.add(config, true, {});
  return std::move(planner).runs();
}

std::vector<KeyDoc> experiment_keys() {
  std::vector<KeyDoc> keys = toml_fields::keys("experiment", ExperimentSpec{});
  for (const std::vector<KeyDoc>& more :
       {toml_fields::keys("tiers.NAME", ExperimentTier{}), toml_fields::keys("slurm", SlurmOptions{})})
    keys.insert(keys.end(), more.begin(), more.end());
  return keys;
}

}  // namespace lnt
