#pragma once
// The FEM reference (docs/model.md §5): quasi-static plane strain with the implicit gradient model
// ε̄ − l²∇²ε̄ = ε_eq in Ω, ∇ε̄·n = 0 on Γ, solved monolithically for (u, ε̄) with deal.II.
// deal.II stays behind this header.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "crushband/scene/scene.hpp"

namespace crushband::fem {

// Forces per metre of thickness, tension positive, as in the SPH curve.
struct Measures {
  double axial_strain = 0.0;         // γ_a = −u_y(top)/H
  double axial_force = 0.0;          // y-force of the top platen on the specimen (reaction)
  double bottom_force = 0.0;         // −y-force of the bottom platen on the specimen
  double face_force = 0.0;           // ∫ σ_yy dx over the top face (cell averages of σ_yy)
  // (1/H)∫(σ_yy − σ_c) dΩ + σ_c W: the reaction tested with v = (0, y/H), which lies in the
  // displacement space, so it equals axial_force in every converged state.
  double volume_force = 0.0;
  double axial_stress = 0.0;         // F/W
  double differential_stress = 0.0;  // q_d = σ_c − F/W
  double von_mises = 0.0;            // volume-averaged von Mises q
  double max_damage = 0.0;
  // Energies [J/m] (docs/model.md §3, "Energy"): W_ext + W_cp = E_kin + W_el + D_p + D_d, plus the
  // integrator's numerical dissipation in dynamics (ρ∞ < 1).
  double kinetic_energy = 0.0;            // ½ vᵀMv (0 when quasi-static)
  double external_work = 0.0;             // of the platen load beyond the confinement, W_ext
  double elastic_energy = 0.0;            // W_el, stored beyond the confinement
  double plastic_dissipation = 0.0;       // D_p
  double damage_dissipation = 0.0;        // D_d
  double confinement_plastic_work = 0.0;  // W_cp, of σ_c on the plastic volume change
  double time = 0.0;                      // of the dynamic problem [s] (0 when quasi-static)
};

// The state of one cell (averaged over its quadrature points) at its centre.
struct CellSample {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;  // centre and extent in x and y
  double accumulated_plastic_strain = 0.0, damage = 0.0, pc = 0.0, kappa = 0.0;
};

struct NewtonReport {
  bool converged = false;
  int iterations = 0;
  std::vector<double> residuals;           // ‖R_u‖ relative to the step's first, per iteration
  std::vector<double> nonlocal_residuals;  // ‖R_ε̄‖ likewise
  std::string failure;            // why it did not converge
  int line_search_cuts = 0;       // halvings of the Newton step, over the iterations
};

// Wall time of one phase of a run (deal.II's TimerOutput).
struct PhaseTime {
  std::string name;
  unsigned long calls = 0;
  double seconds = 0.0;
};

// Hooks for verification problems the scene format does not describe.
struct Customisation {
  std::function<double(double x, double y)> stiffness_scale;  // E(x) = scale·E
  // Random interior-vertex shift, as a fraction of the cell size (deal.II's distort_random, seed 7;
  // on N processes each moves its own vertices, so the realisation depends on the partition).
  double mesh_distortion = 0.0;
};

class GradientDamageSolver {
 public:
  explicit GradientDamageSolver(const scene::Scene& scene, Customisation custom = {});
  ~GradientDamageSolver();
  GradientDamageSolver(const GradientDamageSolver&) = delete;
  GradientDamageSolver& operator=(const GradientDamageSolver&) = delete;

  // Newton from the committed state to the top platen at u_y = top_displacement (negative
  // shortens), over the time dt of the viscous damage regularisation.
  NewtonReport solve(double top_displacement, double dt);
  // Path following through snap-back (Gutiérrez 2004; Verhoosel, Remmers & Gutiérrez 2009): the
  // platen displacement becomes an unknown and the step dissipates `released` [J/m] (see
  // step_dissipation).
  NewtonReport solve_dissipation(double released, double dt);
  // Indirect displacement control (de Borst 1987): the shortening across the neck,
  // u_y(below) − u_y(above) at x = 0, ± the notch height about mid-height (± 0.4 H without
  // notches), takes the given value; λ follows.
  NewtonReport solve_neck(double shortening, double dt);
  double neck_shortening() const;  // of the committed state
  double platen_displacement() const;  // of the current iterate
  // Energy the iterate dissipates beyond the committed state: platen and confinement work minus
  // the change of stored elastic energy [J/m]. Zero in elastic steps, loading or unloading.
  double step_dissipation() const;
  void commit();  // the converged iterate becomes the history (docs/model.md §5: only converged steps)
  void reject();  // back to the committed solution
  // The committed state (solution, reactions, quadrature-point history, cell by cell under its
  // CellId) as a boost archive, and back into a solver of the same scene; restoring one of another
  // mesh throws std::invalid_argument. On N processes every one must call it, and the first one's
  // archive holds every cell (the others' none), which any number of processes restores.
  std::string committed_state() const;
  void restore_committed_state(const std::string& archive);

  // The processes of the run (mpirun -np N; 1 without it), the first of which writes the outputs.
  // Every public call but dofs(), cells(), width(), height(), time() and the phase times is
  // collective: all processes make it, in the same order.
  unsigned processes() const;
  bool first_process() const;
  bool on_any_process(bool flag) const;        // flag of any process, on all
  int largest_on_processes(int value) const;   // the largest value, on all

