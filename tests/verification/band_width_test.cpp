// Band width (docs/model.md §7): the Gaussian fit recovers a known profile, and kernel sampling of a
// particle field that is a Gaussian band recovers its FWHM to the smoothing the kernel adds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "crushband/verification/band_width.hpp"
#include "crushband/verification/studies.hpp"

using namespace crushband::verification;

TEST(BandWidth, GaussianFitRecoversAKnownProfile) {
  std::vector<double> s, f;
  for (int k = 0; k <= 160; ++k) {
    s.push_back(k * 0.25e-3);
    const double z = (s.back() - 19.3e-3) / 0.4e-3;
    f.push_back(0.05 * std::exp(-0.5 * z * z) + 1e-4 * std::sin(1e4 * s.back()));  // small ripple
  }
  const GaussianFit g = fit_gaussian(s, f);
  EXPECT_NEAR(g.centre, 19.3e-3, 1e-6);
  EXPECT_NEAR(g.sigma, 0.4e-3, 0.01 * 0.4e-3);
  EXPECT_NEAR(g.amplitude, 0.05, 1e-3);
  EXPECT_NEAR(g.fwhm, 2.0 * std::sqrt(2.0 * std::log(2.0)) * g.sigma, 1e-15);
  EXPECT_LT(g.rms_misfit, 0.01);
}

// Particles on a lattice of spacing Δ carrying a Gaussian band of σ_b in y: interpolation with
// a kernel of second moment A2 = 5h²/36 widens the band to σ² ≈ σ_b² + 2·A2 (variances add).
TEST(BandWidth, KernelSamplingOfABandAddsTheKernelVariance) {
  const double delta = 0.5e-3, h = 0.75e-3, sigma_b = 1.0e-3;
  std::vector<double> x, y, v;
  for (int i = -20; i <= 20; ++i)
    for (int j = 0; j < 80; ++j) {
      x.push_back(i * delta);
      y.push_back((j + 0.5) * delta);
      const double z = (y.back() - 20e-3) / sigma_b;
      v.push_back(std::exp(-0.5 * z * z));
    }
  std::vector<double> s;
  for (int k = 0; k <= 160; ++k) s.push_back(k * 0.25e-3);
  const GaussianFit g = fit_gaussian(s, sample_vertical_line(x, y, v, h, -3e-3, s));
  const double expected = std::sqrt(sigma_b * sigma_b + 2.0 * 5.0 * h * h / 36.0);
  EXPECT_NEAR(g.sigma, expected, 0.02 * expected);
  EXPECT_NEAR(g.centre, 20e-3, 1e-6);
}

TEST(BandWidth, NoPeakNoBand) {
  const std::vector<double> s = {0.0, 1.0, 2.0, 3.0, 4.0}, f(5, 0.0);
  EXPECT_FALSE(fit_gaussian(s, f).found);
  EXPECT_FALSE(fit_gaussian(s, f).flat);  // no plastic strain is not a crushed section
}

// A constant baseline (diffuse plastic strain around the band) widens the plain fit of docs/model.md §7;
// the fit with a baseline term recovers the band, also under seeded noise.
TEST(BandWidth, FitWithABaselineRecoversTheBandOverDiffuseStrain) {
  std::vector<double> s, f;
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int k = 0; k <= 300; ++k) {
    s.push_back(k * 0.125e-3);
    const double z = (s.back() - 19.0e-3) / 0.5e-3;
    f.push_back(0.05 * (std::exp(-0.5 * z * z) + 0.2 + 0.01 * noise(random)));
  }
  const GaussianFit plain = fit_gaussian(s, f), with = fit_gaussian(s, f, true);
  EXPECT_GT(plain.sigma / 0.5e-3 - 1.0, 0.1);
  EXPECT_NEAR(with.sigma, 0.5e-3, 0.02 * 0.5e-3);
  EXPECT_NEAR(with.baseline, 0.01, 0.001);
  EXPECT_NEAR(with.amplitude, 0.05, 0.002);
}

// A section crushed all along (the profile nearly flat) has no band: the fit says so instead of
// returning a width larger than the specimen.
TEST(BandWidth, AFlatProfileIsNoBand) {
  std::vector<double> s, f;
  for (int k = 0; k <= 150; ++k) {
    s.push_back(k * 0.25e-3);
    f.push_back(0.05 + 1e-4 * std::sin(300.0 * s.back()));
  }
  EXPECT_FALSE(fit_gaussian(s, f).found);
  EXPECT_TRUE(fit_gaussian(s, f).flat);  // so `bandwidth` says "crushed all along", not "no plastic strain"
}

// An FEM run folder (the Bentheim scene at 1 mm elements and a final_cells.csv on their grid): a crushed
// horizontal row through the neck, and a diagonal of plastic strain without damage. The end field
// carries the cells' damage at their centres with the element size as spacing, so the pattern is
// the row (β = 0), whatever the plastic strain does; a field read from the wrong column, or at
// the SPH's spacing, finds the diagonal or a strip of the wrong width.
TEST(BandWidth, TheEndFieldOfAnFemRunIsItsCellsDamageAtTheElementSize) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "crushband_end_field_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {  // the shipped scene with 1 mm elements (its SPH spacing stays 0.5 mm)
    std::ifstream in(CRUSHBAND_SOURCE_DIR "/cases/bentheim_notched.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string shipped = "element_size = 0.5e-3";
    ASSERT_NE(text.find(shipped), std::string::npos);
    text.replace(text.find(shipped), shipped.size(), "element_size = 1.0e-3");
    std::ofstream(dir / "scene.toml") << text;
  }
  std::ofstream cells(dir / "final_cells.csv");
  cells << "x,y,width,height,eps_acc_p,damage,pc,kappa\n";
  const double h = 1e-3, W = 18.4e-3, H = 38.1e-3;  // the element size, the specimen
  for (double y = 0.5 * h; y < H; y += h)
    for (double x = -0.5 * W + 0.5 * h; x < 0.5 * W; x += h) {
      const bool row = std::abs(y - 0.5 * H) < 0.6e-3, diagonal = std::abs(y - 0.5 * H - x) < 0.6e-3;
      cells << x << ',' << y << ',' << h << ',' << h << ',' << (diagonal ? 0.05 : 0.0) << ',' << (row ? 1.0 : 0.0)
            << ",-1e8,0\n";
    }
  cells.close();
  const EndField f = end_field_of_run(dir);
  EXPECT_TRUE(f.fem);
  EXPECT_DOUBLE_EQ(f.spacing, 1e-3);
  const BandPattern p = band_pattern(f.x, f.y, f.damage, f.spacing);
  EXPECT_EQ(p.mode, "horizontal compaction band");
  EXPECT_NEAR(p.angle_deg, 0.0, 0.5);  // the 1° scan of band_pattern
  EXPECT_NEAR(p.concentration, 1.0, 1e-12);
  std::filesystem::remove_all(dir);
}
