// phases.csv: its rows, appending after a resume, cutting it back to a
// checkpoint's episodes, and the summary of reset success, calibration and falls.
#include "lnt/run/phase_csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "lnt/core/error.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::temp_dir;

// Episode e: a forward phase of `forward` steps, and a reset phase of `reset` steps ending `outcome`.
EpisodeRecord episode(int64_t e, int64_t start, int64_t forward, int64_t reset, PhaseOutcome outcome,
                      bool began_fallen = false) {
  EpisodeRecord r;
  r.episode = e;
  r.forward_phase.ran = true;
  r.forward_phase.start_step = start;
  r.forward_phase.steps = forward;
  r.forward_phase.outcome = PhaseOutcome::aborted;
  r.forward_phase.fell = began_fallen;
  r.forward_phase.q_first = QSpread::of(std::vector<float>{-1.0f, -3.0f});
  r.forward_phase.end_state = {1.5, -2.0};
  r.forward_phase.end_state_size = 2;
  r.reset_phase.ran = reset >= 0;
  r.reset_phase.start_step = start + forward;
  r.reset_phase.steps = reset;
  r.reset_phase.outcome = outcome;
  r.reset_phase.attempt = 1;
  r.reset_phase.began_fallen = began_fallen;
  r.reset_phase.q_first = QSpread::of(std::vector<float>{-4.0f});
  r.reset_phase.discounted_reset_return = -6.0;
  r.reset_phase.end_state_size = 2;
  return r;
}

TEST(PhaseCsv, OneRowPerPhaseWithTheTasksStateVariables) {
  const fs::path dir = temp_dir("phase_csv_rows");
  fs::create_directories(dir);
  {
    PhaseCsv csv(dir / "phases.csv", {"x", "speed"}, false);
    csv.write(episode(1, 0, 3, 2, PhaseOutcome::reached));
  }
  EXPECT_EQ(read_file(dir / "phases.csv"),
            "phase,episode,kind,start_step,steps,outcome,attempt,began_fallen,fell,q_first_mean,q_first_min,"
            "q_first_max,q_veto_mean,q_veto_min,q_veto_max,discounted_reset_return,end_x,end_speed\n"
            "1,1,forward,0,3,aborted,,0,0,-2,-3,-1,,,,,1.5,-2\n"
            "2,1,reset,3,2,reached,1,0,0,-4,-4,-4,,,,-6,0,0\n");
}

TEST(PhaseCsv, AResumedRunAppendsAfterItsCheckpointsEpisodes) {
  const fs::path dir = temp_dir("phase_csv_resume");
  fs::create_directories(dir);
  const fs::path path = dir / "phases.csv";
  {
    PhaseCsv csv(path, {}, false);
    for (int64_t e = 1; e <= 3; ++e) csv.write(episode(e, 10 * e, 3, 2, PhaseOutcome::reached));
  }
  truncate_phases(path, 2);  // the checkpoint covered two episodes
  {
    PhaseCsv csv(path, {}, true);
    csv.write(episode(3, 30, 1, -1, PhaseOutcome::reached));  // no reset phase this time
  }
  const std::string text = read_file(path);
  EXPECT_NE(text.find("\n4,2,reset,"), std::string::npos);
  EXPECT_NE(text.find("\n5,3,forward,30,1,"), std::string::npos);  // numbered on from the kept rows
  EXPECT_EQ(text.find("3,reset"), std::string::npos);
  EXPECT_THROW(PhaseCsv(path, {"x"}, true), UserError);  // other columns than the file has
}

TEST(PhaseSummary, ResetSuccessByWhereThePhaseBeganCalibrationAndFalls) {
  const fs::path dir = temp_dir("phase_csv_summary");
  fs::create_directories(dir);
  const fs::path path = dir / "phases.csv";
  {
    PhaseCsv csv(path, {}, false);
    csv.write(episode(1, 0, 10, 5, PhaseOutcome::reached));                 // first half, reversible
    csv.write(episode(2, 20, 10, 0, PhaseOutcome::already_there));          // no step: not counted
    csv.write(episode(3, 60, 10, 5, PhaseOutcome::failed));                 // second half, reversible
    csv.write(episode(4, 80, 10, 5, PhaseOutcome::fell, /*fallen=*/true));  // second half, began fallen
    csv.write(episode(5, 90, 10, 5, PhaseOutcome::reached));                // second half, reversible
  }
  const std::optional<PhaseSummary> s = summarise_phases(path, 100);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->reset_phases, 4);
  EXPECT_EQ(s->reached, 2);
  EXPECT_EQ(s->began_fallen, 1);
  EXPECT_EQ(s->reversible, 3);
  EXPECT_EQ(s->reversible_reached, 2);
  EXPECT_EQ(s->second_half_reset_phases, 3);
  EXPECT_EQ(s->second_half_began_fallen, 1);
  EXPECT_EQ(s->second_half_reversible, 2);
  EXPECT_EQ(s->second_half_reversible_reached, 1);
  EXPECT_EQ(s->calibrated_phases, 4);
  EXPECT_DOUBLE_EQ(*s->calibration_bias, -4.0 - -6.0);  // the critic said -4 where -6 was earned
  EXPECT_EQ(s->calibrated_reached, 2);
  EXPECT_EQ(s->forward_phases, 5);
  EXPECT_EQ(s->forward_falls, 1);
  EXPECT_DOUBLE_EQ(*s->falls_per_forward_step, 1.0 / 50.0);
  const PhaseSummary back = nlohmann::json(*s).get<PhaseSummary>();
  EXPECT_EQ(nlohmann::json(back), nlohmann::json(*s));
  EXPECT_FALSE(summarise_phases(dir / "none.csv", 100));
}

}  // namespace
}  // namespace lnt