  Measures measures() const;
  double nonlocal_strain_at(double x, double y) const;  // ε̄ (ε_eq for local models)
  double accumulated_plastic_strain_at(double x, double y) const;  // cell value around (x, y)
  double damage_at(double x, double y) const;
  std::vector<CellSample> cell_samples() const;  // every cell on every process, in CellId order
  // A state field of the output (damage, kappa, pc, eps_acc_p, stress_xx/yy/zz/xy) projected to
  // the nodes of a continuous Q1 field (L2), as the VTU files carry it: the nodes this process
  // owns (all of them on one).
  std::vector<double> nodal_field(const std::string& name) const;
  std::size_t dofs() const;   // of the whole mesh
  std::size_t cells() const;  // of the whole mesh
  double width() const;
  double height() const;
  // Σ dt of the committed steps [s], the clock of the viscous damage regularisation.
  double time() const;
  // Wall time since construction by phase: setup, assembly, factorisation (the LU's numeric
  // factorisation), solve (its back-substitution), constraints, the caller's phases given to timed() (output,
  // figures); then the material update, the part of assembly in the quadrature-point updates
  // (summed over the assembly threads), and "other", the time outside all phases.
  std::vector<PhaseTime> phase_times() const;
  std::string phase_table() const;  // TimerOutput's summary table and the material update's line
  void timed(const std::string& phase, const std::function<void()>& work) const;
  // Snapshot `index` of the fields into `folder`, collectively: solution_<index>.vtu on one
  // process; on N, each process's cells in solution_<index>.<rank>.vtu and their index
  // solution_<index>.pvtu (ParaView's parallel VTU). Returns the file a pvd lists. The VTUs carry
  // the physical time (VTK's TIME field data) and the units of u and the stresses; a write that
  // fails on any process throws on all.
  std::string write_snapshot(const std::filesystem::path& folder, std::size_t index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where a load path stands between two committed steps: with the solver's committed state, all
// that continuing it needs.
struct LoadPathState {
  double strain = 0.0;     // γ_a of the committed state
  double step_size = 0.0;  // the next displacement step
  double dt = 0.0;         // of the viscous regularisation, kept by the path controls
  // Once damage grows, [fem] control may take over from the platen displacement with an
  // increment per step (released energy or neck shortening).
  scene::PathControl mode = scene::PathControl::displacement;
  double increment = 0.0, first_increment = 0.0;
  int easy_steps = 0;  // consecutive steps of at most easy_step_iterations Newton iterations
  long steps = 0, newton_iterations = 0, cuts = 0;
};

// The start of a path from the solver's committed state: a step of [fem] initial_step.
LoadPathState load_path_start(const GradientDamageSolver& solver, const scene::Scene& scene);

struct LoadPathResult {
  bool completed = false;
  std::string diagnostic;  // why it stopped short
};

// A converged step this cheap counts as easy. After a Tuffeau crushing snap Newton takes 5–7
// iterations at any step from 6e-7 to 3e-5 of γ_a (measured at 1 and 2 mm), so a threshold of 4
// never grew the step again; 8 is a third of the default [fem] max_iterations = 25.
inline constexpr int easy_step_iterations = 8;

// Drives the top platen from `state` to γ_a = target (negative: tension) in load steps of [fem]
// initial_step, halved on a Newton failure down to min_step, grown by 1.5 after three easy steps
// (≤ easy_step_iterations), updating `state` step by step. on_step(report, γ_a, Δγ_a) runs after every
// converged step, with `state` ready for the next one; returning false stops the path there
// (Ctrl-C).
LoadPathResult follow_load_path(GradientDamageSolver& solver, const scene::Scene& scene, double target,
                                LoadPathState& state,
                                const std::function<bool(const NewtonReport&, double, double)>& on_step,
                                bool verbose = false);

// Threads for assembly (deal.II's WorkStream) of each process; 0: the cores this process may run
// on (its affinity: mpirun binds each process to one core, or to a socket), at most the node's
// cores shared among the run's processes on it. Returns the threads set.
unsigned set_threads(int threads);

struct RunOptions {
  std::filesystem::path out;
  bool figures = true;
  std::string version;
  int threads = 0;       // 0: all
  bool verbose = false;  // the Newton residual history of every load step on stderr
  bool resume = false;   // continue from out/checkpoint (see checkpoint.hpp)
  bool overwrite = false;  // clear a folder that holds an earlier run (never one that holds other files)
  std::string commit;      // git commit of the build, in summary.json
};

struct RunSummary {
  std::size_t dofs = 0, cells = 0;
  long steps = 0, newton_iterations = 0, cuts = 0;
  double wall_seconds = 0.0, final_strain = 0.0;
  double peak_differential_stress = 0.0, strain_at_peak = 0.0;
  double max_ekin_over_wext = 0.0, max_ekin_over_work = 0.0;  // largest E_kin/W_ext, E_kin/(W_ext + W_cp)
  bool stopped = false;      // at the minimum load step
  unsigned processes = 1;
  bool first_process = true;  // which reports the run (the others return the same figures)
  // Ctrl-C or SIGTERM (signal_number): the curve, a last VTU and the checkpoint are written.
  bool interrupted = false;
  int signal_number = 0;
  std::string diagnostic;
  std::vector<PhaseTime> phases;  // of this invocation (a resumed run counts from its resume)
  std::string phase_table;
};

// Load steps of [fem] initial_step, halved on a Newton failure down to min_step (then the run
// stops with a diagnostic, keeping the curve), grown by 1.5 after easy steps. The checkpoint is
// written at every VTU output and at the end, finished or interrupted.
RunSummary run(const scene::Scene& scene, const RunOptions& options);

}  // namespace crushband::fem
