#pragma once
// Continuum tangent and localisation analysis: docs/model.md §6 (Eqs. 43–46).
#include <vector>

#include "crushband/material/material_point.hpp"

namespace crushband::material {

// Rate tangent dσ = C:dε at a state under the loading of its last update: elastic, plastic
// (MCC, Eq. 46 with the damaged moduli throughout) and, where κ grew, the local damage terms
// (dd = d'(κ)·dε_eq with ε_eq of the driver's strain, and the crushing term of p_c).
Tangent continuum_tangent(const Parameters& p, const ModelOptions& o, const State& s);

// Band normal n = (−sin β, cos β, 0), β from the horizontal; A = n·C·n (Eq. 44).
Eigen::Matrix3d acoustic_tensor(const Tangent& c, double beta);

struct BifurcationSample {
  double beta = 0.0;   // radians
  double ratio = 0.0;  // det A / det Aᵉ
};

// det A/det Aᵉ at n_angles angles spanning [−90°, 90°]; Aᵉ from the damaged elastic moduli.
std::vector<BifurcationSample> bifurcation_scan(const Parameters& p, const ModelOptions& o,
                                                const State& s, int n_angles);
// Minimum over β (scan at 0.5°, then golden-section refinement); of two mirror minima ±β the
// one with β ≥ 0 is reported.
BifurcationSample bifurcation_minimum(const Parameters& p, const ModelOptions& o, const State& s);

}  // namespace crushband::material
