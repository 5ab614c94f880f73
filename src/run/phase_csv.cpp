// phases.csv: writing its rows, cutting it back on resume, and its summary.
#include "lnt/run/phase_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <type_traits>

#include "lnt/core/error.hpp"
#include "lnt/run/run_folder.hpp"

namespace lnt {

namespace {

// Writes a finite value; nothing (an empty field) for NaN, "not measured".
void put_field(std::ostream& out, double v) {
  if (std::isfinite(v)) out << v;
}

std::string header_of(const std::vector<std::string>& state_variables) {
  std::string header;
  for (const std::string& c : phase_columns()) header += (header.empty() ? "" : ",") + c;
  for (const std::string& v : state_variables) header += ",end_" + v;
  return header;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

const std::vector<std::string>& phase_columns() {
  static const std::vector<std::string> columns{
      "phase",       "episode",      "kind",        "start_step",
      "steps",       "outcome",      "attempt",     "began_fallen",
      "fell",        "q_first_mean", "q_first_min", "q_first_max",
      "q_veto_mean", "q_veto_min",   "q_veto_max",  "discounted_reset_return"};
  return columns;
}

PhaseCsv::PhaseCsv(const std::filesystem::path& path, const std::vector<std::string>& state_variables, bool append)
    : path_(path) {
  const std::string header = header_of(state_variables);
  std::string written;
  if (append && std::filesystem::exists(path)) {
    std::ifstream in(path);
    std::getline(in, written);
    for (std::string line; std::getline(in, line);) ++rows_;
    if (!written.empty() && written != header)
      throw UserError("'" + path.string() + "' has other columns than this lnt writes: '" + written + "'");
  }
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw IoError("cannot write '" + path.string() + "': " + std::strerror(errno));
  if (written.empty()) out_ << header << '\n';
}

void PhaseCsv::write(const EpisodeRecord& record) {
  write_phase(record, record.forward_phase, false);
  if (record.reset_phase.ran) write_phase(record, record.reset_phase, true);
  errno = 0;
  if (!out_.flush()) throw IoError("cannot write '" + path_.string() + "': " + std::strerror(errno ? errno : EIO));
}

void PhaseCsv::write_phase(const EpisodeRecord& record, const PhaseRecord& p, bool reset) {
  out_ << ++rows_ << ',' << record.episode << ',' << (reset ? "reset" : "forward") << ',' << p.start_step << ','
       << p.steps << ',' << to_string(p.outcome) << ',';
  if (reset) out_ << p.attempt;
  out_ << ',' << int(p.began_fallen) << ',' << int(p.fell);
  for (double v : {p.q_first.mean, p.q_first.min, p.q_first.max, p.q_veto.mean, p.q_veto.min, p.q_veto.max,
                   p.discounted_reset_return}) {
    out_ << ',';
    put_field(out_, v);
  }
  for (int64_t i = 0; i < p.end_state_size; ++i) {
    out_ << ',';
    put_field(out_, p.end_state[static_cast<size_t>(i)]);
  }
  out_ << '\n';
}

void truncate_phases(const std::filesystem::path& path, int64_t episodes) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, kept;
  if (std::getline(in, line)) kept = line + "\n";
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_fields(line);
    if (f.size() < 2 || std::stoll(f[1]) > episodes) break;
    kept += line + "\n";
  }
  in.close();
  write_file_atomically(path, kept);
}

namespace {

// One reset or forward row's fields, by the fixed columns' positions.
struct PhaseRow {
  bool reset = false;
  int64_t start_step = 0, steps = 0;
  std::string outcome;
  bool began_fallen = false, fell = false;
  std::optional<double> q_first, discounted_return;
};

std::optional<double> number_or_none(const std::string& field) {
  if (field.empty()) return std::nullopt;
  return std::stod(field);
}

PhaseRow parse_row(const std::vector<std::string>& f) {
  PhaseRow r;
  r.reset = f.at(2) == "reset";
  r.start_step = std::stoll(f.at(3));
  r.steps = std::stoll(f.at(4));
  r.outcome = f.at(5);
  r.began_fallen = f.at(7) == "1";
  r.fell = f.at(8) == "1";
  r.q_first = number_or_none(f.at(9));
  r.discounted_return = number_or_none(f.at(15));
  return r;
}

std::optional<double> mean_of(double sum, int64_t n) {
  return n > 0 ? std::optional<double>(sum / static_cast<double>(n)) : std::nullopt;
}

}  // namespace

std::optional<PhaseSummary> summarise_phases(const std::filesystem::path& path, int64_t total_steps) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  PhaseSummary s;
  double bias = 0.0, bias_reached = 0.0;
  int64_t forward_steps = 0, line_number = 1;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    ++line_number;
    PhaseRow r;
    try {
      r = parse_row(split_fields(line));
    } catch (const std::exception&) {
      throw UserError("'" + path.string() + "' line " + std::to_string(line_number) + " is not a phase row");
    }
    if (r.steps == 0) continue;
    if (!r.reset) {
      ++s.forward_phases;
      forward_steps += r.steps;
      s.forward_falls += r.fell;
      continue;
    }
    const bool reached = r.outcome == "reached" || r.outcome == "handed_back";
    const bool second_half = 2 * r.start_step >= total_steps;
    ++s.reset_phases;
    s.reached += reached;
    s.began_fallen += r.began_fallen;
    s.reversible += !r.began_fallen;
    s.reversible_reached += !r.began_fallen && reached;
    if (second_half) {
      ++s.second_half_reset_phases;
      s.second_half_began_fallen += r.began_fallen;
      s.second_half_reversible += !r.began_fallen;
      s.second_half_reversible_reached += !r.began_fallen && reached;
    }
    if (r.q_first && r.discounted_return) {
      ++s.calibrated_phases;
      bias += *r.q_first - *r.discounted_return;
      if (reached) {
        ++s.calibrated_reached;
        bias_reached += *r.q_first - *r.discounted_return;
      }
    }
  }
  s.calibration_bias = mean_of(bias, s.calibrated_phases);
  s.calibration_bias_reached = mean_of(bias_reached, s.calibrated_reached);
  s.falls_per_forward_step = mean_of(static_cast<double>(s.forward_falls), forward_steps);
  return s;
}

