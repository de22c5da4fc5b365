// Curve comparison: peaks, strains at the peaks and the RMS distance over the common range, on
// curves with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "crushband/verification/compare.hpp"

using namespace crushband::verification;

TEST(Compare, OffsetCurvesHaveTheOffsetAsRmsDistance) {
  Curve a, b;
  for (int k = 0; k <= 200; ++k) {
    const double g = 0.02 * k / 200.0;
    a.strain.push_back(g);
    a.stress.push_back(150e6 * std::sin(std::numbers::pi * g / 0.02));  // peak 150 MPa at 1 %
  }
  for (int k = 0; k <= 77; ++k) {  // another grid, a shorter range, 5 MPa higher
    const double g = 0.002 + 0.015 * k / 77.0;
    b.strain.push_back(g);
    b.stress.push_back(150e6 * std::sin(std::numbers::pi * g / 0.02) + 5e6);
  }
  const CurveComparison c = compare_curves(a, b);
  EXPECT_NEAR(c.peak_a, 150e6, 1e-6);
  EXPECT_NEAR(c.strain_at_peak_a, 0.01, 1e-12);
  EXPECT_NEAR(c.strain_at_peak_b, 0.01, 0.015 / 77.0);
  EXPECT_NEAR(c.relative_peak_difference, 150.0 / 155.0 - 1.0, 1e-4);
  EXPECT_DOUBLE_EQ(c.common_from, 0.002);
  EXPECT_DOUBLE_EQ(c.common_to, 0.017);
  EXPECT_NEAR(c.rms_distance, 5e6, 0.01 * 5e6);  // linear interpolation of the sine: 1 % at these grids
}

TEST(Compare, CurvesWithoutACommonRangeAreRejected) {
  const Curve a{{0.0, 0.01}, {0.0, 1.0}}, b{{0.02, 0.03}, {0.0, 1.0}};
  EXPECT_THROW(compare_curves(a, b), std::runtime_error);
}
