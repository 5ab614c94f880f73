// A sweep's compact outputs copied into a results/ folder.
#include "lnt/sweep/sweep_archive.hpp"

#include <nlohmann/json.hpp>

#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/sweep/sweep_plan.hpp"

namespace lnt {
namespace fs = std::filesystem;

namespace {

// The deepest folder that holds every one of `files`.
fs::path common_folder(const std::vector<fs::path>& files) {
  fs::path common = files.front().parent_path();
  for (const fs::path& f : files) {
    const fs::path folder = f.parent_path();
    fs::path shared;
    auto a = common.begin(), b = folder.begin();
    for (; a != common.end() && b != folder.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common;
}

// A copy that is whole or absent: written beside its place, then renamed into it.
void copy_into(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::path staging = to;
  staging += ".tmp";
  fs::copy_file(from, staging, fs::copy_options::overwrite_existing);
  fs::rename(staging, to);
}

}  // namespace

int archive_sweep(const fs::path& folder, const fs::path& dest) {
  nlohmann::json plan;
  const Sweep sweep = read_plan(folder, nullptr, &plan);
  // the inputs: the experiment file and its configs, or the configs given, kept where they lie to each other
  std::vector<fs::path> inputs;
  for (const auto& c : plan.at("configs").get<std::vector<std::string>>())
    inputs.push_back(fs::absolute(fs::path(c).is_relative() ? folder / c : fs::path(c)).lexically_normal());
  const size_t planned = inputs.size();
  if (sweep.from_file)
    for (const auto* list : {&sweep.spec.configs, &sweep.spec.baselines})
      for (const auto& c : *list) inputs.push_back(fs::absolute(c).lexically_normal());
  const fs::path root = common_folder(inputs);
  nlohmann::json configs = nlohmann::json::array();
  for (size_t i = 0; i < inputs.size(); ++i) {
    const fs::path relative = fs::path("inputs") / inputs[i].lexically_relative(root);
    copy_into(inputs[i], dest / relative);
    if (i < planned) configs.push_back(relative.generic_string());
  }
  plan["configs"] = configs;
  fs::create_directories(dest);
  write_file_atomically(SweepFolder(dest).plan(), plan.dump(2) + "\n");

  int copied = 0;
  for (const PlannedRun& run : sweep.runs) {
    const fs::path from = folder / run.name;
    std::error_code ec;
    if (!fs::exists(RunFolder(from).summary(), ec)) continue;
    const RunFolder source(from), copy(dest / run.name);
    for (const auto& [file, into] : {std::pair{source.summary(), copy.summary()},
                                     {source.config(), copy.config()},
                                     {source.progress(), copy.progress()},
                                     {source.phases(), copy.phases()},
                                     {source.control(), copy.control()}})
      if (fs::exists(file, ec)) copy_into(file, into);
    ++copied;
  }
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const fs::path& p = entry.path();
    const std::string ext = p.extension().string();
    const SweepFolder sweep_folder(folder);
    if (entry.is_regular_file() && p != sweep_folder.plan() && p != sweep_folder.lock() &&
        (ext == ".txt" || ext == ".csv" || ext == ".json" || ext == ".md"))
      copy_into(p, dest / p.filename());
  }
  if (fs::is_directory(SweepFolder(folder).plots(), ec))
    for (const auto& entry : fs::directory_iterator(SweepFolder(folder).plots(), ec))
      if (entry.is_regular_file() && entry.path().extension() == ".png")
        copy_into(entry.path(), SweepFolder(dest).plots() / entry.path().filename());
  return copied;
}

}  // namespace lnt
