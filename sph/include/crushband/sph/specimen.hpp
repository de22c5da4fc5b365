#pragma once
// Lattice particles of a plane-strain specimen (docs/model.md §3): a square lattice of spacing Δ,
// centred on x = 0 with the bottom face at y = 0, the V-notches cut out, and dummy platen layers
// filling the kernel support below and above.
#include <Eigen/Core>
#include <vector>

#include "crushband/scene/scene.hpp"

namespace crushband::sph {

enum class ParticleKind : unsigned char { domain, bottom_platen, top_platen };

struct Specimen {
  Eigen::Matrix2Xd positions;
  std::vector<ParticleKind> kind;
  double spacing = 0.0;
  double width = 0.0, height = 0.0;  // represented size: columns·Δ and rows·Δ
  long domain_count = 0;
};

Specimen generate_specimen(const scene::Geometry& geometry, double spacing, long boundary_layers);

}  // namespace crushband::sph
