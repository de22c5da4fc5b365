#pragma once
// Scenes and helpers shared by the SPH solver tests (solver_test.cpp, patch_test.cpp).
#include <Eigen/Core>
#include <string>

#include "crushband/material/presets.hpp"
#include "crushband/sph/solver.hpp"

namespace crushband::sph::testing {

// A rectangular specimen of nx × ny particles of spacing Δ between bonded platens.
inline scene::Scene block(const std::string& rock, double delta, long nx, long ny, double confining) {
  scene::Scene s;
  s.file = "test_scene.toml";
  s.name = "test";
  s.text = "test scene " + rock;
  s.geometry.width = double(nx) * delta;
  s.geometry.height = double(ny) * delta;
  s.model.preset = rock;
  s.model.parameters = *material::preset(rock);
  s.loading = {confining, 1.0, 0.01, scene::PlatenContact::bonded};
  scene::SphSettings sph;
  sph.spacing = delta;
  sph.boundary_layers = 3;
  sph.output_interval = 0.001;
  s.sph = sph;
  return s;
}

// Elastic, no damage, no confinement: E = 1 GPa, ν = 0.25, ρ0 = 1000 kg/m³ (c_s = 1000 m/s).
inline scene::Scene elastic_block(long nx, long ny) {
  scene::Scene s = block("tuffeau", 1e-3, nx, ny, 0.0);
  s.model.parameters.E = 1e9;
  s.model.parameters.nu = 0.25;
  s.model.parameters.rho0 = 1000.0;
  s.model.options.plasticity = false;
  s.model.options.damage = false;
  s.model.damage.model = scene::NonlocalModel::none;
  return s;
}

// A free elastic 12 × 12 body whose velocity is prescribed before every step as v = field(x − c), c
// its centre: linear fields, so the kinematics (and with the kernel correction, L) are known.
template <class Field>
void prescribe(Solver& s, long steps, const Field& field) {
  const sph::Particles& p = s.particles();
  const Eigen::Vector2d centre(0.0, 0.5 * s.specimen().height);
  for (long k = 0; k < steps; ++k) {
    for (int i = 0; i < int(p.domain); ++i) s.velocities().col(i) = field(Eigen::Vector2d(p.x.col(i) - centre));
    s.step();
  }
}

// The domain particle nearest to the point.
inline int nearest(const sph::Particles& p, const Eigen::Vector2d& point) {
  int best = 0;
  for (int i = 0; i < int(p.domain); ++i)
    if ((p.x.col(i) - point).norm() < (p.x.col(best) - point).norm()) best = i;
  return best;
}

}  // namespace crushband::sph::testing
