// The studies' measures on known inputs (band pattern, first band, overrides) and their run
// cache (a study that was stopped reuses what it finished), and the analytic suites' outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include "../scratch_dir.hpp"
#include <map>
#include <numbers>
#include <sstream>

#include "crushband/io/csv.hpp"
#include "crushband/io/particle_snapshots.hpp"
#include "crushband/io/run_summary.hpp"
#include "crushband/scene/input.hpp"
#include "crushband/verification/laplacian.hpp"
#include "crushband/verification/studies.hpp"
#include "crushband/verification/suites.hpp"

using namespace crushband;
using namespace crushband::verification;
namespace fs = std::filesystem;

namespace {
// Particles on a 2 mm lattice of the Tuffeau specimen, crushed (d = 1) where `band` holds.
template <class Band>
BandPattern pattern_of(Band band) {
  std::vector<double> x, y, d;
  for (double px = -34e-3; px <= 34e-3; px += 2e-3)
    for (double py = 1e-3; py < 140e-3; py += 2e-3) {
      x.push_back(px), y.push_back(py), d.push_back(band(px, py) ? 1.0 : 0.0);
    }
  return band_pattern(x, y, d, 2e-3);
}
bool in_strip(double x, double y, double beta_deg, double centre_y, double width) {
  const double b = beta_deg * std::numbers::pi / 180.0;
  return std::abs(-std::sin(b) * x + std::cos(b) * (y - centre_y)) < 0.5 * width;
}
}  // namespace

TEST(Studies, BandPatternNamesTheModeAndAngleOfKnownMaps) {
  const BandPattern flat = pattern_of([](double x, double y) { return in_strip(x, y, 0.0, 35e-3, 6e-3); });
  EXPECT_EQ(flat.mode, "horizontal compaction band");
  EXPECT_EQ(flat.angle_deg, 0.0);
  EXPECT_NEAR(flat.offset, 35e-3, 2e-3);
  EXPECT_GT(flat.concentration, 0.99);
  EXPECT_TRUE(flat.crosses_specimen);
  const BandPattern inclined = pattern_of([](double x, double y) { return in_strip(x, y, -35.0, 70e-3, 6e-3); });
  EXPECT_EQ(inclined.mode, "shear-enhanced compaction band");
  EXPECT_NEAR(inclined.angle_deg, 35.0, 3.0);
  EXPECT_TRUE(inclined.crosses_specimen);
  // A band grown from the left face to 8 mm (4Δ) short of the right one has not crossed.
  const BandPattern growing = pattern_of([](double x, double y) { return x < 27e-3 && in_strip(x, y, 0.0, 35e-3, 6e-3); });
  EXPECT_EQ(growing.mode, "horizontal compaction band");
  EXPECT_FALSE(growing.crosses_specimen);
  const BandPattern cross = pattern_of([](double x, double y) {
    return in_strip(x, y, 60.0, 70e-3, 6e-3) || in_strip(x, y, -60.0, 70e-3, 6e-3);
  });
  EXPECT_EQ(cross.mode, "steep shear band");
  EXPECT_NEAR(cross.angle_deg, 60.0, 3.0);
  // Steeper than the specimen's diagonal (63°), a band runs from platen to platen.
  const BandPattern steep = pattern_of([](double x, double y) { return in_strip(x, y, 75.0, 70e-3, 8e-3); });
  EXPECT_EQ(steep.mode, "steep shear band");
  EXPECT_TRUE(steep.crosses_specimen);
  EXPECT_EQ(pattern_of([](double, double y) { return y > 20e-3; }).mode, "whole specimen crushed");
  EXPECT_EQ(pattern_of([](double, double) { return false; }).mode, "no band");
  EXPECT_EQ(mode_category("horizontal compaction bands"), "horizontal compaction band");
  EXPECT_EQ(mode_category("steep shear band"), "steep shear band");
}

// A run folder of the Tuffeau scene whose snapshots, at γ_a = 0.1 %, 0.2 %, ..., hold the maps
// `crushed[k]` (d = 1 where it holds) on the 2 mm lattice, with one platen particle (kind 1).
template <class Map>
fs::path run_of_maps(const std::string& name, const std::vector<Map>& crushed) {
  const fs::path dir = crushband::testing::scratch_dir() / name;
  fs::create_directories(dir);
  fs::copy_file(fs::path(CRUSHBAND_SOURCE_DIR) / "cases" / "tuffeau_2p5.toml", dir / "scene.toml",
                fs::copy_options::overwrite_existing);
  std::vector<double> position, kind;
  for (double px = -34e-3; px <= 34e-3; px += 2e-3)
    for (double py = 1e-3; py < 140e-3; py += 2e-3) position.push_back(px), position.push_back(py), kind.push_back(0.0);
  position.push_back(0.0), position.push_back(141e-3), kind.push_back(1.0);
  const std::size_t n = kind.size();
  io::ParticleSnapshots out(dir / "particles.h5", "synthetic", "test", io::TimeAxis::axial_strain);
  for (std::size_t k = 0; k < crushed.size(); ++k) {
    std::vector<double> damage(n, 1.0), zero(n, 0.0);  // the platen particle reads crushed: it must not count
    for (std::size_t i = 0; i + 1 < n; ++i) damage[i] = crushed[k](position[2 * i], position[2 * i + 1]) ? 1.0 : 0.0;
    const std::vector<io::ParticleField> fields = {{"eps_acc_p", io::FieldType::scalar, zero},
        {"damage", io::FieldType::scalar, damage}, {"density", io::FieldType::scalar, zero},
        {"kind", io::FieldType::scalar, kind}};
    out.write({long(k), 1e-3 * double(k + 1), 0.0}, position, fields);
  }
  return dir;
}

