// The tables and figures of a sweep made again from its folder (a sweep's
// --out, or an archived results/ folder): `lnt sweep --collect`, or a program
// of its own. A table of every run is never replaced by one of some of them.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace lnt {

struct CollectResult {
  std::vector<std::string> not_finished;  // "NAME (state)" of each run that did not finish.
  std::filesystem::path partial;          // Where the finished runs' table went instead, if it did.
  bool complete() const { return not_finished.empty(); }
};

// Read the plan and every run folder of the sweep in `folder`, then write its table, headline,
// JSON, CSV and figures there; the table goes to `out`, what is missing to `err`. When the
// folder holds a report of every run and some run is no longer finished, that report is kept
// and the finished runs' table goes to FOLDER/partial/ instead.
CollectResult collect_sweep(const std::filesystem::path& folder, std::ostream& out, std::ostream& err);

}  // namespace lnt
