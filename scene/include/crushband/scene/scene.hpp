#pragma once
// The scene both solvers read (cases/README.md, "Scenes"): geometry, material, loading, nonlocal
// model, optional heterogeneity, and one section per solver for its discretisation.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "crushband/scene/material_input.hpp"

namespace crushband::scene {

struct Notch {
  double height = 0.0;  // opening of the V at the surface [m]
  double depth = 0.0;   // from the lateral surface to the tip [m]
};

// The oscillating plate of Gray, Monaghan & Swift (2001): a cantilever of `length` beyond its
// clamp and `thickness`, whose first `clamp_length` is held between clamp particles (an SPH-only
// benchmark, [geometry] kind = "clamped_plate").
struct Plate {
  double length = 0.0, thickness = 0.0, clamp_length = 0.0;  // [m]
};

struct Geometry {
  double width = 0.0, height = 0.0;  // [m], the specimen's
  std::optional<Notch> notch;        // one V-notch on each side at mid-height
  std::optional<Plate> plate;        // set for kind = "clamped_plate" (then no specimen)
};

enum class PlatenContact { bonded, frictionless };

struct Loading {
  double confining = 0.0;     // σ_c [Pa], ≤ 0
  double platen_speed = 0.0;  // [m/s], the laboratory speed before any time scaling
  double final_strain = 0.0;  // γ_a at the end, > 0 (shortening)
  PlatenContact contact = PlatenContact::bonded;
  // The clamped plate instead has no platen: it starts in its first bending mode with this speed
  // at the tip, and the run ends at end_time.
  double tip_speed = 0.0;  // [m/s]
  double end_time = 0.0;   // [s]
};

struct Heterogeneity {
  double relative_sd = 0.0;  // SD of p_c0 over its mean
  std::uint64_t seed = 0;
};

// The velocity the dummy platen particles show the specimen in the velocity gradient and the artificial
// viscosity (docs/model.md §3): their platen's, or mirrored about it (Adami, Hu & Adams 2012).
enum class DummyVelocity { platen, mirrored };

// Which plastic strain drives damage (damage.driver = "plastic") within a step (docs/model.md §3,
// §5): εᵖ_n of the step before, or εᵖ_n+1 (the SPH predicts it at d_n, the FEM takes its iterate's).
enum class PlasticDriver { lagged, implicit };

struct SphSettings {
  double spacing = 0.0;        // Δ [m]
  double kh = 1.5;             // h = k_h Δ
  double courant = 0.1;        // C0 in Δt = C0 h / c_s
  long boundary_layers = 0;    // dummy layers per platen, ≥ ⌈2 k_h⌉
  double speed_scale = 1.0;    // platen speed multiplier (time scaling)
  double density_scale = 1.0;  // mass/density multiplier (time scaling)
  double output_interval = 0.0;  // γ_a between snapshots (the clamped plate: seconds)
  double output_crushed_interval = 0.0;  // growth of the crushed fraction that adds a snapshot; 0: none
  double viscosity_alpha = 0.2, viscosity_beta = 0.4;  // Monaghan α_π, β_π
  bool kernel_correction = false;  // gradient correction at free surfaces (docs/model.md §3)
  DummyVelocity dummy_velocity = DummyVelocity::platen;
  double artificial_stress = 0.0;  // ε of Monaghan's (2000) artificial stress; 0: off (docs/model.md §3)
  PlasticDriver plastic_driver = PlasticDriver::lagged;
};

enum class PathControl { displacement, dissipation, neck };
// The FEM's problem: quasi-static equilibrium, or the dynamic one the SPH solves (inertia with the
// SPH's time scaling), integrated implicitly by generalized-α (docs/model.md §5).
enum class FemDynamics { quasi_static, implicit };
// The linear solver of each Newton iteration (docs/model.md §5): MUMPS's LU through PETSc,
// UMFPACK's LU (one process only), or PETSc's GMRES preconditioned by Hypre's BoomerAMG (to
// linear_tolerance).
enum class LinearSolver { mumps, umfpack, gmres_amg };

struct FemSettings {
  double element_size = 0.0;   // [m]
  long degree_displacement = 2, degree_nonlocal = 1;
  std::optional<double> neck_element_size;  // refinement between the notch tips
  double initial_step = 0.0, min_step = 0.0;  // as increments of γ_a
  double newton_tolerance = 1e-8;
  long max_iterations = 25;
  double viscous_time = 0.0;   // τ of the viscous damage regularisation [s]; 0: rate-independent
  PathControl control = PathControl::displacement;  // how the path is followed once damage grows
  FemDynamics dynamics = FemDynamics::quasi_static;
  double spectral_radius = 0.8;  // ρ∞ of generalized-α, in [0, 1]: 1 keeps every frequency, 0 damps the highest at once
  PlasticDriver plastic_driver = PlasticDriver::implicit;
  LinearSolver linear_solver = LinearSolver::mumps;
  double linear_tolerance = 1e-10;  // GMRES's residual relative to the right-hand side's
};

struct OutputSettings {
  std::filesystem::path directory;  // empty: out/<name>
  bool figures = true;
};

struct Scene {
  std::filesystem::path file;
  std::string name;  // default: the file's stem
  Geometry geometry;
  MaterialModel model;
  Loading loading;
  std::optional<Heterogeneity> heterogeneity;
  std::optional<SphSettings> sph;
  std::optional<FemSettings> fem;
  OutputSettings output;
  std::string text;  // the file as read, stored with every output
};

// Limits checked before any solver allocates: particles (SPH) or elements (FEM) across the
// narrower side of the specimen, particles or dofs in all, and the estimated memory.
inline constexpr double min_particles_across = 10.0;
inline constexpr double min_elements_across = 4.0;
inline constexpr double min_particles_across_plate = 4.0;  // across the clamped plate's thickness
inline constexpr double max_discretisation_size = 2e7;
inline constexpr double max_memory_fraction = 0.9;

// The scene of a file, with `overrides` ("table.key=value", TOML values) applied over it before
// validation; the stored text is then the resulting document, so every output records them.
Scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides = {});

