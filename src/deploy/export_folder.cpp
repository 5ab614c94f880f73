// An export folder read back: export.json and the networks of its models.
#include "lnt/deploy/export_folder.hpp"

#include <fstream>

#include "lnt/core/error.hpp"
#include "lnt/deploy/onnx_model.hpp"
#include "lnt/deploy/space_json.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {

namespace fs = std::filesystem;

bool is_export_folder(const fs::path& path) { return ExportFolder(path).holds_export(); }

nlohmann::json read_export_description(const fs::path& folder) {
  std::ifstream in(ExportFolder(folder).manifest());
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  const nlohmann::json* format = json.is_object() && json.contains("format") ? &json["format"] : nullptr;
  if (!format || *format != "lnt export 1")
    throw UserError("'" + ExportFolder(folder).manifest().string() + "' is not an export lnt wrote");
  return json;
}

AgentNetworks exported_networks(const fs::path& folder, const nlohmann::json& description, const std::string& model) {
  const std::string file = ExportFolder(folder).manifest().string();
  try {
    if (!description.contains("models") || !description["models"].contains(model))
      throw UserError("the export '" + folder.string() + "' has no " + model + " model" +
                      (model == "forward_policy" ? "" : " (only a Leave No Trace run has a reset agent)"));
    AgentNetworks n;
    n.observation_space = space_from_json(description.at("observation_space"));
    n.action_space = space_from_json(description.at("action_space"));
    DenseEnsemble& slot = model == "abort_test" ? n.critics : n.policy;
    slot = read_model_network((folder / description["models"][model].get<std::string>()).string());
    n.check();
    return n;
  } catch (const nlohmann::json::exception& e) {
    throw UserError("'" + file + "' is damaged: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw UserError("the export '" + folder.string() + "': " + e.what());
  }
}

}  // namespace lnt
