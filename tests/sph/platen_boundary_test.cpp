// The dummy platen particles (docs/model.md §3): the velocity they show the specimen
// (sph.dummy_velocity, "platen" or mirrored after Adami, Hu & Adams 2012, Eq. 23), and the energy an
// elastic oscillation between fixed platens keeps with the mirrored one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "crushband/sph/solver.hpp"
#include "solver_support.hpp"

using namespace crushband;
using sph::Solver;
using namespace sph::testing;

namespace {

// The fixed-fixed axial mode v_y = v0 sin(π y/H) of an inviscid elastic 8 × 24 block between held
// bonded platens, over 10 periods 2H/c_s: the least and the largest E_kin + W_int over its start,
// step by step (W_ext = 0, so both should stay 1 up to the time step's drift).
struct EnergyRange {
  double least = 1.0, largest = 1.0;
};
EnergyRange energy_range(scene::DummyVelocity dummy_velocity) {
  scene::Scene sc = elastic_block(8, 24);
  sc.sph->viscosity_alpha = sc.sph->viscosity_beta = 0.0;
  sc.sph->dummy_velocity = dummy_velocity;
  Solver s(sc);
  s.hold_platens();
  const double H = s.specimen().height;
  for (int i = 0; i < int(s.particles().domain); ++i)
    s.velocities()(1, i) = 0.05 * std::sin(std::numbers::pi * s.particles().x(1, i) / H);
  auto energy = [&] { return s.measures().kinetic_energy + s.measures().internal_work; };
  const double initial = energy();
  EnergyRange range;
  const long steps = long(10 * 2 * H / s.wave_speed() / s.time_step());
  for (long k = 0; k < steps; ++k) {
    s.step();
    range.least = std::min(range.least, energy() / initial);
    range.largest = std::max(range.largest, energy() / initial);
  }
  return range;
}

}  // namespace

// Between fixed platens W_ext = 0, so an inviscid elastic oscillation should keep E_kin + W_int, up to
// the time step's drift (< 1e-2 over 10 periods on the free body, Solver.ElasticOscillationEnergy;
// 0.995 to 1.005 here with the dummies held at σ_c·1, measured by hand). With the platen's velocity
// the extrapolated dummy stress works on the velocity jump to the platen: measured 0.190 to 1.000
// (81 % lost). Mirrored, the velocity interpolated across the face is the platen's and the loss
// goes, but the Shepard velocity ṽ is not each pair's mirror image, so the dummies still work:
// measured 0.992 to 1.257 (a gain, not converging at 16 × 48: up to 1.34). Bounds: twice the
// measured loss (0.98), a third above the measured gain (1.35).
TEST(PlatenBoundary, MirroredDummyVelocityBoundsTheEnergyOfAnOscillationBetweenFixedPlatens) {
  const EnergyRange platen = energy_range(scene::DummyVelocity::platen);
  const EnergyRange mirrored = energy_range(scene::DummyVelocity::mirrored);
  std::printf("E_kin + W_int over 10 periods, of its start: %.4f to %.4f with the platen's velocity, "
              "%.4f to %.4f mirrored\n", platen.least, platen.largest, mirrored.least, mirrored.largest);
  EXPECT_GT(mirrored.least, 0.98);
  EXPECT_LT(mirrored.largest, 1.35);
}

// A uniform specimen velocity v has the Shepard average v at every dummy (Σ w v/Σ w, to round-off:
// a few ε|v|, bound 1e-14|v|), so a mirrored dummy shows 2u_w − v: bonded, both components; frictionless,
// where u_w,x is the domain's lateral velocity v_x, the lateral one stays v_x. A dummy without domain
// neighbours shows u_w. With "platen", every dummy shows u_w (its own velocity).
TEST(PlatenBoundary, MirroredDummyVelocityOfAUniformFieldIsTwiceThePlatenVelocityMinusIt) {
  const Eigen::Vector2d v(0.3, -0.2);
  for (auto contact : {scene::PlatenContact::bonded, scene::PlatenContact::frictionless}) {
    for (auto option : {scene::DummyVelocity::platen, scene::DummyVelocity::mirrored}) {
      scene::Scene sc = elastic_block(12, 12);
      sc.loading.contact = contact;
      sc.sph->dummy_velocity = option;
      sc.sph->kh = 1.4;  // the third dummy layer clearly outside the support (see below)
      Solver s(sc);
      const double H = s.specimen().height;
      prescribe(s, 1, [&](const Eigen::Vector2d&) { return v; });
      const sph::Particles& p = s.particles();
      double error = 0.0;
      int mirrored_count = 0;
      for (int k = int(p.domain); k < int(p.x.cols()); ++k) {
        // Layers 0.5Δ, 1.5Δ, 2.5Δ beyond the face, 1Δ, 2Δ, 3Δ from the first specimen row: the third
        // lies beyond the support 2h = 2.8Δ.
        const double beyond = std::abs(p.x(1, k) - 0.5 * H) - 0.5 * H;
        const bool has_domain_neighbour = beyond < 2.0 * sc.sph->spacing;
        const bool slides = contact == scene::PlatenContact::frictionless && has_domain_neighbour;
        const Eigen::Vector2d platen(slides ? v.x() : 0.0,
                                     p.kind[k] == sph::ParticleKind::top_platen ? -sc.loading.platen_speed : 0.0);
        const bool mirror = option == scene::DummyVelocity::mirrored && has_domain_neighbour;
        const Eigen::Vector2d expected = mirror ? Eigen::Vector2d(2.0 * platen - v) : platen;
        error = std::max(error, (p.dummy_velocity.col(k - p.domain) - expected).norm() / v.norm());
        mirrored_count += mirror;
      }
      std::printf("%s, %s: max |u_d - expected| = %.2e |v| (%d dummies mirrored)\n",
                  contact == scene::PlatenContact::bonded ? "bonded" : "frictionless",
                  option == scene::DummyVelocity::mirrored ? "mirrored" : "platen", error, mirrored_count);
      EXPECT_LT(error, 1e-14);
    }
  }
}