// Whether the scene text stored with a run describes the run `s` asks of one solver: the same
// document, whatever its layout and comments; an SPH run ignores [fem] (a change of FEM mesh or
// integrator keeps the SPH runs of a study), the FEM reads [sph]'s spacing, scales and output
// interval, but not its output_crushed_interval.
bool same_run_scene(const std::string& stored, const Scene& s, bool fem);

// What [sph] output_interval divides into the run: final_strain, or the clamped plate's end_time.
inline double run_extent(const Scene& s) { return s.geometry.plate ? s.loading.end_time : s.loading.final_strain; }

// Inside the V-notch whose opening spans the notch height at the lateral surface, centred at
// `mid`, with its tip `depth` inside; `inward` is the distance from the nearest lateral surface.
bool in_notch(const Notch& n, double inward, double y, double mid);

// p_c0 of n material points in their order: the preset's value, or drawn from the scene's
// normal field (SD relative to the mean) with its recorded seed.
std::vector<double> preconsolidation_field(const Scene& scene, std::size_t n);
// p_c0 of the material point named by `point` (the FEM: its cell's key and its quadrature point),
// drawn from the same normal field with a generator seeded by the recorded seed and `point`
// alone, so that it does not depend on the order in which the points are visited.
double preconsolidation_at(const Scene& scene, const std::vector<std::uint32_t>& point);

// l² of the gradient model: from damage.l or damage.l_over_delta × spacing, by default
// A2 = 5h²/36 of the 2D Wendland kernel (docs/model.md §3), so SPH and FEM share one length.
double gradient_length_squared(const DamageSettings& d, double spacing, double h);

}  // namespace crushband::scene
