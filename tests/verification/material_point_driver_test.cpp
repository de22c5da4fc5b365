// The material-point driver (foundation issue): lateral stress control, the elastic plane-strain
// modulus, and the crushing history of Tuffeau at σ_c = −4 MPa.
#include <gtest/gtest.h>

#include <cmath>

#include "crushband/material/damage.hpp"
#include "crushband/material/presets.hpp"
#include "crushband/verification/material_point_driver.hpp"

using namespace crushband;
using crushband::verification::PointRecord;

namespace {
scene::PointCase plane_strain(const char* rock, double confining, double strain, long steps) {
  scene::PointCase c;
  c.file = "test";
  c.model.parameters = *material::preset(rock);
  c.model.damage.model = scene::NonlocalModel::local;
  c.path = {scene::PathType::plane_strain_compression, strain, steps, confining, {}};
  return c;
}

std::vector<PointRecord> run(const scene::PointCase& c, bool bifurcation = false) {
  std::vector<PointRecord> out;
  verification::run_point_path(c, bifurcation, [&](const PointRecord& r) { out.push_back(r); });
  return out;
}
}  // namespace

TEST(PointDriver, PlaneStrainHoldsLateralStressAndElasticModulus) {
  const auto c = plane_strain("bentheim", -250e6, -0.004, 40);  // elastic: yield at ≈ 1.1 %
  const auto& p = c.model.parameters;
  const auto records = run(c);
  ASSERT_EQ(records.size(), 41u);
  for (const auto& r : records) {
    EXPECT_NEAR(r.state.stress(0, 0), -250e6, 1e-9 * std::abs(p.pc0));
    EXPECT_EQ(r.state.strain(2, 2), 0.0);
    EXPECT_FALSE(r.state.plastic);
  }
  // σ_xx fixed, ε_zz = 0: Δσ_yy = E/(1 − ν²)·Δε_yy, Δε_xx = −ν/(1 − ν)·Δε_yy.
  const auto& end = records.back().state;
  EXPECT_NEAR(end.stress(1, 1) + 250e6, p.E / (1 - p.nu * p.nu) * -0.004, 1e-9 * 250e6);
  EXPECT_NEAR(end.strain(0, 0), p.nu / (1 - p.nu) * 0.004, 1e-12);
}

TEST(PointDriver, TuffeauCrushingSoftensThenCompactionHardens) {
  // docs/model.md §2: |p_c| falls while d grows, and rises again by compaction once d saturates.
  const auto c = plane_strain("tuffeau", -4e6, -0.08, 1600);
  const auto& p = c.model.parameters;
  const auto records = run(c);
  std::size_t onset = 0, lowest = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!onset && records[i].state.damage > 0) onset = i;
    if (std::abs(records[i].state.pc) < std::abs(records[lowest].state.pc)) lowest = i;
    const auto& s = records[i].state;
    const double closed = p.pc0 * std::exp(-material::hardening_coefficient(p) * s.plastic_volumetric_strain) *
                          std::exp((material::degradation(p, c.model.options.degradation, s.damage) - 1) / p.lambda_d);
    EXPECT_NEAR(s.pc, closed, 1e-13 * std::abs(s.pc));
  }
  ASSERT_GT(onset, 0u);
  ASSERT_GT(lowest, onset);
  const auto& at_onset = records[onset - 1].state;
  const auto& low = records[lowest].state;
  const auto& end = records.back().state;
  std::printf("onset step %zu (eps_yy %.4f), lowest |pc| %.3f MPa at eps_yy %.4f with d %.3f; end |pc| %.3f MPa, d %.3f\n",
              onset, at_onset.strain(1, 1), -low.pc / 1e6, low.strain(1, 1), low.damage, -end.pc / 1e6, end.damage);
  EXPECT_LT(std::abs(low.pc), 0.8 * std::abs(at_onset.pc));  // crushing softened p_c
  EXPECT_GT(low.damage, at_onset.damage);
  EXPECT_GT(std::abs(end.pc), 1.1 * std::abs(low.pc));  // compaction hardening took over
  // d saturates: it grows far less over the last quarter than over the first quarter after onset.
  const std::size_t n = records.size(), q1 = onset + (n - onset) / 4;
  EXPECT_LT(end.damage - records[n - (n - onset) / 4].state.damage, 0.25 * (records[q1].state.damage - at_onset.damage));
}

TEST(PointDriver, BifurcationColumnTurnsNegativeAtDamageOnsetUnderTotalStrain) {
  auto c = plane_strain("tuffeau", -2.5e6, -0.01, 400);
  c.model.options.driver = material::DamageDriver::total;
  c.model.options.strain_reference = material::StrainReference::initial;
  const auto records = run(c, true);
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (records[i].state.damage > 0.0) {
      EXPECT_NEAR(records[i - 1].min_ratio, 1.0, 1e-9);
      EXPECT_LT(records[i].min_ratio, 0.0);
      return;
    }
  }
  FAIL() << "no damage";
}
