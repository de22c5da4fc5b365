// cases/paper/figures.toml, the paper's figures in one place: the shipped file loads with the values of
// the paper's §4, and a damaged copy (a typo, a missing key, a bad value, a short array) is an
// input error that names the file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include "../scratch_dir.hpp"
#include <sstream>

#include "crushband/scene/input.hpp"
#include "crushband/verification/paper.hpp"

using namespace crushband;
namespace fs = std::filesystem;

namespace {

const fs::path shipped = verification::paper_figures_file(fs::path(CRUSHBAND_SOURCE_DIR) / "cases");

std::string shipped_text() {
  std::ifstream in(shipped);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The error of loading the shipped text with `from` replaced by `to` (once).
std::string error_with(const std::string& from, const std::string& to) {
  std::string text = shipped_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const fs::path file = crushband::testing::scratch_dir() / "paper.toml";
  std::ofstream(file) << text;
  std::string what;
  try {
    verification::load_paper(file);
  } catch (const scene::InputError& e) {
    what = e.what();
  }
  fs::remove(file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  return what;
}

}  // namespace

TEST(Paper, ShippedFiguresLoad) {
  const verification::PaperFigures p = verification::load_paper(shipped);
  EXPECT_EQ(p.bentheim_resolution.delta_mm, (std::vector<double>{0.55, 0.5, 0.4, 0.3}));
  EXPECT_EQ(p.bentheim_resolution.band_width_mm[1], 0.60);
  EXPECT_EQ(p.bentheim_length_scale.band_width_mm.back(), 10.53);
  EXPECT_EQ(p.berea_band_angles.angle_to_sigma1_deg, (std::vector<double>{53.3, 58.8, 61.2}));
  EXPECT_EQ(p.tuffeau_modes.mode.size(), 7u);
  EXPECT_EQ(p.tuffeau_modes.mode[2], "shear-enhanced compaction band");
  EXPECT_EQ(p.tuffeau_bands_2p5.first_band_pct, 1.09);
  EXPECT_EQ(p.tuffeau_bands_4p0.first_band_pct, 0.95);
  EXPECT_EQ(p.tuffeau_bifurcation.beta_2p5_at_yield_deg, 34.0);
  EXPECT_EQ(p.bentheim_grading_index.source.figure, "7");
}

TEST(Paper, DamagedCopiesAreInputErrorsNamingTheKey) {
  EXPECT_NE(error_with("band_width_mm = [0.57", "band_widht_mm = [0.57").find("missing key 'bentheim.resolution.band_width_mm'"),
            std::string::npos);
  EXPECT_NE(error_with("experiment_mean", "band_angle = 1.0\nexperiment_mean").find("unknown key 'berea.band_angles.band_angle'"),
            std::string::npos);
  EXPECT_NE(error_with("first_band_pct = 1.09", "first_band_pct = nan").find("'tuffeau.bands_2p5.first_band_pct'"),
            std::string::npos);
  EXPECT_NE(error_with("angle_to_sigma1_deg = [53.3, 58.8, 61.2]", "angle_to_sigma1_deg = [53.3, 58.8]")
                .find("must have 3 entries"),
            std::string::npos);
  EXPECT_NE(error_with("particles = [2855, 3536, 5496, 9712]", "particles = [2855, \"many\", 5496, 9712]")
                .find("'bentheim.resolution.particles[1]'"),
            std::string::npos);
  EXPECT_NE(error_with("figure = \"14\"\n", "").find("missing key 'tuffeau.modes.figure'"), std::string::npos);
}
