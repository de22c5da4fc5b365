#pragma once
// The order of a particle set, as the SPH sums see it (issue: chains in the crushed band): at
// particle i, the gradient of unity Σ_j V_j ∇_iW_ij (zero on a regular lattice and for any set
// whose kernel sums are exact) and the Shepard sum Σ_j V_j W_ij (one for a set whose volumes tile
// the plane; the self term j = i included). Both are measured with the solver's Wendland C2.
#include <span>
#include <vector>

namespace crushband::verification {

struct KernelSums {
  double gradient = 0.0;  // |Σ_j V_j ∇_iW_ij|·h: dimensionless
  double shepard = 0.0;   // Σ_j V_j W_ij
};

// The sums at the particles `at` (indices into x, y) over all particles (x, y, volume).
std::vector<KernelSums> kernel_sums(std::span<const double> x, std::span<const double> y,
                                    std::span<const double> volume, double h, std::span<const std::size_t> at);

// Means and maxima over a set of particles.
struct OrderSummary {
  std::size_t particles = 0;
  double mean_gradient = 0.0, max_gradient = 0.0;
  double mean_shepard_error = 0.0, max_shepard_error = 0.0;  // |1 − Σ_j V_j W_ij|
};
OrderSummary summarise(std::span<const KernelSums> sums);

}  // namespace crushband::verification