TEST(Studies, SnapshotReadingsAreThoseOfTheFirstSnapshotThatShowsThem) {
  using Map = std::function<bool(double, double)>;
  const Map none = [](double, double) { return false; };
  const Map growing = [](double x, double y) { return x < 27e-3 && in_strip(x, y, 0.0, 100e-3, 6e-3); };
  const Map crossed = [](double x, double y) { return in_strip(x, y, 10.0, 100e-3, 6e-3); };
  const Map second = [](double x, double y) { return in_strip(x, y, 0.0, 100e-3, 6e-3) || in_strip(x, y, 35.0, 40e-3, 6e-3); };
  const fs::path run = run_of_maps("snapshot_readings", std::vector<Map>{none, growing, crossed, second, second});
  const auto crossing = crossing_pattern(run);
  ASSERT_TRUE(crossing);
  EXPECT_NEAR(crossing->angle_deg, 10.0, 2.0);  // the third snapshot's band, not the fourth's
  EXPECT_TRUE(crossing->crosses_specimen);
  EXPECT_DOUBLE_EQ(second_band_strain(run), 4e-3);
  const fs::path single = run_of_maps("snapshot_readings_single", std::vector<Map>{none, growing, crossed});
  EXPECT_EQ(second_band_strain(single), -1.0);
  EXPECT_FALSE(crossing_pattern(run_of_maps("snapshot_readings_none", std::vector<Map>{none, growing})));
}

TEST(Studies, FirstBandStrainIsTheFirstRowReachingTheCrushedFraction) {
  const fs::path file = crushband::testing::scratch_dir() / "curve.csv";
  fs::create_directories(file.parent_path());
  {
    io::CsvWriter w(file, {"axial_strain", "crushed_fraction"});
    for (int k = 0; k <= 20; ++k) w.row({1e-3 * k, k < 9 ? 0.0 : 0.004 * (k - 8)});
  }
  EXPECT_DOUBLE_EQ(first_band_strain(file), 11e-3);  // 0.004·3 = 0.012 ≥ 0.01 first at k = 11
  EXPECT_DOUBLE_EQ(first_band_strain(file, 0.5), -1.0);
}

// A short SPH run of the coarse notched scene: run once, reused unchanged, rerun when the study
// settings change; the final strain option only shortens the travel.
TEST(Studies, RunsAreReusedWhileTheirSceneIsUnchanged) {
  SuiteOptions o;
  o.cases = fs::path(CRUSHBAND_SOURCE_DIR) / "cases";
  o.runs = crushband::testing::scratch_dir() / "runs";
  o.figures = false;
  o.commit = "0123abc";
  fs::remove_all(o.runs);
  const StudyCase c{"short", "bentheim_notched.toml", {"sph.delta=1.0e-3", "sph.output_interval=2.5e-4",
                                                       "loading.final_strain=5.0e-4"}};
  const CaseResult first = run_case(c, o);
  EXPECT_FALSE(first.reused);
  EXPECT_EQ(io::read_run_record(first.dir / "summary.json").commit, "0123abc");  // a run names its build
  EXPECT_NEAR(first.final_strain, 5e-4, 1e-6);
  EXPECT_GT(first.peak, 0.0);
  const CaseResult again = run_case(c, o);
  EXPECT_TRUE(again.reused);
  EXPECT_EQ(again.dir, first.dir);
  EXPECT_EQ(again.peak, first.peak);
  EXPECT_EQ(again.steps, first.steps);

  o.final_strain = 1.0;  // a cap above the scene's travel changes nothing but the directory
  const auto set = case_overrides(c, o);
  EXPECT_EQ(set.back(), "loading.final_strain=0.00050000000000000001");
  o.final_strain = 2.5e-4;
  const CaseResult shorter = run_case(c, o);
  EXPECT_FALSE(shorter.reused);
  EXPECT_NE(shorter.dir, first.dir);
  EXPECT_NEAR(shorter.final_strain, 2.5e-4, 1e-6);
}

