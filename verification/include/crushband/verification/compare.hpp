#pragma once
// Two force curves side by side (SPH against FEM, or two settings of one solver): the peaks of
// the differential stress q_d, the strains at the peaks, and the RMS distance of the curves over
// their common strain range.
#include <filesystem>
#include <string>
#include <vector>

namespace crushband::verification {

struct Curve {
  std::vector<double> strain, stress;  // γ_a (increasing) and q_d [Pa]
};

// The axial_strain and differential_stress columns of a curve.csv (SPH or FEM run).
Curve read_curve(const std::filesystem::path& csv);

struct CurveComparison {
  double peak_a = 0.0, peak_b = 0.0, strain_at_peak_a = 0.0, strain_at_peak_b = 0.0;
  double relative_peak_difference = 0.0;  // (peak_a − peak_b)/peak_b
  double rms_distance = 0.0;              // √(mean of (q_a − q_b)² over the common range) [Pa]
  double common_from = 0.0, common_to = 0.0;
};

// Linear interpolation of both curves on 2000 points of the common strain range.
CurveComparison compare_curves(const Curve& a, const Curve& b);

// Both curves in one PNG (gnuplot), q_d in MPa against γ_a in %.
void plot_curves(const std::filesystem::path& png, const std::filesystem::path& a, const std::string& label_a,
                 const std::filesystem::path& b, const std::string& label_b);

}  // namespace crushband::verification
