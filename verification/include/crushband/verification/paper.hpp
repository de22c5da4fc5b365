#pragma once
// The paper's figures that the suites compare with, read from cases/paper/figures.toml: the one place in
// the project that holds them (each group with the paper's section and figure).
#include <filesystem>
#include <string>
#include <vector>

namespace crushband::verification {

struct PaperSource {
  std::string section, figure;
};

struct PaperFigures {
  struct {
    PaperSource source;
    std::vector<double> delta_mm, k_h, particles, band_width_mm;
  } bentheim_resolution;
  struct {
    PaperSource source;
    std::vector<double> l_over_delta, band_width_mm;
  } bentheim_length_scale;
  struct {
    PaperSource source;
    std::vector<double> theta;
    std::vector<std::string> pattern;
  } bentheim_grading_index;
  struct {
    PaperSource source;
    std::vector<double> confining_MPa, angle_to_sigma1_deg;
    double experiment_mean_angle_to_sigma1_deg = 0.0;
  } berea_band_angles;
  struct {
    PaperSource source;
    double beta_2p5_before_yield_deg = 0.0, beta_2p5_at_yield_deg = 0.0, beta_2p5_later_deg = 0.0,
           beta_4p0_before_yield_deg = 0.0;
  } tuffeau_bifurcation;
  struct {
    PaperSource source;
    double band_angle_deg = 0.0, first_band_pct = 0.0, second_band_pct = 0.0, q_minimum_pct = 0.0;
  } tuffeau_bands_2p5;
  struct {
    PaperSource source;
    double first_band_pct = 0.0, band_angle_initial_deg = 0.0;
  } tuffeau_bands_4p0;
  struct {
    PaperSource source;
    std::vector<double> confining_MPa;
    std::vector<std::string> mode;
  } tuffeau_modes;
};

// Every key is required and checked (finite, in range; arrays of one group of equal length); an
// unknown key is an error, so a typo cannot drop a figure. Errors are scene::InputError naming
// the file and the key.
PaperFigures load_paper(const std::filesystem::path& file);
// The shipped file in a cases folder: CASES/paper/figures.toml.
inline std::filesystem::path paper_figures_file(const std::filesystem::path& cases) {
  return cases / "paper" / "figures.toml";
}

}  // namespace crushband::verification
