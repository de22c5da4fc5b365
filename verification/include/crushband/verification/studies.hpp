#pragma once
// Solver runs of the studies (resolution, length scale, readings, trade-off, SPH against FEM):
// a shipped scene with overrides, run once into <runs>/<tag> and reused while its scene text is
// unchanged, so a study that was stopped continues where it was. And the measures the studies
// score a run by: band widths (docs/model.md §7), the strain of the first band and the pattern.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "crushband/verification/band_width.hpp"
#include "crushband/verification/suites.hpp"

namespace crushband::verification {

struct StudyCase {
  std::string tag;                     // the run's directory name
  std::filesystem::path scene;         // relative to SuiteOptions::cases
  std::vector<std::string> overrides;  // KEY=VALUE
  bool fem = false;                    // the deal.II reference instead of SPH
};

struct CaseResult {
  StudyCase study;
  std::filesystem::path dir;
  bool reused = false;
  double wall_seconds = 0.0, peak = 0.0, strain_at_peak = 0.0, final_strain = 0.0;
  long steps = 0, size = 0;        // SPH steps and particles, or FEM load steps and dofs
  double max_quasi_static = 0.0;   // SPH: largest E_kin/W_ext at an output
  bool stopped = false;            // FEM: at the minimum load step
  std::vector<BandSection> bands;  // at x = −6, 0, +6 mm
  double mean_width = 0.0;         // mean FWHM of the sections with a band; 0 without any
};

// The scene with the study's overrides, then the options' (final strain, SPH speed scale, --set).
std::vector<std::string> case_overrides(const StudyCase& c, const SuiteOptions& o);
// The run's folder in the cache: <runs>/<tag><the study settings>.
std::filesystem::path run_dir(const StudyCase& c, const SuiteOptions& o);
// The finished run of the cache folder, else the run made here (resumed from its checkpoint when
// it was interrupted). Its measures are read from the folder's summary.json whoever made it (this
// process, `crushband verify --jobs` or a line of `--plan` run by hand).
CaseResult run_case(const StudyCase& c, const SuiteOptions& o);
// The finished run of the cache folder, or none: nothing is run (`verify paper --collect`).
std::optional<CaseResult> finished_case(const StudyCase& c, const SuiteOptions& o);

// One solver run of a study: the case under the options the study makes it with.
struct StudyRun {
  StudyCase study;
  SuiteOptions options;
};
// The runs of a suite, in the order it makes them (none for the analytic suites).
std::vector<StudyRun> study_runs(const std::string& suite, const SuiteOptions& o);
// The runs of the paper's Bentheim studies, in the paper's order: Δ at fixed h (integral damage),
// and l/Δ of the gradient model. Their tags are shared, so a run of one study serves the other.
std::vector<StudyCase> resolution_cases(const SuiteOptions& o);
std::vector<StudyCase> length_scale_cases(const SuiteOptions& o);

// The runs of `verify paper` (docs/outputs.md), each once, and the options its tier makes them
// with: "full" the scenes as shipped, "quick" sph.C0 = 0.5 and speed_scale 2000 (10× fewer steps)
// unless the options set them.
std::vector<StudyCase> paper_cases(const SuiteOptions& o);
SuiteOptions paper_tier_options(const SuiteOptions& o);

// The `crushband run|fem` arguments (without the program) that make the run as run_case would:
// SCENE --out DIR --set ... (with --overwrite when the folder holds another run), or --resume DIR
// for an interrupted one; empty when the cache holds it finished.
std::vector<std::string> run_command(const StudyRun& run);

// γ_a of the first curve row whose crushed fraction (d ≥ 0.5) reaches `fraction`; −1 if none.
double first_band_strain(const std::filesystem::path& curve_csv, double fraction = 0.01);

// The pattern of the crushed particles (d ≥ 0.5) at the end of a run: the direction β from the
// horizontal (0 … 89°, either sign) of the straight strip of width 4Δ that holds most of them
// (ties: the one they fill most tightly), scanned in 1° steps; the mode it names:
//   "no band" (under 0.5 % crushed), "whole specimen crushed" (over 60 %),
//   "horizontal compaction band" (β < 15°), "shear-enhanced compaction band" (15° ≤ β < 50°),
//   "steep shear band" (β ≥ 50°).
// The band has crossed the specimen (`crosses_specimen`) when the strip's crushed particles reach
// within 2Δ of both side faces (the smallest and largest x of all particles) or, for a band steeper
// than the specimen's diagonal, of both platens (the smallest and largest y).
struct BandPattern {
  double crushed_fraction = 0.0;
  double angle_deg = 0.0;      // β of the best strip
  double concentration = 0.0;  // share of the crushed particles inside it
  double offset = 0.0;         // mean position of its particles along the normal (−sin β, cos β) [m]
  bool crosses_specimen = false;
  std::string mode;
};
BandPattern band_pattern(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                         double spacing);

// The pattern of an SPH run's first snapshot (particles.h5) at which the band has crossed the
// specimen, or none. The paper's Tuffeau modes (§4.3, Fig. 14) and its −2.5 MPa angle (Fig. 10)
// are those of the bands as they "propagate across the entire width of the sample"; after that
// the compaction zones spread towards the platens (§4.3, on Fig. 12), and at 4 % both solvers
// have crushed the whole specimen, so the end field reads another stage of the test.
std::optional<BandPattern> crossing_pattern(const std::filesystem::path& run_dir);
// The mode a run reads when crossing_pattern finds none.
inline constexpr const char* no_crossing_mode = "no band crosses the specimen";

// γ_a of an SPH run's first snapshot whose specimen holds two straight bands (conjugate_bands in
// band_angles.hpp: the second outside the first's crushed zone, at least a quarter its size), or
// −1. The paper's second −2.5 MPa band (§4.3, Fig. 10) starts at 1.11 %, 0.02 % after the first.
double second_band_strain(const std::filesystem::path& run_dir);

// The paper's mode names (cases/paper/figures.toml: tuffeau.modes, bentheim.grading_index) in
// band_pattern's words; a band "in" or "through the neck" is horizontal.
std::string mode_category(const std::string& paper_mode);

}  // namespace crushband::verification
