// What a sweep shows once its runs are done: its SweepTable (sweep_table.hpp),
// one line per cell (mean +- sd over seeds, hard resets against the status quo
// of the same task), written as table.txt, headline.md, NAME.csv and
// NAME.json, and the figures. The same from a local sweep, a Slurm one or
// `--collect`, or from a program of its own that plans a Sweep.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "lnt/sweep/sweep.hpp"

namespace lnt {

// What a report is made from, beyond the sweep.
struct ReportOptions {
  const std::vector<int>* exit_codes = nullptr;  // This sitting's, if given: a run that did not exit 0 is missing.
  std::optional<double> wall_seconds;            // The tier's total over its sittings.
  bool figures = true;                           // Also the figures (into the sweep's own plots/).
  std::filesystem::path into;  // The table's, headline's, JSON's and CSV's folder; empty: the sweep's.
};

// Read the runs' folders and write the table, headline, JSON and CSV (each file atomically) and
// the figures; the table, and the plot script's lines, go to `out`. Returns the runs that did
// not finish, with their status if they have one.
std::vector<std::string> report_sweep(const Sweep& sweep, std::ostream& out, const ReportOptions& options = {});
// The same, printed to std::cout.
[[deprecated("give report_sweep the stream to print to and a ReportOptions")]] std::vector<std::string> report_sweep(
    const Sweep& sweep, const std::vector<int>* exit_codes, std::optional<double> wall_seconds, bool figures = true,
    const std::filesystem::path& into = {});

// Append "UTC time,row" to a CSV file, its header first if the file is new.
void append_stamped_row(const std::filesystem::path& file, const std::string& header, const std::string& row);

// Add this sitting's line to OUT/sittings.csv; returns the total over all of them.
double record_sitting(const std::filesystem::path& out, double seconds, size_t ran, size_t planned);
// The total of OUT/sittings.csv's lines, 0 if there is none.
double sittings_total(const std::filesystem::path& out);

}  // namespace lnt