namespace {

template <class Visit, class Summary>
void phase_summary_fields(Visit&& visit, Summary& s) {
  visit("reset_phases", s.reset_phases);
  visit("reached", s.reached);
  visit("began_fallen", s.began_fallen);
  visit("reversible", s.reversible);
  visit("reversible_reached", s.reversible_reached);
  visit("second_half_reset_phases", s.second_half_reset_phases);
  visit("second_half_began_fallen", s.second_half_began_fallen);
  visit("second_half_reversible", s.second_half_reversible);
  visit("second_half_reversible_reached", s.second_half_reversible_reached);
  visit("calibrated_phases", s.calibrated_phases);
  visit("calibration_bias", s.calibration_bias);
  visit("calibrated_reached", s.calibrated_reached);
  visit("calibration_bias_reached", s.calibration_bias_reached);
  visit("forward_phases", s.forward_phases);
  visit("forward_falls", s.forward_falls);
  visit("falls_per_forward_step", s.falls_per_forward_step);
}

}  // namespace

void to_json(nlohmann::json& j, const PhaseSummary& s) {
  j = nlohmann::json::object();
  phase_summary_fields(
      [&j](const char* key, const auto& value) {
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, std::optional<double>>)
          j[key] = value ? nlohmann::json(*value) : nlohmann::json();
        else
          j[key] = value;
      },
      s);
}

void from_json(const nlohmann::json& j, PhaseSummary& s) {
  phase_summary_fields(
      [&j](const char* key, auto& value) {
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, std::optional<double>>) {
          if (j.contains(key) && !j.at(key).is_null())
            value = j.at(key).get<double>();
          else
            value.reset();
        } else {
          value = j.value(key, std::decay_t<decltype(value)>{});
        }
      },
      s);
}

}  // namespace lnt
