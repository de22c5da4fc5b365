// Straight and conjugate bands (band_angles.hpp) in synthetic maps of crushed particles on the
// Berea specimen's lattice: d = 1 inside bands of known angle and width 4Δ, d = 0 elsewhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "crushband/verification/band_angles.hpp"

using namespace crushband::verification;

namespace {

constexpr double delta = 0.5e-3, width = 18.4e-3, height = 38.1e-3;  // paper §4.2
constexpr double band_width = 4.0 * delta;
// The specimen centre as conjugate_bands takes it: the middle of the lattice's bounding box.
constexpr double x_centre = 0.05e-3, y_centre = 19.0e-3;

struct Band {
  double angle_to_sigma1_deg;           // > 0: upper end to the right
  double x0 = x_centre, y0 = y_centre;  // a point of its centre line
  double width = band_width;
};

bool inside(const Band& b, double x, double y) {
  const double t = b.angle_to_sigma1_deg * std::numbers::pi / 180.0;  // direction (sin t, cos t)
  return std::abs(std::cos(t) * (x - b.x0) - std::sin(t) * (y - b.y0)) < 0.5 * b.width;
}

// The lattice of the specimen (particles at the centres of Δ cells), crushed inside the bands and,
// with noise > 0, at that fraction of the other particles drawn with a fixed seed.
ConjugateBands bands_of(const std::vector<Band>& bands, double noise = 0.0) {
  std::mt19937 random(12);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> x, y, d;
  for (double px = -0.5 * width + 0.5 * delta; px < 0.5 * width; px += delta)
    for (double py = 0.5 * delta; py < height; py += delta) {
      const bool banded = std::any_of(bands.begin(), bands.end(), [&](const Band& b) { return inside(b, px, py); });
      x.push_back(px), y.push_back(py), d.push_back(banded || uniform(random) < noise ? 1.0 : 0.0);
    }
  return conjugate_bands(x, y, d, delta);
}

// The measured angles to σ1, in increasing order.
std::vector<double> angles(const ConjugateBands& c) {
  std::vector<double> a;
  for (const StraightBand& b : c.bands) a.push_back(b.angle_to_sigma1_deg);
  std::sort(a.begin(), a.end());
  return a;
}

// The scan is in 1° steps of β and the lattice edges of a 4Δ strip are within Δ/2, so 2° holds
// any straight band; a crossing pair is found in either order, so compare sorted angles.
void expect_pair(const ConjugateBands& c, double magnitude_deg) {
  ASSERT_EQ(c.bands.size(), 2u);
  EXPECT_NEAR(angles(c)[0], -magnitude_deg, 2.0);
  EXPECT_NEAR(angles(c)[1], magnitude_deg, 2.0);
  EXPECT_TRUE(c.conjugate);
}

// A chevron pair at ±55° crossing 10 mm above the centre: its centre lines pass 10·sin 55° =
// 8.2 mm = 16Δ from the neck, far outside the 2Δ disc.
const std::vector<Band> chevron{{55.0, 0.0, y_centre + 10e-3}, {-55.0, 0.0, y_centre + 10e-3}};
const std::vector<Band> cross{{40.0}, {-40.0}};

}  // namespace

TEST(BandAngles, SingleBandsAngleToSigma1AndWidthAreRecovered) {
  for (const double angle : {40.0, -55.0}) {
    const ConjugateBands c = bands_of({{angle}});
    ASSERT_EQ(c.bands.size(), 1u) << angle;
    EXPECT_NEAR(c.bands[0].angle_to_sigma1_deg, angle, 2.0);
    EXPECT_GT(c.bands[0].share, 0.95);  // all of it but a few lattice points on the strip's edges
    // A top-hat of 4Δ: its interpolated edges lie within Δ/2 (the lattice) of the true ones.
    EXPECT_NEAR(c.bands[0].width, band_width, 0.5 * delta) << angle;
    EXPECT_FALSE(c.conjugate);
    EXPECT_FALSE(c.neck_intact);  // the band runs through the centre
  }
}

// A band twice as wide as the strip is still one band, of its own width: its rest beside the
// strip is removed with it rather than taken for a second band.
TEST(BandAngles, ABandWiderThanTheStripIsOneBandOfItsWidth) {
  const ConjugateBands c = bands_of({{-55.0, x_centre, y_centre, 2.0 * band_width}});
  ASSERT_EQ(c.bands.size(), 1u);
  EXPECT_FALSE(c.crushed_zone);
  EXPECT_NEAR(c.bands[0].angle_to_sigma1_deg, -55.0, 2.0);
  EXPECT_NEAR(c.bands[0].width, 2.0 * band_width, 0.5 * delta);
}

// A horizontal crushed zone 40Δ tall across the whole width: whichever strip is the fullest, d
// stays 1 over the whole ±16Δ line across it, so the profile has no half maximum inside the line.
// That is a crushed zone, not a band (nor a conjugate pair of its diagonals, as a whole crushed
// specimen read before): no band, though half of the particles are crushed.
TEST(BandAngles, AZoneWiderThanTheProfileLineIsNoBand) {
  const ConjugateBands c = bands_of({{90.0, x_centre, y_centre, 40.0 * delta}});
  EXPECT_GT(c.crushed_fraction, 0.5);
  EXPECT_TRUE(c.crushed_zone);
  EXPECT_TRUE(c.bands.empty()) << c.bands.size() << " bands, the first at " << c.bands.front().angle_to_sigma1_deg;
  EXPECT_FALSE(c.conjugate);
}

TEST(BandAngles, CrossingPairsAreConjugateAndTheNeckIsCrushedOnlyWhereTheyCross) {
  const ConjugateBands x = bands_of(cross);
  expect_pair(x, 40.0);
  EXPECT_DOUBLE_EQ(x.neck_crushed_fraction, 1.0);  // both bands cover the whole 2Δ disc
  EXPECT_FALSE(x.neck_intact);
  const ConjugateBands v = bands_of(chevron);
  expect_pair(v, 55.0);
  EXPECT_DOUBLE_EQ(v.neck_crushed_fraction, 0.0);
  EXPECT_TRUE(v.neck_intact);
  // The crossing does not widen a band: the width is the median of three sections.
  for (const StraightBand& b : x.bands) EXPECT_NEAR(b.width, band_width, 0.5 * delta);
}

// 3 % of the other particles crushed at random: on average a 4Δ strip through them holds ~8 of
// them against ~230 of a band; the fullest of all angles and offsets holds under a tenth of a
// band's count (found by lowering the threshold), under the quarter a second band needs.
TEST(BandAngles, ScatteredCrushedParticlesMoveNeitherAnglesNorFlags) {
  const ConjugateBands single = bands_of({{-55.0}}, 0.03);
  ASSERT_EQ(single.bands.size(), 1u);
  EXPECT_NEAR(single.bands[0].angle_to_sigma1_deg, -55.0, 2.0);
  const ConjugateBands x = bands_of(cross, 0.03);
  expect_pair(x, 40.0);
  EXPECT_FALSE(x.neck_intact);
  const ConjugateBands v = bands_of(chevron, 0.03);
  expect_pair(v, 55.0);
  EXPECT_TRUE(v.neck_intact);
}
