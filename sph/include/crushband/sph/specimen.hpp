#pragma once
// Lattice particles of a plane-strain specimen (docs/model.md §3): a square lattice of spacing Δ,
// centred on x = 0 with the bottom face at y = 0, the V-notches cut out, and dummy platen layers
// filling the kernel support below and above. Or the clamped plate of Gray et al. (2001).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "crushband/scene/scene.hpp"

namespace crushband::sph {

// clamp: the fixed dummies of the clamped plate (docs/model.md §3).
enum class ParticleKind : unsigned char { domain, bottom_platen, top_platen, clamp };

struct Specimen {
  Eigen::Matrix2Xd positions;
  std::vector<ParticleKind> kind;
  double spacing = 0.0;
  double width = 0.0, height = 0.0;  // represented size: columns·Δ and rows·Δ
  long domain_count = 0;
  Eigen::AlignedBox2d region;  // a domain particle outside it stops the run (it has blown up)
  std::vector<int> tip;        // the clamped plate's free end column (its deflection is measured)
};

Specimen generate_specimen(const scene::Geometry& geometry, double spacing, long boundary_layers);

// The clamped plate on a square lattice of spacing Δ, cell-centred so that it represents its
// length and thickness exactly: the free part on x ∈ (0, L), the clamped part on x ∈ (−L_c, 0),
// centred on y = 0; then `layers` of clamp dummies above and below the clamped part and behind its
// end, as PySPH's oscillating_plate.py lays out its wall.
Specimen generate_plate(const scene::Plate& plate, double spacing, long layers);

// The clamped plate's first bending mode (Gray et al. 2001; PySPH's oscillating_plate.py), x from
// the clamp's face: v_y(x) = v_tip [M (cos kx − cosh kx) − N (sin kx − sinh kx)]/Q, kL = 1.875,
// M = sin kL + sinh kL, N = cos kL + cosh kL, Q = 2(cos kL sinh kL − sin kL cosh kL), so that
// v_y(L) = v_tip; 0 in the clamp (x ≤ 0).
double first_bending_mode_velocity(double x, double length, double tip_speed);

// The specimen or the plate of a scene's geometry.
Specimen generate_particles(const scene::Geometry& geometry, double spacing, long layers);

}  // namespace crushband::sph
