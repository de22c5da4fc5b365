#pragma once
// The SPH solver of the plane-strain biaxial test (docs/model.md §3–4), and of the clamped plate
// benchmark: one class whose step() runs the phases of docs/model.md §3 in order. Particle data are
// kept as one array per quantity, domain particles first, then the dummy platen (or clamp)
// particles. Per metre of out-of-plane thickness.
#include <Eigen/Core>
#include <array>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "crushband/material/material_point.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/sph/kernel.hpp"
#include "crushband/sph/neighbour_list.hpp"
#include "crushband/sph/specimen.hpp"

namespace crushband::sph {

// A run that went unstable: the message names the step, the particle and the quantity.
class Instability : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Particles {
  Positions<2> x, v, a;                            // all particles
  std::vector<double> mass, rho, drho;             // all particles; dummies keep ρ
  std::vector<ParticleKind> kind;
  long domain = 0;                                 // particles [0, domain) are the specimen
  std::vector<material::Tensor2> stress;           // all; dummies: extrapolated from the domain
  Positions<2> dummy_velocity;  // dummies (column k − domain): the velocity L and Π_ij see (sph.dummy_velocity)
  std::vector<Eigen::Matrix2d> velocity_gradient;  // domain
  std::vector<material::State> state;              // domain
  std::vector<double> equivalent_strain;           // domain: local ε_eq of this step
  std::vector<double> nonlocal_strain;             // domain: ε̄_eq of this step
};

// The wall time one phase of step() has taken, summed over the steps (Solver::phase_times).
struct PhaseTime {
  std::string name;
  double seconds = 0.0;
};

// One row of the force curve (per metre of thickness; forces tension positive).
struct Measures {
  double axial_strain = 0.0;         // γ_a = platen displacement / initial height
  double axial_force = 0.0;          // y-force of the top platen on the specimen (= W·mean σ_yy)
  double bottom_force = 0.0;         // −y-force of the bottom platen on the specimen
  double axial_stress = 0.0;         // F/W
  double differential_stress = 0.0;  // q_d = σ_c − F/W, the paper's q
  double von_mises = 0.0;            // particle-averaged von Mises q
  double kinetic_energy = 0.0;
  double external_work = 0.0;        // work of the platen load beyond the confinement
  double internal_work = 0.0;        // ∫(σ − σ_c·1):ε̇ dV
  double viscous_work = 0.0;         // kinetic energy removed by the artificial viscosity (≥ 0)
  // The energy of the material (secant stress form, docs/model.md §3 "Energy"): with
  // Ψ = ½f(d)εᵉ:Cᵉ:εᵉ, W_el = ∫[Ψ − Ψ0 − σ_c tr(εᵉ − εᵉ0)] dV from the current state, and per-step
  // sums of D_p = ∫σ:Δεᵖ dV, D_d = ∫−∂Ψ/∂d·Δd dV (trapezoidal) and W_cp = ∫σ_c tr Δεᵖ dV (the
  // confinement's work on the plastic volume change): W_ext + W_cp ≈ ΔE_kin + W_visc + W_el + D_p + D_d.
  double elastic_energy = 0.0;
  double plastic_dissipation = 0.0;   // ≥ 0, nondecreasing
  double damage_dissipation = 0.0;    // ≥ 0, nondecreasing
  double confinement_plastic_work = 0.0;
  double quasi_static = 0.0;         // E_kin / W_ext (0 while W_ext ≤ 0)
  double ekin_over_work = 0.0;       // E_kin / (W_ext + W_cp), all the work put in (0 while ≤ 0)
  double max_damage = 0.0;
  double crushed_fraction = 0.0;     // of the specimen's particles, with d ≥ 0.5
  double tip_deflection = 0.0;       // the clamped plate: mean y of its free end column (0: a specimen)
};

class Solver {
 public:
  explicit Solver(const scene::Scene& scene);
  Solver(const scene::Scene& scene, Specimen specimen);

  void step();
  bool finished() const;  // the platen at final_strain, or the clamped plate at its end_time
  // Keeps the top platen where it is (a relaxation, or a specimen between fixed plates).
  void hold_platens() { platen_velocity_ = 0.0; }

