// summary.json (io/run_summary): every field the writer writes comes back from the reader, a
// summary from before max_ekin_over_work existed still reads (as NaN), and one lacking a required
// field is refused, naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "../scratch_dir.hpp"
#include "crushband/io/errors.hpp"
#include "crushband/io/run_summary.hpp"

namespace fs = std::filesystem;
using namespace crushband;

namespace {
io::RunRecord a_record() {
  io::RunRecord r;
  r.solver = "fem", r.scene_name = "tuffeau_4p0", r.scene_file = "cases/tuffeau_4p0.toml";
  r.version = "1.2.3", r.commit = "abc1234", r.status = "stopped", r.reason = "load step below min_step";
  r.wall_seconds = 12.5, r.steps = 157, r.size = 22578;
  r.target_strain = 0.04, r.final_strain = 0.0123;
  r.peak_differential_stress = 4.54e6, r.strain_at_peak = 0.00531;
  r.max_ekin_over_wext = 1.4, r.max_ekin_over_work = 0.397;
  r.phase_seconds = {{"assembly", 3.0}, {"factorisation", 7.0}};
  return r;
}

// The summary text with the line of `key` removed.
std::string without(const fs::path& file, const std::string& key) {
  std::ifstream in(file);
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("\"" + key + "\"") == std::string::npos) text += line + "\n";
  return text;
}
}  // namespace

TEST(RunSummary, EveryFieldWrittenIsReadBack) {
  const fs::path file = crushband::testing::scratch_dir() / "summary.json";
  const io::RunRecord w = a_record();
  io::write_run_record(file, w);
  const io::RunRecord r = io::read_run_record(file);
  EXPECT_EQ(r.solver, w.solver);
  EXPECT_EQ(r.scene_name, w.scene_name);
  EXPECT_EQ(r.scene_file, w.scene_file);
  EXPECT_EQ(r.version, w.version);
  EXPECT_EQ(r.commit, w.commit);
  EXPECT_EQ(r.status, w.status);
  EXPECT_EQ(r.reason, w.reason);
  EXPECT_EQ(r.wall_seconds, w.wall_seconds);
  EXPECT_EQ(r.steps, w.steps);
  EXPECT_EQ(r.size, w.size);
  EXPECT_EQ(r.target_strain, w.target_strain);
  EXPECT_EQ(r.final_strain, w.final_strain);
  EXPECT_EQ(r.peak_differential_stress, w.peak_differential_stress);
  EXPECT_EQ(r.strain_at_peak, w.strain_at_peak);
  EXPECT_EQ(r.max_ekin_over_wext, w.max_ekin_over_wext);
  EXPECT_EQ(r.max_ekin_over_work, w.max_ekin_over_work);
  EXPECT_EQ(r.phase_seconds, w.phase_seconds);
}

TEST(RunSummary, ASummaryFromBeforeTheWorkRatioReadsItAsNaN) {
  const fs::path file = crushband::testing::scratch_dir() / "old_summary.json";
  io::write_run_record(file, a_record());
  const std::string old_text = without(file, "max_ekin_over_work");
  std::ofstream(file) << old_text;
  const io::RunRecord r = io::read_run_record(file);
  EXPECT_TRUE(std::isnan(r.max_ekin_over_work));
  EXPECT_EQ(r.max_ekin_over_wext, 1.4);
}

TEST(RunSummary, ASummaryLackingARequiredFieldIsRefusedNamingTheFile) {
  const fs::path file = crushband::testing::scratch_dir() / "broken_summary.json";
  io::write_run_record(file, a_record());
  const std::string broken = without(file, "max_ekin_over_wext");
  std::ofstream(file) << broken;
  try {
    io::read_run_record(file);
    FAIL() << "a summary without max_ekin_over_wext was read";
  } catch (const io::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}
