#pragma once
// Band width (docs/model.md §7): ε_acc^p sampled along a vertical line across a horizontal band by
// kernel interpolation, a Gaussian a·exp(−(s − s0)²/(2σ²)) fitted to it, w = 2√(2 ln 2)·σ.
#include <filesystem>
#include <span>
#include <vector>

namespace crushband::verification {

struct GaussianFit {
  double amplitude = 0.0, centre = 0.0, sigma = 0.0;
  double fwhm = 0.0;      // 2√(2 ln 2)·σ
  double baseline = 0.0;    // the constant c of a fit with a baseline
  double rms_misfit = 0.0;  // of the fit, relative to the amplitude
  bool found = false;       // false without a positive peak, or when the fitted FWHM exceeds the line (flat profile)
  bool flat = false;        // plastic strain all along the line: a positive fit wider than the line, no band
};

// Least squares (Levenberg–Marquardt) from the sample maximum and its half-width; samples without
// a positive maximum give found = false. With `baseline`, a·exp(−(s − s0)²/(2σ²)) + c: diffuse
// plastic strain outside the band would otherwise widen the fitted band.
GaussianFit fit_gaussian(std::span<const double> s, std::span<const double> f, bool baseline = false);

// Shepard-normalised Wendland C2 interpolation of particle values (x, y, value) at the points
// (x0, s_k), s_k spaced `step` over [s_min, s_max].
std::vector<double> sample_vertical_line(std::span<const double> x, std::span<const double> y,
                                         std::span<const double> value, double h, double x0,
                                         std::span<const double> s);

struct BandSection {
  double x = 0.0;
  GaussianFit fit;            // docs/model.md §7
  GaussianFit with_baseline;  // the same profile fitted with a constant baseline
};

// The band across the vertical lines x ∈ xs of particles (x, y, ε_acc^p), sampled every Δ/4 over
// the height [0, height] by kernel interpolation with smoothing length h.
std::vector<BandSection> band_widths_of_particles(std::span<const double> x, std::span<const double> y,
                                                  std::span<const double> plastic_strain, double h,
                                                  double spacing, double height, std::span<const double> xs);

// The band across the vertical lines x ∈ xs at the end of a run in `run_dir` (its scene.toml and
// final_particles.csv of an SPH run, or final_cells.csv of an FEM run), sampled every Δ/4 (SPH,
// kernel interpolation with h = k_h Δ) or every element_size/4 (FEM, the value of the cell at the
// point) over the specimen height.
std::vector<BandSection> band_widths_of_run(const std::filesystem::path& run_dir, std::span<const double> xs);

// The fields at the end of a run of either solver, as band_pattern and conjugate_bands read them:
// an SPH run's particles (final_particles.csv) at its spacing Δ, or an FEM run's cell averages
// (final_cells.csv) at their centres, the element size as the spacing; with the specimen height
// and the SPH kernel radius h = k_h Δ (0 for the FEM) that the width fits need.
struct EndField {
  std::vector<double> x, y, damage, plastic_strain;
  double spacing = 0.0, height = 0.0, kernel_radius = 0.0;
  bool fem = false;
};
EndField end_field_of_run(const std::filesystem::path& run_dir);

// The value of the nearest cell centre at each (x0, s_k): point evaluation of cell data.
std::vector<double> sample_cells_on_vertical_line(std::span<const double> x, std::span<const double> y,
                                                  std::span<const double> value, double x0, std::span<const double> s);

}  // namespace crushband::verification