// An FEM run folder whose summary.json says "interrupted" (as a stopped run leaves it, with its
// curve and checkpoint) is not taken as finished: the study resumes it from the checkpoint (the
// folder is kept, a file in it survives), and it ends as the uninterrupted run did.
TEST(Studies, AnUnfinishedFemRunIsResumedNotReused) {
  SuiteOptions o;
  o.cases = fs::path(CRUSHBAND_SOURCE_DIR) / "cases";
  o.runs = crushband::testing::scratch_dir() / "fem_runs";
  o.figures = false;
  fs::remove_all(o.runs);
  const StudyCase c{"short_fem", "bentheim_notched.toml", {"fem.element_size=2.0e-3", "loading.final_strain=1.0e-3"},
                    true};
  const CaseResult first = run_case(c, o);
  ASSERT_FALSE(first.reused);
  ASSERT_TRUE(fs::exists(first.dir / "checkpoint"));
  io::RunRecord record = io::read_run_record(first.dir / "summary.json");
  record.status = "interrupted";
  io::write_run_record(first.dir / "summary.json", record);
  std::ofstream(first.dir / "kept") << "a resumed run keeps its folder\n";
  const CaseResult resumed = run_case(c, o);
  EXPECT_FALSE(resumed.reused);
  EXPECT_TRUE(fs::exists(first.dir / "kept")) << "rerun from scratch instead of resumed";
  EXPECT_EQ(resumed.steps, first.steps);
  EXPECT_EQ(resumed.peak, first.peak);
  EXPECT_TRUE(run_case(c, o).reused);
}

namespace {
// laplacian.csv as text cells by column name (its field column is a name, and the first order of
// a series is empty).
std::vector<std::map<std::string, std::string>> read_text_table(const fs::path& file) {
  std::ifstream in(file);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, cell, ',');) names.push_back(cell);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream values(line + ",");  // so that an empty last cell is read
    auto& row = rows.emplace_back();
    for (const std::string& name : names) std::getline(values, row[name], ',');
  }
  return rows;
}

double number_in(const std::map<std::string, std::string>& row, const std::string& column) {
  return std::stod(row.at(column));
}

TestField field_named(const std::string& name) {
  for (TestField f : {TestField::sine, TestField::quadratic, TestField::quadratic_surface})
    if (to_string(f) == name) return f;
  throw std::invalid_argument("no field " + name);
}
}  // namespace

// The Laplacian suite's table holds the library's numbers, and they show its three regimes:
//  - every row at 40 cells is morris_laplacian_error of its setup, to the 6 digits written
//    (5e-6 relative), and every order is the log-ratio of its row and the one before (the
//    errors' 6 digits and the order's 3 give 5e-3);
//  - at fixed h with k_h = 6.4 the error is the continuum floor O(h²): order 2 ± 0.15 in h;
//  - at fixed k_h the quadratic stalls at one discrete floor (equal rows), and the 20 %
//    disordered set and the free surface grow as 1/Δ (order −1 ± 0.1 at the finest pair).
TEST(Studies, AnalyticSuitesWriteTheirTablesAndUnknownSuitesAreInputErrors) {
  SuiteOptions o;
  o.out = crushband::testing::scratch_dir() / "verify";
  o.figures = false;
  const SuiteReport r = run_suite("laplacian", o);
  EXPECT_FALSE(r.lines.empty());
  const auto rows = read_text_table(o.out / "laplacian" / "laplacian.csv");
  ASSERT_EQ(rows.size(), 5u * 5 + 3 * 3);
  std::map<int, std::vector<std::pair<double, double>>> series;  // id: (Δ, L2 error) per row
  for (const auto& row : rows) {
    const int id = std::stoi(row.at("series"));
    const double delta = number_in(row, "delta"), l2 = number_in(row, "l2_error");
    if (row.at("cells") == "40") {
      LaplacianSetup setup;
      setup.field = field_named(row.at("field"));
      setup.cells = 40;
      setup.h = number_in(row, "h");
      setup.disorder = number_in(row, "disorder");
      setup.seed = 20261214;
      EXPECT_NEAR(l2 / morris_laplacian_error(setup).l2, 1.0, 5e-6) << id;
    }
    if (!series[id].empty()) {
      const auto [previous_delta, previous] = series[id].back();
      EXPECT_NEAR(number_in(row, "l2_order"), std::log(previous / l2) / std::log(previous_delta / delta), 5e-3) << id;
    }
    series[id].emplace_back(delta, l2);
  }
  auto order = [](std::pair<double, double> coarse, std::pair<double, double> fine) {
    return std::log(coarse.second / fine.second) / std::log(coarse.first / fine.first);
  };
  // The k_h = 6.4 rows of h = 0.16, 0.08, 0.04 (series 3, 4, 5): the error against h.
  const double floor[] = {series[3].back().second, series[4].back().second, series[5].back().second};
  EXPECT_NEAR(std::log2(floor[0] / floor[1]), 2.0, 0.15);
  EXPECT_NEAR(std::log2(floor[1] / floor[2]), 2.0, 0.15);
  for (const auto& [delta, l2] : series[2]) EXPECT_NEAR(l2 / series[2].front().second, 1.0, 1e-5) << delta;
  for (int id : {7, 8}) EXPECT_NEAR(order(series[id][3], series[id][4]), -1.0, 0.1) << id;
  EXPECT_THROW(run_suite("kernels", o), scene::InputError);
}