  const scene::Scene& scene() const { return scene_; }
  const Particles& particles() const { return p_; }
  Positions<2>& velocities() { return p_.v; }  // initial velocity fields of oscillation studies
  const Specimen& specimen() const { return specimen_; }
  long step_count() const { return step_; }
  double time() const { return time_; }
  double time_step() const { return dt_; }
  double wave_speed() const { return wave_speed_; }
  double smoothing_length() const { return kernel_.h(); }
  long steps_to_finish() const;
  Measures measures() const;
  double crushed_fraction() const;  // share of the specimen's particles with d ≥ 0.5
  // The explicit gradient form (Eq. 33) multiplies the particle-scale checkerboard mode of the
  // initial lattice by 1 + l²λ_i (λ_i the Morris operator's value for it at particle i, about
  // −2.9/Δ² at k_h = 1.5): the smallest over the domain. Below 0 the step flips particle noise,
  // below −1 it amplifies it (the verification's stability suite). 1 for other models.
  double gradient_checkerboard_factor() const;
  // Wall time by phase of step(), in its order, since construction or reset_phase_times (not in a
  // checkpoint). The phases tile each step, so their sum is the time spent in step().
  std::vector<PhaseTime> phase_times() const;
  void reset_phase_times() { phase_seconds_.fill(0.0); }

  // Everything that determines the continuation, so a resumed run matches an uninterrupted one.
  void write_checkpoint(const std::filesystem::path& file) const;
  // A checkpoint that fails its checksums, holds non-finite values or belongs to another scene is
  // an io::FormatError that starts "corrupted checkpoint", and the solver is left as it was.
  void read_checkpoint(const std::filesystem::path& file);

 private:
  // The phases of one step (docs/model.md §3), in step()'s order; phase_names in solver.cpp.
  enum class Phase {
    neighbour_list, kernel_cache, dummy_particles, velocity_gradient, strain_increment, plastic_predictor,
    nonlocal_average, material_update, momentum, integration, platens, stability_check, energies_and_clock, count
  };
  // Runs one phase (a member function) and adds the wall time since the previous one ended to its timer.
  template <class Work>
  void timed(Phase phase, Work work);
  void update_neighbour_list();
  void cache_kernel();
  void extrapolate_to_dummies();
  void velocity_gradient_and_continuity();
  void increment_strain();
  void predict_equivalent_strain();
  void nonlocal_average();
  void update_material();
  void momentum();
  void add_artificial_stress();
  void integrate();
  void move_platens();
  void check_stability() const;
  void add_up_energies_and_advance();

  // The velocity particle k shows its neighbours in L and Π_ij: its own, or a dummy's dummy_velocity.
  Eigen::Vector2d seen_velocity(int k) const {
    return k < p_.domain ? Eigen::Vector2d(p_.v.col(k)) : Eigen::Vector2d(p_.dummy_velocity.col(k - p_.domain));
  }
  void restore_checkpoint(const std::filesystem::path& file);
  double stored_energy(const material::State& s) const;  // per unit volume

  scene::Scene scene_;
  material::Parameters parameters_;
  material::ModelOptions options_;
  Specimen specimen_;
  WendlandC2<2> kernel_;
  NeighbourList<2> neighbours_;
  Particles p_;
  double skin_ = 0.0, dt_ = 0.0, wave_speed_ = 0.0, gradient_length2_ = 0.0;
  double platen_velocity_ = 0.0;  // top platen, y
  bool implicit_driver_ = false;  // damage driven by the predicted εᵖ_n+1 (sph.plastic_driver)
  long step_ = 0;
  double time_ = 0.0, axial_strain_ = 0.0;
  double external_work_ = 0.0, internal_work_ = 0.0, viscous_work_ = 0.0;
  double plastic_dissipation_ = 0.0, damage_dissipation_ = 0.0, confinement_plastic_work_ = 0.0;
  // Per-particle scratch of one step, summed in a fixed order (deterministic with threads).
  std::vector<material::Tensor2> strain_new_;
  std::vector<double> volume_;
  std::vector<Eigen::Matrix2d> excess_;  // (σ − σ_c·1)/ρ², in-plane, every particle
  std::vector<Eigen::Matrix2d> artificial_stress_;  // R of every particle, with sph.artificial_stress > 0
  std::vector<double> top_force_, bottom_force_, internal_power_, viscous_power_;
  std::vector<double> plastic_dissipated_, damage_dissipated_, confinement_plastic_;  // of this step
  std::array<double, std::size_t(Phase::count)> phase_seconds_{};
  std::chrono::steady_clock::time_point phase_end_;  // when the last timed phase ended
};

}  // namespace crushband::sph
