// The deal.II side of the FEM reference, in the phases of deal.II's step-44: setup (mesh, dofs,
// history), assemble (residual and consistent tangent of the coupled system), solve ([fem]
// linear_solver: MUMPS, UMFPACK, or GMRES with BoomerAMG), output. Equation numbers refer to
// docs/model.md §5.
//
// On N MPI processes (mpirun) the work is shared as in deal.II's step-40: the mesh is a
// parallel::distributed::Triangulation (p4est), of which a process holds its own cells, one
// layer of ghost cells around them and a coarse rest; it numbers the dofs of its cells (its
// locally owned dofs, contiguous), keeps the quadrature history of its cells only, assembles
// them into the rows of PETSc's distributed matrix (each process owns those of its dofs), which
// MUMPS factorises across the processes. The vectors of the Newton loop are distributed (deal.II's
// LinearAlgebra::distributed::Vector) over the owned dofs, with the ghost values of the dofs
// of the process's cells (its locally relevant dofs) where the cells read them. Every scalar
// the Newton loop branches on (norms, the line search's merit, the path constraint) is summed
// over the processes with the same bits on all, so they all take the same branch.
#include "crushband/fem/gradient_damage.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
// The library instantiates distribute_local_to_global for its own pairs of matrix and vector;
// ours (PETSc's matrix, deal.II's distributed vector) is instantiated here.
#include <deal.II/lac/affine_constraints.templates.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/array.hpp>
#include <boost/serialization/array_wrapper.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sched.h>
#include <set>
#include <sstream>
#include <stdexcept>

#include "crushband/material/damage.hpp"
#include "crushband/material/energy.hpp"
#include "crushband/material/material_point.hpp"
#include "crushband/scene/input.hpp"
#include "parallel_runtime.hpp"
#include "tangent_factorisation.hpp"

// A quadrature point's history for the checkpoint: every member, bit for bit (binary archive).
namespace boost::serialization {
template <class Archive>
void serialize(Archive& archive, crushband::material::State& s, const unsigned /*version*/) {
  for (auto* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress, &s.initial_elastic_strain})
    archive & make_array(t->data(), std::size_t(t->size()));
  archive & s.kappa & s.damage & s.pc & s.plastic_volumetric_strain & s.accumulated_plastic_strain & s.plastic &
      s.damage_growing;
}
}  // namespace boost::serialization

namespace crushband::fem {

using namespace dealii;
using material::Mandel;
using material::Tensor2;

namespace {

constexpr types::boundary_id free_surface = 0, bottom = 1, top = 2;

// Distributed over the processes' owned dofs, with ghost values of their cells' other dofs.
using DistributedVector = LinearAlgebra::distributed::Vector<double>;
// A cell whatever the partition (deal.II's CellId in binary: coarse cell, level, children).
using CellKey = std::array<unsigned, 4>;

const scene::FemSettings& fem_settings(const scene::Scene& s) {
  if (!s.fem) throw scene::InputError(s.file.string() + ": the FEM solver needs a [fem] section");
  return *s.fem;
}

// The 3×3 strain of plane strain from the 2D symmetric gradient (ε_zz = 0).
Tensor2 embed(const SymmetricTensor<2, 2>& e) {
  Tensor2 t = Tensor2::Zero();
  t(0, 0) = e[0][0];
  t(1, 1) = e[1][1];
  t(0, 1) = t(1, 0) = e[0][1];
  return t;
}

bool in_notch(const scene::Geometry& g, const Point<2>& c) {
  return g.notch && scene::in_notch(*g.notch, 0.5 * g.width - std::abs(c[0]), c[1], 0.5 * g.height);
}

// A quadrature point's history (step-44's PointHistory): the committed state, the Newton
// iterate's, the point's E scale (Customisation::stiffness_scale) and its weight JxW (small
// strain: the reference geometry).
struct PointHistory {
  material::State committed, iterate;
  double stiffness_scale = 1.0;
  double weight = 0.0;
  void commit() { committed = iterate; }
  void reject() { iterate = committed; }
};

}  // namespace

struct GradientDamageSolver::Impl : private RuntimeStarted {
  // What a point, a cell and a Newton iterate carry between the phases; first the material update
  // at one point with the derivatives the coupled tangent needs.
  struct PointResult {
    material::Update update;
    double source = 0.0;
    Mandel dsource_dstrain = Mandel::Zero();  // ∂ε_eq/∂ε (Mandel, so contraction is a dot product)
    double dsource_dnonlocal = 0.0;
    Mandel dstress_dnonlocal = Mandel::Zero();
  };

  // What one quadrature point gives R and K before the shape functions (docs/model.md §5): the
  // stress of R_u, generalized-α's (1 − α_f)(σ_n+1 − σ_c·1) + α_f(σ_n − σ_c·1) in dynamics, and
  // the inertia ρ((1 − α_m)a_n+1 + α_m a_n) with its derivative; the reactions take σ_n+1 and
  // ρ a_n+1, the state at t_n+1.
  struct PointTerms {
    PointResult r;
    Mandel stress = Mandel::Zero(), reaction_stress = Mandel::Zero();
    double force_weight = 1.0;  // ∂(stress of R_u)/∂σ_n+1 = 1 − α_f
    Tensor<1, 2> inertia, reaction_inertia;
    double mass_coefficient = 0.0;  // ρ(1 − α_m)/(β Δt²) = ∂inertia/∂u
    Mandel elastic_strain = Mandel::Zero(), dissipation_rate = Mandel::Zero();
  };

  // Per assembly thread (step-44's ScratchData): FEValues, the fields at the cell's points and the
  // shape functions at the current point.
  struct ScratchData {
    FEValues<2> values;
    std::vector<SymmetricTensor<2, 2>> strains;
    std::vector<double> nonlocal_values;
    std::vector<Tensor<1, 2>> nonlocal_gradients, inertia, accelerations;
    std::vector<Mandel> B;                // sym∇φ_i embedded in 3×3 (Mandel) of the u shapes
    std::vector<Tensor<1, 2>> N, grad_w;  // φ_i of u; ∇w_i of ε̄
    std::vector<double> w;                // w_i of ε̄
    ScratchData(const FiniteElement<2>& fe, const Quadrature<2>& q)
        : values(fe, q, update_values | update_gradients | update_JxW_values),
          strains(q.size()),
          nonlocal_values(q.size()),
          nonlocal_gradients(q.size()),
          inertia(q.size()),
          accelerations(q.size()),
          B(fe.n_dofs_per_cell(), Mandel::Zero()),
          N(fe.n_dofs_per_cell()),
          grad_w(fe.n_dofs_per_cell()),
          w(fe.n_dofs_per_cell(), 0.0) {}
    ScratchData(const ScratchData& o) : ScratchData(o.values.get_fe(), o.values.get_quadrature()) {}
  };

  // One cell's contribution (step-44's PerTaskData): −R and K, the reactions' part, and why the
  // material update failed, if it did.
  struct PerTaskData {
    FullMatrix<double> matrix;
    Vector<double> rhs, reaction, dissipation_gradient;
    std::vector<types::global_dof_index> indices;
    std::vector<double> w;  // the top platen's indicator at the cell's dofs
    bool failed = false;
    material::UpdateStatus status = material::UpdateStatus::ok;
    Point<2> where;
    double material_seconds = 0.0;  // of the cell's point updates
    explicit PerTaskData(unsigned n) : matrix(n, n), rhs(n), reaction(n), dissipation_gradient(n), indices(n), w(n) {}
  };

  // The Newton residual of an iterate and its convergence, shared by the Newton loops: ‖R_u‖ and
  // ‖R_ε̄‖ over the free dofs (different units), each against its reference of the step.
  struct Convergence {
    double u = 0.0, nonlocal = 0.0;              // of the iterate
    double reference_u = 1.0, reference_nonlocal = 1.0;
    double merit() const { return std::hypot(u / reference_u, nonlocal / reference_nonlocal); }
    bool finite() const { return std::isfinite(u) && std::isfinite(nonlocal); }
    bool within(double tolerance) const { return u <= tolerance * reference_u && nonlocal <= tolerance * reference_nonlocal; }
    void record(NewtonReport& report, int iteration) const {
      report.residuals.push_back(u / reference_u);
      report.nonlocal_residuals.push_back(nonlocal / reference_nonlocal);
      report.iterations = iteration;
    }
  };

  Impl(const scene::Scene& s, Customisation c);  // reads the scene, then makes the mesh and the system

  // What the Newton loop needs of a dof this process owns (owned_dof, by its place in owned_dofs).
  struct OwnedDof {
    bool nonlocal = false, uy = false;        // ε̄, or u_y
    bool top_y = false, bottom_y = false;     // u_y on a platen, for the reactions
    bool constrained = false;                 // by the increment's constraints
    bool platen = false;                      // constrained by a platen, not by a hanging node
    double support_y = 0.0;                   // y of its support point, for the predictor
  };

  // Setup (step-44's make_grid, system_setup, setup_qph)
  void make_mesh();                    // the block minus the notches, boundary ids, refined at the neck
  void setup_system();                 // the five parts below, in this order
  void setup_dofs_and_constraints();   // owned and relevant dofs, hanging nodes, the platens' increment constraints
  void setup_matrices();               // sparsity patterns, the tangent and the solver's vectors
  void setup_projection();             // the Q1 dofs and mass matrix of the L2 projection for output
  void setup_dof_maps();               // what each owned dof is; the neck gauge; u and ε̄ shapes
  void setup_quadrature_history();     // σ0, p_c0, the E scale and JxW at every point
  // The dof of `component` at the vertex nearest `target` (of the bottom face only, if asked),
  // the same on every process: ties go to the smaller x, then y.
  types::global_dof_index nearest_vertex_dof(const Point<2>& target, unsigned component, bool bottom_only) const;
  template <class F>
  void for_each_point(F&& f) const;    // every PointHistory of this process, in active-cell/q order
  bool owned(const typename Triangulation<2>::active_cell_iterator& cell) const;  // by this process

  // Reductions over the processes (identity on one): the sum arrives with the same bits on every
  // process (summed on the first, then broadcast; MPI's Allreduce does not promise that).
  void sum_over_ranks(double* values, std::size_t n) const;
  double max_over_ranks(double value) const;
  double dot(const DistributedVector& a, const DistributedVector& b) const;  // a·b, summed so
  double gauge(const DistributedVector& v) const;  // v(neck_below) − v(neck_above) on every process
  // Whether `failure` (a diagnostic, empty when none) is set on any process; if so, the first
  // failing process's on all.
  bool failed_on_any_rank(std::string& failure) const;
  // The value of the first process that has one, on all; nullopt when none has.
  std::optional<double> from_first_holder(const std::optional<double>& value) const;
  // What f gives of the cell holding (x, y) and the point in its reference cell, on every
  // process, from the one that owns the cell (owned_cell_around); invalid_argument outside the mesh.
  using CellPoint = std::pair<typename Triangulation<2>::active_cell_iterator, Point<2>>;
  double value_at(double x, double y, const std::function<double(const CellPoint&)>& f) const;
  // The average over its points (cell_average) of the cell around (x, y), on every process.
  double cell_value_at(double x, double y, const std::function<double(const material::State&)>& f) const;
  // constraints.distribute(v) and the ghost values of v updated: collective.
  static void distribute(const AffineConstraints<double>& constraints, DistributedVector& v);

  // Material at a quadrature point
  material::Parameters parameters_at(const PointHistory& point) const;  // the parameters, E scaled
  double relaxed(double nonlocal, double kappa_n, double& slope) const;  // κ's input, viscous regularisation
  PointResult evaluate_point(const PointHistory& point, const Tensor2& strain,
                             double nonlocal_field) const;  // the update at (ε, ε̄), its derivatives
  PointTerms point_terms(const PointHistory& point, const ScratchData& s, unsigned q) const;  // for R and K

  // Assembly (step-44's assemble_system, assemble_system_one_cell, copy_local_to_global_K)
  bool assemble(std::string& failure);  // R and K at the iterate; false when a material update fails
  bool assembled_on_all_ranks(bool failed, std::string& failure);  // the processes' residuals summed
  void iterate_kinematics();            // a_n+1 and the inertia of the iterate (dynamics)
  void assemble_one_cell(const typename DoFHandler<2>::active_cell_iterator& cell, ScratchData& s,
                         PerTaskData& c);                 // material update and −R, K of one cell
  void fields_at_points(ScratchData& s) const;            // ε, ε̄, ∇ε̄ and inertia at the cell's points
  void shape_functions_at(ScratchData& s, unsigned q) const;  // B_i, φ_i, w_i, ∇w_i at point q
  void add_displacement_rows(const PointTerms& t, const ScratchData& s, double JxW,
                             PerTaskData& c) const;       // −R_u, K_uu, K_uē
  void add_nonlocal_rows(const PointTerms& t, const ScratchData& s, unsigned q, double JxW,
                         PerTaskData& c) const;           // −R_ε̄, K_ēu, K_ēē
  void copy_local_to_global(const PerTaskData& c, bool& failed, std::string& failure);  // both systems
  void add_platen_derivatives(const PerTaskData& c);  // K_full·w and K_fullᵀ·w (path controls)

  // Newton under displacement control (step-44's solve_nonlinear_timestep)
  NewtonReport newton(double uy);             // one load (or time) step to the platen at uy
  void apply_platen_displacement(double uy);  // the predictor and the platens' values
  bool line_search(const DistributedVector& step, Convergence& c, NewtonReport& report);  // backtracking
  Convergence residual_norms() const;         // ‖R_u‖, ‖R_ε̄‖ of the free dofs
  bool factorise(NewtonReport& report);       // of the tangent, by [fem] linear_solver
  bool solve_increment(DistributedVector& x, NewtonReport& report);  // K⁻¹x, constrained dofs set

  // Path controls: the platen displacement an unknown, one scalar constraint
  NewtonReport newton_constrained(bool dissipation, double target);  // dissipation or neck control
  bool bordered_step(bool dissipation, double g, double F0, double F, double& lambda,
                     NewtonReport& report);              // one bordered correction of (a, λ)
  double dissipation_of_iterate(double F0, double F) const;  // energy dissipated since the commit

  // Commit (step-44's update_qph_incremental, at the end of a step)
  void commit();                                         // the iterate becomes the committed state
  void commit_step();                                    // the step's energies; v and a (dynamics)
  void reject();                                         // back to the committed state
  // The checkpoint's cells, from every process (the whole mesh on the first, empty elsewhere):
  // each cell's key, the values at its dofs of the committed solution, reactions, v and a, and
  // the committed states of its points, in the order of the keys.
  struct CheckpointCells {
    std::vector<CellKey> keys;
    std::vector<double> dof_values;       // 4 × dofs per cell, per cell
    std::vector<material::State> states;  // points per cell, per cell
    template <class Archive>
    void serialize(Archive& archive, const unsigned /*version*/) { archive & keys & dof_values & states; }
  };
  CheckpointCells checkpoint_cells() const;
  // The vectors a checkpoint keeps at each cell's dofs: the committed solution, reactions, v, a.
  template <class Self>
  static auto checkpointed_vectors(Self& self) {
    return std::array{&self.committed_solution, &self.committed_full_residual, &self.velocity, &self.acceleration};
  }
  void restore_cells(const CheckpointCells& cells);  // this process's cells, committed and iterate

  // Output (step-44's output_results) and sampling
  // L2 projection to Q1, with ghost values on this process's nodes.
  PETScWrappers::MPI::Vector project(const std::function<double(const material::State&)>& f) const;
  static const std::vector<std::pair<std::string, std::function<double(const material::State&)>>>&
  output_fields();  // the projected fields' names and values
  double kinetic_energy() const;  // ½ vᵀMv = ½ ∫ρ|v|², summed over the processes
  double cell_average(const typename Triangulation<2>::active_cell_iterator& cell,
                      const std::function<double(const material::State&)>& f) const;  // over its points
  // The cell holding (x, y) and the point in its reference cell, if this process owns that cell.
  std::optional<CellPoint> owned_cell_around(double x, double y) const;

  // The data, grouped by what they serve.

  // CPU and wall time by phase, from the solver's construction on (docs/outputs.md); the material
  // update runs inside the assembly threads, so it is summed there instead (material_seconds).
  mutable std::ostringstream timer_text;
  mutable TimerOutput timer{timer_text, TimerOutput::never, TimerOutput::cpu_and_wall_times_grouped};
  const std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  double material_seconds = 0.0;
  unsigned long material_updates = 0;

  scene::Scene scene;
  const scene::FemSettings& settings;
  // The processes: this one's rank and their number (1 without mpirun).
  const MPI_Comm communicator = MPI_COMM_WORLD;
  unsigned rank = 0, n_ranks = 1;
  // What the path control needs assembled besides the tangent: the unconstrained tangent (both
  // controls that make the platen displacement an unknown) and the dissipation's derivative.
  const bool path_controlled = settings.control != scene::PathControl::displacement;
  const bool dissipation_controlled = settings.control == scene::PathControl::dissipation;
  // Implicit dynamics (docs/model.md §5): M ä + f_int(u) = 0 with the SPH run's mass and platen
  // speed, integrated by generalized-α (Chung & Hulbert 1993) with the internal force at
  // t_n+1−α_f taken as (1 − α_f) f_int(u_n+1) + α_f f_int(u_n), so the material is updated at
  // t_n+1 only (the ε̄ equation has no inertia and holds at t_n+1).
  struct GeneralizedAlpha {
    double alpha_m, alpha_f, gamma, beta;
    explicit GeneralizedAlpha(double rho_infinity)
        : alpha_m((2.0 * rho_infinity - 1.0) / (rho_infinity + 1.0)),
          alpha_f(rho_infinity / (rho_infinity + 1.0)),
          gamma(0.5 - alpha_m + alpha_f),
          beta(0.25 * (1.0 - alpha_m + alpha_f) * (1.0 - alpha_m + alpha_f)) {}
  };
  const bool dynamic = settings.dynamics == scene::FemDynamics::implicit;
  const GeneralizedAlpha integrator{settings.spectral_radius};
  material::Parameters parameters;
  material::ModelOptions options;
  scene::NonlocalModel model;
  bool gradient;  // the ε̄ field exists
  double l2 = 0.0;
  Customisation custom;

  parallel::distributed::Triangulation<2> triangulation{communicator};
  FESystem<2> fe;
  DoFHandler<2> dof_handler;
  QGauss<2> quadrature;
  QGauss<1> face_quadrature;
  const FEValuesExtractors::Vector displacement{0};
  const FEValuesExtractors::Scalar nonlocal{2};

  // The dofs this process owns (its rows of the matrix and of the vectors) and those of its cells.
  IndexSet owned_dofs, relevant_dofs;
  std::vector<OwnedDof> owned_dof;
  AffineConstraints<double> hanging, increment_constraints;  // on the relevant dofs
  // The tangent, PETSc's, with the rows of owned_dofs on this process (which its own cells and
  // the other processes' add to), and its factorisation by [fem] linear_solver, what depends on
  // the pattern alone kept for the run.
  PETScWrappers::MPI::SparseMatrix tangent;
  std::unique_ptr<TangentFactorisation> factorisation;
  // The indicator w of the top platen's u_y dofs, and the unconstrained tangent's K_full·w
  // (∂R/∂λ) and K_fullᵀ·w (∂F/∂a), assembled for the path controls.
  DistributedVector top_indicator, platen_column, platen_row;
  // The neck gauge: u_y dofs above and below the notches (over 80 % of the height without them).
  types::global_dof_index neck_above = 0, neck_below = 0;
  DistributedVector solution, committed_solution, residual, full_residual, committed_full_residual;
  DistributedVector dissipation_gradient;  // ∂(σ_c V − Ψ)/∂a, for the dissipation control
  DistributedVector increment;             // of a Newton iteration

  // Continuous Q1 field for the L2 projection of quadrature-point data to nodes (output).
  FE_Q<2> projection_fe{1};
  DoFHandler<2> projection_dofs;
  IndexSet projection_owned, projection_relevant;
  AffineConstraints<double> projection_constraints;
  PETScWrappers::MPI::SparseMatrix projection_mass;

  // Quadrature-point history (step-44): a PointHistory at every point of every active cell, and
  // each cell's points taken from the storage once, by active_cell_index: get_data() allocates a
  // vector and looks the cell up by id, and asked on every cell of every iteration it made the
  // assembly ~3 % slower (bentheim_notched at 1 mm).
  CellDataStorage<typename Triangulation<2>::cell_iterator, PointHistory> quadrature_history;
  std::vector<std::vector<std::shared_ptr<PointHistory>>> cell_history;
  double top_displacement = 0.0, committed_top_displacement = 0.0, dt = 0.0;
  double time = 0.0;  // Σ dt of the committed steps

  // Dynamics: ρ0 × [sph] density_scale, the platen at platen_speed × [sph] speed_scale (the SPH
  // run's values), the committed v_n and a_n, the iterate's a_n+1 and inertia.
  double density = 0.0, platen_velocity = 0.0;
  double step_time = 0.0, dynamic_time = 0.0;  // Δt of the step, Σ Δt committed [s]
  DistributedVector velocity, acceleration, iterate_acceleration, inertia_field;
  std::vector<unsigned> u_shapes, nonlocal_shapes;  // the cell's shape functions of u and of ε̄
  // Work and dissipation summed over the committed steps [J/m] (energy.hpp, docs/model.md §3).
  struct EnergySums {
    double external = 0.0, plastic = 0.0, damage = 0.0, confinement = 0.0;
  } energy;
  DistributedVector line_start;  // the iterate a line search starts from
  std::array<DistributedVector, 2> bordered;  // the bordered Newton's x1, x2
};
GradientDamageSolver::Impl::Impl(const scene::Scene& s, Customisation c)
    : scene(s),
      settings(fem_settings(s)),
      parameters(s.model.parameters),
      options(s.model.options),
      model(s.model.damage.model),
      // The integral form is solved as its second-order approximation, the implicit gradient
      // model with l² = A2 (docs/model.md §5): both read the same scene.
      gradient(s.model.options.damage && (s.model.damage.model == scene::NonlocalModel::gradient ||
                                          s.model.damage.model == scene::NonlocalModel::integral)),
      custom(std::move(c)),
      fe(FE_Q<2>(unsigned(settings.degree_displacement)), 2,
         gradient ? static_cast<const FiniteElement<2>&>(FE_Q<2>(unsigned(settings.degree_nonlocal)))
                  : static_cast<const FiniteElement<2>&>(FE_Nothing<2>()),
         1),
      quadrature(unsigned(settings.degree_displacement) + 1),
      face_quadrature(unsigned(settings.degree_displacement) + 1) {
  if (model == scene::NonlocalModel::integral && (s.model.damage.length || s.model.damage.length_over_spacing))
    throw scene::InputError(s.file.string() +
                            ": keys 'damage.l'/'damage.l_over_delta' belong to the gradient model; the integral "
                            "model's length is the kernel's (l² = A2 = 5h²/36)");
  // Same default length as the SPH run: h = k_h Δ of [sph], or 1.5 × the element size.
  const double spacing = s.sph ? s.sph->spacing : settings.element_size;
  l2 = scene::gradient_length_squared(s.model.damage, spacing, s.sph ? s.sph->kh * spacing : 1.5 * spacing);
  density = parameters.rho0 * (s.sph ? s.sph->density_scale : 1.0);
  platen_velocity = s.loading.platen_speed * (s.sph ? s.sph->speed_scale : 1.0);
  TimerOutput::Scope phase(timer, "setup");
  rank = Utilities::MPI::this_mpi_process(communicator);
  n_ranks = Utilities::MPI::n_mpi_processes(communicator);
  if (n_ranks > 1 && settings.linear_solver == scene::LinearSolver::umfpack)
    throw scene::InputError(s.file.string() + ": key 'fem.linear_solver' = \"umfpack\" runs on one process, this run has " +
                            std::to_string(n_ranks) + ": use \"mumps\" or \"gmres_amg\"");
  make_mesh();
  setup_system();
}


// The coarse mesh (the block less the cells in the notches) with its boundary ids, which its
// refinements inherit, then refined to the neck's element size. Every process flags its own
// cells by the same rule, so the mesh is that of one process whatever their number.
void GradientDamageSolver::Impl::make_mesh() {
  const scene::Geometry& g = scene.geometry;
  const unsigned nx = std::max(1u, unsigned(std::lround(g.width / settings.element_size)));
  const unsigned ny = std::max(1u, unsigned(std::lround(g.height / settings.element_size)));
  Triangulation<2> block;
  GridGenerator::subdivided_hyper_rectangle(block, {nx, ny}, Point<2>(-0.5 * g.width, 0.0),
                                            Point<2>(0.5 * g.width, g.height));
  std::set<Triangulation<2>::active_cell_iterator> notch;
  for (const auto& cell : block.active_cell_iterators())
    if (in_notch(g, cell->center())) notch.insert(cell);
  Triangulation<2> coarse;
  if (notch.empty()) coarse.copy_triangulation(block);
  else GridGenerator::create_triangulation_with_removed_cells(block, notch, coarse);
  for (const auto& face : coarse.active_face_iterators())
    if (face->at_boundary()) {
      const double y = face->center()[1];
      face->set_boundary_id(std::abs(y) < 1e-9 * g.height                ? bottom
                            : std::abs(y - g.height) < 1e-9 * g.height ? top
                                                                         : free_surface);
    }
  triangulation.copy_triangulation(coarse);
  if (settings.neck_element_size && g.notch)
    while (true) {
      bool refined = false;
      for (const auto& cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned() && std::abs(cell->center()[1] - 0.5 * g.height) < g.notch->height &&
            cell->extent_in_direction(0) > *settings.neck_element_size * (1 + 1e-9)) {
          cell->set_refine_flag();
          refined = true;
        }
      if (!Utilities::MPI::logical_or(refined, communicator)) break;
      triangulation.execute_coarsening_and_refinement();
    }
  if (custom.mesh_distortion > 0.0) GridTools::distort_random(custom.mesh_distortion, triangulation, true, 7);
}

void GradientDamageSolver::Impl::setup_system() {
  setup_dofs_and_constraints();
  setup_matrices();
  setup_projection();
  setup_dof_maps();
  setup_quadrature_history();
}

void GradientDamageSolver::Impl::setup_dofs_and_constraints() {
  dof_handler.reinit(triangulation);
  dof_handler.distribute_dofs(fe);
  owned_dofs = dof_handler.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);
  hanging.clear();
  hanging.reinit(relevant_dofs);
  DoFTools::make_hanging_node_constraints(dof_handler, hanging);
  hanging.close();

  // Platen constraints on the increment: bottom fixed, top displaced; frictionless platens
  // constrain only u_y, with u_x pinned at one bottom vertex against rigid translation.
  increment_constraints.clear();
  increment_constraints.reinit(relevant_dofs);
  increment_constraints.merge(hanging);
  const bool bonded = scene.loading.contact == scene::PlatenContact::bonded;
  const ComponentMask all = fe.component_mask(displacement);
  const ComponentMask y_only = fe.component_mask(FEValuesExtractors::Scalar(1));
  Functions::ZeroFunction<2> zero(3);
  for (types::boundary_id b : {bottom, top})
    VectorTools::interpolate_boundary_values(dof_handler, b, zero, increment_constraints, bonded ? all : y_only);
  if (!bonded) {
    const auto x_pin = nearest_vertex_dof(Point<2>(0.0, 0.0), 0, true);
    if (relevant_dofs.is_element(x_pin) && !increment_constraints.is_constrained(x_pin))
      increment_constraints.add_line(x_pin);
  }
  increment_constraints.close();
}

// The tangent's rows of this process are preallocated with the columns of all cells that touch
// them, its own and the other processes' (step-40's distribute_sparsity_pattern).
void GradientDamageSolver::Impl::setup_matrices() {
  DynamicSparsityPattern dsp(relevant_dofs);
  DoFTools::make_sparsity_pattern(dof_handler, dsp, increment_constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_dofs, communicator, relevant_dofs);
  tangent.reinit(owned_dofs, owned_dofs, dsp, communicator);
  factorisation = make_tangent_factorisation(settings, communicator);
  for (auto* v : {&solution, &committed_solution, &residual, &full_residual, &committed_full_residual,
                  &dissipation_gradient, &increment, &velocity, &acceleration, &iterate_acceleration, &inertia_field,
                  &line_start, &top_indicator, &platen_column, &platen_row, &bordered[0], &bordered[1]})
    v->reinit(owned_dofs, relevant_dofs, communicator);
}

void GradientDamageSolver::Impl::setup_projection() {
  projection_dofs.reinit(triangulation);
  projection_dofs.distribute_dofs(projection_fe);
  projection_owned = projection_dofs.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(projection_dofs, projection_relevant);
  projection_constraints.clear();
  projection_constraints.reinit(projection_relevant);
  DoFTools::make_hanging_node_constraints(projection_dofs, projection_constraints);
  projection_constraints.close();
  DynamicSparsityPattern p(projection_relevant);
  DoFTools::make_sparsity_pattern(projection_dofs, p, projection_constraints, false);
  SparsityTools::distribute_sparsity_pattern(p, projection_owned, communicator, projection_relevant);
  projection_mass.reinit(projection_owned, projection_owned, p, communicator);
  // M = ∫ φ_i φ_j over this process's cells.
  FEValues<2> values(projection_fe, quadrature, update_values | update_JxW_values);
  FullMatrix<double> local(projection_fe.n_dofs_per_cell(), projection_fe.n_dofs_per_cell());
  std::vector<types::global_dof_index> dofs(projection_fe.n_dofs_per_cell());
  for (const auto& cell : projection_dofs.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    values.reinit(cell);
    local = 0.0;
    for (unsigned q = 0; q < quadrature.size(); ++q)
      for (unsigned i = 0; i < dofs.size(); ++i)
        for (unsigned j = 0; j < dofs.size(); ++j)
          local(i, j) += values.shape_value(i, q) * values.shape_value(j, q) * values.JxW(q);
    cell->get_dof_indices(dofs);
    projection_constraints.distribute_local_to_global(local, dofs, projection_mass);
  }
  projection_mass.compress(VectorOperation::add);
}

// What each owned dof is (ε̄ or u_y, on a platen, constrained, the y of its support point); the
// neck gauge; the cell's u and ε̄ shapes. A process's owned dofs are all on its own cells or their
// ghost neighbours, which it visits.
void GradientDamageSolver::Impl::setup_dof_maps() {
  owned_dof.assign(owned_dofs.n_elements(), OwnedDof{});
  std::map<types::global_dof_index, Point<2>> points;
  DoFTools::map_dofs_to_support_points(MappingQ1<2>(), dof_handler, points);
  std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell()), face_dofs(fe.n_dofs_per_face());
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (cell->is_artificial()) continue;
    cell->get_dof_indices(indices);
    for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i)
      if (owned_dofs.is_element(indices[i])) {
        const unsigned component = fe.system_to_component_index(i).first;
        OwnedDof& d = owned_dof[owned_dofs.index_within_set(indices[i])];
        d.nonlocal = component == 2;
        d.uy = component == 1;
      }
    for (const auto& face : cell->face_iterators())
      if (face->at_boundary() && (face->boundary_id() == top || face->boundary_id() == bottom)) {
        face->get_dof_indices(face_dofs);
        for (unsigned i = 0; i < fe.n_dofs_per_face(); ++i)
          if (fe.face_system_to_component_index(i).first == 1 && owned_dofs.is_element(face_dofs[i]))
            (face->boundary_id() == top ? owned_dof[owned_dofs.index_within_set(face_dofs[i])].top_y
                                        : owned_dof[owned_dofs.index_within_set(face_dofs[i])].bottom_y) = true;
      }
  }
  for (const auto i : owned_dofs) {
    OwnedDof& d = owned_dof[owned_dofs.index_within_set(i)];
    d.support_y = points.at(i)[1];
    d.constrained = increment_constraints.is_constrained(i);
    d.platen = d.constrained && !hanging.is_constrained(i);
    top_indicator(i) = d.top_y ? 1.0 : 0.0;
  }
  top_indicator.update_ghost_values();
  const double gauge = scene.geometry.notch ? scene.geometry.notch->height : 0.4 * scene.geometry.height;
  neck_above = nearest_vertex_dof(Point<2>(0.0, 0.5 * scene.geometry.height + gauge), 1, false);
  neck_below = nearest_vertex_dof(Point<2>(0.0, 0.5 * scene.geometry.height - gauge), 1, false);
  for (unsigned i = 0; i < fe.n_dofs_per_cell(); ++i)
    (fe.system_to_component_index(i).first < 2 ? u_shapes : nonlocal_shapes).push_back(i);
}

// σ0 = σ_c·1 at every point, p_c0 from the scene's field, drawn for each point from the seed and
// the point alone (its cell's key and q), so that it does not depend on the partition or on the
// order the cells are visited in. Only the cells of this process hold a history.
void GradientDamageSolver::Impl::setup_quadrature_history() {
  cell_history.assign(triangulation.n_active_cells(), {});
  FEValues<2> values(fe, quadrature, update_quadrature_points | update_JxW_values);
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!owned(cell)) continue;
    quadrature_history.initialize(cell, quadrature.size());
    values.reinit(cell);
    auto& points = cell_history[cell->active_cell_index()] = quadrature_history.get_data(cell);
    const CellKey key = cell->id().template to_binary<2>();
    for (unsigned q = 0; q < quadrature.size(); ++q) {
      PointHistory& point = *points[q];
      point.weight = values.JxW(q);
      const double pc = scene::preconsolidation_at(scene, {key[0], key[1], key[2], key[3], q});
      point.committed = point.iterate = material::initial_state(parameters, scene.loading.confining, pc);
      if (custom.stiffness_scale) {
        const Point<2>& x = values.quadrature_point(q);
        point.stiffness_scale = custom.stiffness_scale(x[0], x[1]);
      }
    }
  }
}

types::global_dof_index GradientDamageSolver::Impl::nearest_vertex_dof(const Point<2>& target, unsigned component,
                                                                       bool bottom_only) const {
  // (distance, x, y, dof) of this process's nearest vertex, then the least over the processes.
  std::array<double, 4> best{INFINITY, INFINITY, INFINITY, 0.0};
  for (const auto& cell : dof_handler.active_cell_iterators())
    if (!cell->is_artificial())
      for (unsigned v = 0; v < cell->n_vertices(); ++v) {
        const Point<2> p = cell->vertex(v);
        if (bottom_only && std::abs(p[1]) >= 1e-9 * scene.geometry.height) continue;
        const std::array<double, 4> candidate{p.distance(target), p[0], p[1],
                                              double(cell->vertex_dof_index(v, component))};
        if (std::lexicographical_compare(candidate.begin(), candidate.begin() + 3, best.begin(), best.begin() + 3))
          best = candidate;
      }
  for (const auto& other : Utilities::MPI::all_gather(communicator, best))
    if (std::lexicographical_compare(other.begin(), other.begin() + 3, best.begin(), best.begin() + 3)) best = other;
  return types::global_dof_index(best[3]);
}

template <class F>
void GradientDamageSolver::Impl::for_each_point(F&& f) const {
  for (const auto& points : cell_history)
    for (const auto& point : points) f(*point);
}

bool GradientDamageSolver::Impl::owned(const typename Triangulation<2>::active_cell_iterator& cell) const {
  return cell->is_locally_owned();
}

void GradientDamageSolver::Impl::sum_over_ranks(double* values, std::size_t n) const {
  if (n_ranks == 1) return;
  const int count = int(n);
  if (rank == 0) MPI_Reduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, 0, communicator);
  else MPI_Reduce(values, nullptr, count, MPI_DOUBLE, MPI_SUM, 0, communicator);
  MPI_Bcast(values, count, MPI_DOUBLE, 0, communicator);
}

double GradientDamageSolver::Impl::max_over_ranks(double value) const {
  return n_ranks == 1 ? value : Utilities::MPI::max(value, communicator);  // exact: no rounding
}

bool GradientDamageSolver::Impl::failed_on_any_rank(std::string& failure) const {
  if (n_ranks == 1 || max_over_ranks(failure.empty() ? 0.0 : 1.0) == 0.0) return !failure.empty();
  for (const std::string& why : Utilities::MPI::all_gather(communicator, failure))
    if (!why.empty()) return failure = why, true;
  return true;
}

double GradientDamageSolver::Impl::dot(const DistributedVector& a, const DistributedVector& b) const {
  double sum = 0.0;
  for (unsigned i = 0; i < a.locally_owned_size(); ++i) sum += a.local_element(i) * b.local_element(i);
  sum_over_ranks(&sum, 1);
  return sum;
}

double GradientDamageSolver::Impl::gauge(const DistributedVector& v) const {
  const auto mine = [&](types::global_dof_index i) { return owned_dofs.is_element(i) ? v(i) : 0.0; };
  std::array<double, 2> ends{mine(neck_below), mine(neck_above)};  // each owned by one process
  sum_over_ranks(ends.data(), ends.size());
  return ends[0] - ends[1];
}

std::optional<double> GradientDamageSolver::Impl::from_first_holder(const std::optional<double>& value) const {
  if (n_ranks == 1) return value;
  const unsigned holder = Utilities::MPI::min(value ? rank : n_ranks, communicator);
  if (holder == n_ranks) return std::nullopt;
  double v = rank == holder ? *value : 0.0;
  MPI_Bcast(&v, 1, MPI_DOUBLE, int(holder), communicator);
  return v;
}

double GradientDamageSolver::Impl::value_at(double x, double y, const std::function<double(const CellPoint&)>& f) const {
  const auto cell = owned_cell_around(x, y);
  const auto value = from_first_holder(cell ? std::optional<double>(f(*cell)) : std::nullopt);
  if (!value)
    throw std::invalid_argument("no cell of the mesh holds (" + std::to_string(x) + ", " + std::to_string(y) + ")");
  return *value;
}

double GradientDamageSolver::Impl::cell_value_at(double x, double y,
                                                 const std::function<double(const material::State&)>& f) const {
  return value_at(x, y, [&](const CellPoint& cell) { return cell_average(cell.first, f); });
}

void GradientDamageSolver::Impl::distribute(const AffineConstraints<double>& constraints, DistributedVector& v) {
  v.zero_out_ghost_values();
  constraints.distribute(v);
  v.update_ghost_values();
}

material::Parameters GradientDamageSolver::Impl::parameters_at(const PointHistory& point) const {
  material::Parameters p = parameters;
  p.E *= point.stiffness_scale;
  return p;
}

// The viscous damage regularisation: κ relaxes towards ε̄ with time τ, implicit in time,
// κ_n+1 = κ_n + (ε̄ − κ_n)·Δt/(τ + Δt) while ε̄ > κ_n; τ = 0 is the rate-independent law.
double GradientDamageSolver::Impl::relaxed(double nonlocal, double kappa_n, double& slope) const {
  slope = 1.0;
  if (settings.viscous_time <= 0.0 || nonlocal <= kappa_n) return nonlocal;
  slope = dt / (settings.viscous_time + dt);
  return kappa_n + (nonlocal - kappa_n) * slope;
}

// One quadrature point: the shared material update at (ε, ε̄) and the derivatives the coupled
// tangent needs. Local models take ε̄ = ε_eq of the driver's strain at this iterate.
GradientDamageSolver::Impl::PointResult GradientDamageSolver::Impl::evaluate_point(const PointHistory& point,
                                                                                   const Tensor2& strain,
                                                                                   double nonlocal_field) const {
  const material::Parameters p = parameters_at(point);
  const material::State& n = point.committed;
  PointResult r;
  if (!options.damage) {
    r.update = material::update(p, options, n, strain, 0.0, true);
    return r;
  }
  if (!gradient) {
    // Local: ε̄ = ε_eq of the driver's strain before the update; its derivative enters the
    // tangent directly (as the material-point driver does).
    const material::DrivingStrain eq = material::equivalent_strain_before_update(p, options, n, strain);
    double slope;
    const double kappa_input = relaxed(eq.value, n.kappa, slope);
    r.update = material::update(p, options, n, strain, kappa_input, true);
    r.update.tangent += slope * r.update.dstress_dnonlocal * eq.dstrain.transpose();
    r.source = eq.value;
    return r;
  }
  double slope;
  const double kappa_input = relaxed(nonlocal_field, n.kappa, slope);
  r.update = material::update(p, options, n, strain, kappa_input, true);
  r.dstress_dnonlocal = slope * r.update.dstress_dnonlocal;
  // ε_eq of this iterate: of εᵖ_n+1 for the plastic driver (fully implicit), or of εᵖ_n when
  // fem.plastic_driver = "lagged", which takes the loop d → εᵖ → ε_eq out of the step (docs/model.md §5).
  const material::DrivingStrain eq = settings.plastic_driver == scene::PlasticDriver::lagged
                                         ? material::equivalent_strain_before_update(p, options, n, strain)
                                         : material::equivalent_strain_after_update(p, options, n, r.update);
  r.source = eq.value;
  r.dsource_dstrain = eq.dstrain;
  r.dsource_dnonlocal = slope * eq.dnonlocal;
  return r;
}

GradientDamageSolver::Impl::PointTerms GradientDamageSolver::Impl::point_terms(const PointHistory& point,
                                                                             const ScratchData& s, unsigned q) const {
  PointTerms t;
  const double sigma_c = scene.loading.confining;
  t.r = evaluate_point(point, embed(s.strains[q]), gradient ? s.nonlocal_values[q] : 0.0);
  if (t.r.update.status != material::UpdateStatus::ok) return t;
  const material::State& next = t.r.update.state;
  t.reaction_stress = material::to_mandel(next.stress - sigma_c * Tensor2::Identity());
  t.stress = t.reaction_stress;
  t.elastic_strain = material::to_mandel(next.elastic_strain);
  if (dynamic) {
    const double af = integrator.alpha_f;
    t.force_weight = 1.0 - af;
    t.stress = t.force_weight * t.reaction_stress +
               af * material::to_mandel(point.committed.stress - sigma_c * Tensor2::Identity());
    t.inertia = density * s.inertia[q];
    t.reaction_inertia = density * s.accelerations[q];
    t.mass_coefficient = density * (1.0 - integrator.alpha_m) / (integrator.beta * step_time * step_time);
  }
  // ∂(σ_c V − Ψ)/∂ε with ∂Ψ/∂ε ≈ εᵉ:C_t (σ when elastic): the part of the dissipation's
  // derivative that plastic flow makes first order. Only the dissipation control needs it.
  if (dissipation_controlled)
    t.dissipation_rate = material::to_mandel(sigma_c * Tensor2::Identity()) - t.r.update.tangent.transpose() * t.elastic_strain;
  return t;
}

// R and K of the coupled system at the iterate; false (with why) when a material update fails.
bool GradientDamageSolver::Impl::assemble(std::string& failure) {
  TimerOutput::Scope phase(timer, "assembly");
  tangent = 0.0;
  residual = 0.0;
  full_residual = 0.0;
  if (path_controlled) platen_column = 0.0, platen_row = 0.0;
  if (dissipation_controlled) dissipation_gradient = 0.0;
  solution.update_ghost_values();  // the cells read the iterate at their ghost dofs too
  if (dynamic) iterate_kinematics();
  bool failed = false;
  using OwnedCell = FilteredIterator<typename DoFHandler<2>::active_cell_iterator>;
  const auto mine = [this](const typename DoFHandler<2>::active_cell_iterator& cell) { return owned(cell); };
  WorkStream::run(
      OwnedCell(mine, dof_handler.begin_active()), OwnedCell(mine, dof_handler.end()),
      [this](const auto& cell, ScratchData& s, PerTaskData& c) { assemble_one_cell(cell, s, c); },
      [&](const PerTaskData& c) { copy_local_to_global(c, failed, failure); }, ScratchData(fe, quadrature),
      PerTaskData(fe.n_dofs_per_cell()));
  return assembled_on_all_ranks(failed, failure);
}

// The processes' parts of the tangent and the residuals sent to the dofs' owners and summed
// there (always: PETSc's matrix must be assembled before it is zeroed again); a failed material
// update on any process fails the assembly on all, with the first failing process's diagnostic.
bool GradientDamageSolver::Impl::assembled_on_all_ranks(bool failed, std::string& failure) {
  tangent.compress(VectorOperation::add);
  residual.compress(VectorOperation::add);
  full_residual.compress(VectorOperation::add);
  if (path_controlled) platen_column.compress(VectorOperation::add), platen_row.compress(VectorOperation::add);
  if (dissipation_controlled) dissipation_gradient.compress(VectorOperation::add);
  std::string why = failed ? failure : std::string();
  if (failed_on_any_rank(why)) return failure = why, false;
  return true;
}

// a_n+1 of the iterate from Newmark's u_n+1 = u_n + Δt v_n + Δt²[(½ − β)a_n + β a_n+1], and
// generalized-α's (1 − α_m)a_n+1 + α_m a_n. The platens move at constant speed: a = 0 there.
void GradientDamageSolver::Impl::iterate_kinematics() {
  const double b = integrator.beta, dt = step_time;
  for (unsigned i = 0; i < owned_dof.size(); ++i) {
    const bool moving = !owned_dof[i].nonlocal && !owned_dof[i].platen;
    const double a_n = acceleration.local_element(i);
    const double a = moving ? (solution.local_element(i) - committed_solution.local_element(i) -
                               dt * velocity.local_element(i)) / (b * dt * dt) - (0.5 - b) / b * a_n
                            : 0.0;
    iterate_acceleration.local_element(i) = a;
    inertia_field.local_element(i) = (1.0 - integrator.alpha_m) * a + integrator.alpha_m * a_n;
  }
  iterate_acceleration.update_ghost_values();
  inertia_field.update_ghost_values();
}

// step-44's assemble_one_cell: the material update at every point (into its `iterate`) and the
// cell's −R and K.
void GradientDamageSolver::Impl::assemble_one_cell(const typename DoFHandler<2>::active_cell_iterator& cell,
                                                   ScratchData& s, PerTaskData& c) {
  s.values.reinit(cell);
  cell->get_dof_indices(c.indices);
  if (path_controlled)
    for (unsigned j = 0; j < c.indices.size(); ++j) c.w[j] = top_indicator(c.indices[j]);
  c.matrix = 0.0;
  c.rhs = 0.0;
  c.reaction = 0.0;
  if (dissipation_controlled) c.dissipation_gradient = 0.0;
  c.failed = false;
  c.material_seconds = 0.0;
  fields_at_points(s);
  const std::vector<std::shared_ptr<PointHistory>>& points = cell_history[cell->active_cell_index()];
  for (unsigned q = 0; q < quadrature.size(); ++q) {
    PointHistory& point = *points[q];
    const auto update_start = std::chrono::steady_clock::now();
    const PointTerms t = point_terms(point, s, q);
    c.material_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - update_start).count();
    if (t.r.update.status != material::UpdateStatus::ok) {
      c.failed = true;
      c.status = t.r.update.status;
      c.where = cell->center();
      return;
    }
    point.iterate = t.r.update.state;
    shape_functions_at(s, q);
    const double JxW = s.values.JxW(q);
    add_displacement_rows(t, s, JxW, c);
    add_nonlocal_rows(t, s, q, JxW, c);
  }
}

// The fields of the iterate at the cell's points: strain, ε̄ and its gradient, the inertia.
void GradientDamageSolver::Impl::fields_at_points(ScratchData& s) const {
  s.values[displacement].get_function_symmetric_gradients(solution, s.strains);
  if (gradient) {
    s.values[nonlocal].get_function_values(solution, s.nonlocal_values);
    s.values[nonlocal].get_function_gradients(solution, s.nonlocal_gradients);
  }
  if (dynamic) {
    s.values[displacement].get_function_values(inertia_field, s.inertia);
    s.values[displacement].get_function_values(iterate_acceleration, s.accelerations);
  }
}

// The shape functions of point q: B_i and φ_i of the u dofs, w_i and ∇w_i of the ε̄ dofs.
void GradientDamageSolver::Impl::shape_functions_at(ScratchData& s, unsigned q) const {
  for (const unsigned i : u_shapes) {
    s.B[i] = material::to_mandel(embed(s.values[displacement].symmetric_gradient(i, q)));
    s.N[i] = s.values[displacement].value(i, q);
  }
  for (const unsigned i : nonlocal_shapes) {
    s.w[i] = s.values[nonlocal].value(i, q);
    s.grad_w[i] = s.values[nonlocal].gradient(i, q);
  }
}

// The rows of u: −R_u = −∫ [sym∇v : stress + v·inertia], the reactions' +R_u at t_n+1, and
//  K_uu = ∂R_u/∂u = ∫ (1 − α_f) sym∇φ_i : C_t : sym∇φ_j + ρ(1 − α_m)/(β Δt²) φ_i·φ_j,
//  K_uē = ∂R_u/∂ε̄ = ∫ (1 − α_f) sym∇φ_i : ∂σ/∂ε̄ w_j.
void GradientDamageSolver::Impl::add_displacement_rows(const PointTerms& t, const ScratchData& s, double JxW,
                                                       PerTaskData& c) const {
  for (const unsigned i : u_shapes) {
    c.rhs(i) -= (s.B[i].dot(t.stress) + s.N[i] * t.inertia) * JxW;
    c.reaction(i) += (s.B[i].dot(t.reaction_stress) + s.N[i] * t.reaction_inertia) * JxW;
    if (dissipation_controlled) c.dissipation_gradient(i) += s.B[i].dot(t.dissipation_rate) * JxW;
    const Mandel c_i = t.force_weight * (t.r.update.tangent.transpose() * s.B[i]);
    for (const unsigned j : u_shapes)
      c.matrix(i, j) += (c_i.dot(s.B[j]) + t.mass_coefficient * (s.N[i] * s.N[j])) * JxW;
    const double k_ue = t.force_weight * s.B[i].dot(t.r.dstress_dnonlocal) * JxW;
    for (const unsigned j : nonlocal_shapes) c.matrix(i, j) += k_ue * s.w[j];
  }
}

// The rows of ε̄: −R_ε̄ = −∫ [w(ε̄ − ε_eq) + l² ∇w·∇ε̄], and
//  K_ēu = ∂R_ε̄/∂u = −∫ w_i ∂ε_eq/∂ε : sym∇φ_j,
//  K_ēē = ∂R_ε̄/∂ε̄ = ∫ w_i w_j (1 − ∂ε_eq/∂ε̄) + l² ∇w_i·∇w_j.
void GradientDamageSolver::Impl::add_nonlocal_rows(const PointTerms& t, const ScratchData& s, unsigned q, double JxW,
                                                   PerTaskData& c) const {
  for (const unsigned i : nonlocal_shapes) {
    const double w_i = s.w[i];
    // −∂Ψ/∂ε̄ = −½ εᵉ:∂σ/∂ε̄ (secant damage): the energy damage growth releases.
    if (dissipation_controlled) c.dissipation_gradient(i) -= 0.5 * t.elastic_strain.dot(t.r.dstress_dnonlocal) * w_i * JxW;
    c.rhs(i) -= (w_i * (s.nonlocal_values[q] - t.r.source) + l2 * s.grad_w[i] * s.nonlocal_gradients[q]) * JxW;
    for (const unsigned j : u_shapes) c.matrix(i, j) -= w_i * t.r.dsource_dstrain.dot(s.B[j]) * JxW;
    for (const unsigned j : nonlocal_shapes)
      c.matrix(i, j) += (w_i * s.w[j] * (1.0 - t.r.dsource_dnonlocal) + l2 * s.grad_w[i] * s.grad_w[j]) * JxW;
  }
}

// step-44's copy_local_to_global: the constrained system, and the unconstrained residual for the
// reactions (and the path controls).
void GradientDamageSolver::Impl::copy_local_to_global(const PerTaskData& c, bool& failed, std::string& failure) {
  material_seconds += c.material_seconds;
  material_updates += quadrature.size();
  if (c.failed) {
    if (!failed)
      failure = std::string(c.status == material::UpdateStatus::invalid_input ? "non-finite strain"
                                                                              : "return mapping did not converge") +
                " in the cell at (" + std::to_string(c.where[0]) + ", " + std::to_string(c.where[1]) + ") m";
    failed = true;
    return;
  }
  increment_constraints.distribute_local_to_global(c.matrix, c.rhs, c.indices, tangent, residual);
  for (unsigned i = 0; i < c.indices.size(); ++i) full_residual(c.indices[i]) += c.reaction(i);
  if (dissipation_controlled)
    for (unsigned i = 0; i < c.indices.size(); ++i) dissipation_gradient(c.indices[i]) += c.dissipation_gradient(i);
  if (path_controlled) add_platen_derivatives(c);
}

// K_full·w and K_fullᵀ·w of the cell's unconstrained matrix, w the top platen's u_y indicator:
// only cells on the top face add to them.
void GradientDamageSolver::Impl::add_platen_derivatives(const PerTaskData& c) {
  const unsigned n = unsigned(c.indices.size());
  if (std::all_of(c.w.begin(), c.w.end(), [](double w) { return w == 0.0; })) return;
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      platen_column(c.indices[i]) += c.matrix(i, j) * c.w[j];
      platen_row(c.indices[j]) += c.w[i] * c.matrix(i, j);
    }
}

// Displacement control, quasi-static or one generalized-α time step of Δt = |Δu|/v_platen:
// Newton with a backtracking line search, converged when both residuals are below the
// tolerance times those of the predictor.
NewtonReport GradientDamageSolver::Impl::newton(double uy) {
  NewtonReport report;
  if (dynamic) step_time = std::abs(uy - committed_top_displacement) / platen_velocity;
  top_displacement = uy;
  apply_platen_displacement(uy);
  if (!assemble(report.failure)) return report;
  Convergence c = residual_norms();
  c.reference_u = std::max(c.u, c.reference_u);
  c.reference_nonlocal = std::max(c.nonlocal, c.reference_nonlocal);
  c.record(report, 0);
  for (int it = 1; it <= settings.max_iterations; ++it) {
    if (!c.finite()) {
      report.failure = "non-finite residual";
      return report;
    }
    if (!factorise(report)) return report;
    increment = residual;
    if (!solve_increment(increment, report)) return report;
    if (!line_search(increment, c, report)) return report;
    c.record(report, it);
    if (c.within(settings.newton_tolerance)) {
      report.converged = true;
      return report;
    }
  }
  report.failure = "no convergence in " + std::to_string(settings.max_iterations) + " iterations";
  return report;
}

// The predictor: quasi-static, the homogeneous field (0, Δu·y/H) of the platen increment added
// to every u_y, so the first iterate is not a strain concentrated in the top row of cells; in
// dynamics, the motion continued at constant acceleration, u_n + Δt v_n + ½Δt² a_n (through a
// snap the specimen keeps moving between steps; measured on Tuffeau −4 MPa at 7 mm: 211 time
// steps to γ_a = 1 % against 669).
// Then the platen values are set exactly.
void GradientDamageSolver::Impl::apply_platen_displacement(double uy) {
  TimerOutput::Scope phase(timer, "constraints");
  const double platen_increment = uy - committed_top_displacement, H = scene.geometry.height, dt = step_time;
  for (unsigned i = 0; i < owned_dof.size(); ++i)
    if (dynamic && !owned_dof[i].nonlocal)
      solution.local_element(i) = committed_solution.local_element(i) + dt * velocity.local_element(i) +
                                  0.5 * dt * dt * acceleration.local_element(i);
    else if (owned_dof[i].uy)
      solution.local_element(i) = committed_solution.local_element(i) + platen_increment * owned_dof[i].support_y / H;
  const bool bonded = scene.loading.contact == scene::PlatenContact::bonded;
  std::map<types::global_dof_index, double> values;
  const ComponentMask all = fe.component_mask(displacement);
  const ComponentMask y_only = fe.component_mask(FEValuesExtractors::Scalar(1));
  Functions::ZeroFunction<2> zero(3);
  VectorTools::interpolate_boundary_values(dof_handler, bottom, zero, values, bonded ? all : y_only);
  Functions::ConstantFunction<2> moved(std::vector<double>{0.0, uy, 0.0});
  VectorTools::interpolate_boundary_values(dof_handler, top, moved, values, bonded ? all : y_only);
  for (const auto& [dof, value] : values)
    if (owned_dofs.is_element(dof)) solution(dof) = value;
  distribute(hanging, solution);
}

// Backtracking on the residual (Armijo's test on the merit ‖R‖ with halving, at most
// max_line_search_cuts): the full Newton step where it reduces the residual, else the largest
// fraction 1/2^k that does; a failed material update counts as no reduction. The last fraction
// is taken even without reduction (Newton may still recover), its iterate assembled.
bool GradientDamageSolver::Impl::line_search(const DistributedVector& step, Convergence& c, NewtonReport& report) {
  static constexpr int max_line_search_cuts = 4;
  line_start = solution;
  const double merit = c.merit();
  double fraction = 1.0;
  for (int cut = 0;; ++cut, fraction *= 0.5) {
    solution = line_start;
    solution.add(fraction, step);
    std::string failure;
    const bool assembled = assemble(failure);
    if (assembled) {
      const Convergence trial = residual_norms();
      c.u = trial.u, c.nonlocal = trial.nonlocal;
      if ((c.finite() && c.merit() <= (1.0 - 1e-4 * fraction) * merit) || cut == max_line_search_cuts) {
        report.line_search_cuts += cut;
        return true;
      }
    } else if (cut == max_line_search_cuts) {
      report.failure = failure;
      return false;
    }
  }
}

// ‖R_u‖ and ‖R_ε̄‖ of the assembled residual, against the floors of a step that starts in
// equilibrium (a force of 1e-12 E·W, a field of 1e-6 κ0·W·H).
GradientDamageSolver::Impl::Convergence GradientDamageSolver::Impl::residual_norms() const {
  std::array<double, 2> squares{};  // of R_u, R_ε̄
  for (unsigned i = 0; i < owned_dof.size(); ++i)
    if (!owned_dof[i].constrained) squares[owned_dof[i].nonlocal ? 1 : 0] += std::pow(residual.local_element(i), 2);
  sum_over_ranks(squares.data(), squares.size());
  Convergence c;
  c.u = std::sqrt(squares[0]), c.nonlocal = std::sqrt(squares[1]);
  c.reference_u = 1e-12 * parameters.E * scene.geometry.width;
  c.reference_nonlocal = 1e-6 * parameters.kappa0 * scene.geometry.width * scene.geometry.height;
  return c;
}

// The constrained tangent factorised (or GMRES's preconditioner set up); a singular one ends the
// Newton loop with its diagnostic.
bool GradientDamageSolver::Impl::factorise(NewtonReport& report) {
  TimerOutput::Scope phase(timer, "factorisation");
  std::string failure;
  try {
    factorisation->factorise(tangent);
  } catch (const std::exception& e) {
    failure = "singular tangent (" + factorisation->name() + "): " + e.what();
  }
  if (!failed_on_any_rank(failure)) return true;
  report.failure = failure;
  return false;
}

// x = K⁻¹x with the last factorisation, then the constrained dofs of the increment set; an
// iterative solve short of its tolerance ends the Newton loop with its diagnostic.
bool GradientDamageSolver::Impl::solve_increment(DistributedVector& x, NewtonReport& report) {
  std::string failure;
  try {
    TimerOutput::Scope phase(timer, "solve");
    factorisation->solve(make_array_view(x.begin(), x.end()));
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (failed_on_any_rank(failure)) {
    report.failure = failure;
    return false;
  }
  TimerOutput::Scope phase(timer, "constraints");
  distribute(increment_constraints, x);
  return true;
}

// Path-following steps: the platen displacement λ becomes an unknown and one scalar constraint
// g(a, λ) = 0 closes the system, solved by a bordered Newton with one factorisation:
// K x1 = −R, K x2 = −K_full·w (w: the top u_y dofs), δλ = −(g + g_a·x1)/(g_a·x2 + g_λ).
//  - dissipation: the step dissipates Δτ, g = dissipation_of_iterate − Δτ, linearised with
//    ∂Ψ/∂ε ≈ εᵉ:C_t (dissipation_gradient), so g_a ≈ ½Δλ ∂F/∂a + ∂(σ_c V − Ψ)/∂a and
//    g_λ ≈ ½(F0 + F) + the same over the top platen's dofs;
//  - neck (indirect displacement control, de Borst 1987): the shortening across the neck,
//    u_y(below) − u_y(above), takes a prescribed value; it keeps growing through a snap-back.
NewtonReport GradientDamageSolver::Impl::newton_constrained(bool dissipation, double target) {
  NewtonReport report;
  const double lambda0 = committed_top_displacement;
  solution = committed_solution;
  if (!assemble(report.failure)) return report;
  const double F0 = dot(full_residual, top_indicator);
  double lambda = lambda0;
  Convergence reference;
  for (int it = 0; it <= settings.max_iterations; ++it) {
    if (it > 0 && !assemble(report.failure)) return report;
    Convergence c = residual_norms();
    const double F = dot(full_residual, top_indicator);
    top_displacement = lambda;
    const double g = dissipation ? dissipation_of_iterate(F0, F) - target : gauge(solution) - target;
    if (it == 0) {
      reference.reference_u = std::max({c.u, c.reference_u, std::abs(F0) * 1e-3});
      reference.reference_nonlocal = std::max(c.nonlocal, c.reference_nonlocal);
    }
    // The committed state is in equilibrium: as the displacement Newton measures against its
    // predictor's residual, this one measures against that of its first step (else the
    // tolerance asks for 1e-12|F0|, below the rounding of a strongly softened bar).
    if (it == 1) reference.reference_u = std::max(reference.reference_u, c.u);
    c.reference_u = reference.reference_u, c.reference_nonlocal = reference.reference_nonlocal;
    c.record(report, it);
    if (!c.finite() || !std::isfinite(g)) {
      report.failure = "non-finite residual";
      return report;
    }
    if (it > 0 && c.within(settings.newton_tolerance) && std::abs(g) <= 1e-6 * std::abs(target)) {
      report.converged = true;
      return report;
    }
    if (it == settings.max_iterations) break;
    if (!factorise(report)) return report;
    if (!bordered_step(dissipation, g, F0, F, lambda, report)) return report;
  }
  report.failure = "no convergence in " + std::to_string(settings.max_iterations) + " iterations";
  return report;
}

// One bordered Newton correction of (a, λ) for the constraint value g, with the factorised
// tangent; false when the constraint has no derivative.
bool GradientDamageSolver::Impl::bordered_step(bool dissipation, double g, double F0, double F, double& lambda,
                                               NewtonReport& report) {
  const double lambda0 = committed_top_displacement;
  DistributedVector& x1 = bordered[0];
  DistributedVector& x2 = bordered[1];
  x1 = residual;
  if (!solve_increment(x1, report)) return false;
  x2 = platen_column;  // ∂R/∂λ
  x2 *= -1.0;
  for (unsigned i = 0; i < owned_dof.size(); ++i)
    if (owned_dof[i].constrained) x2.local_element(i) = 0.0;
  if (!solve_increment(x2, report)) return false;
  double ga_x1, ga_x2, g_lambda;
  if (dissipation) {
    DistributedVector& h = platen_row;  // ∂F/∂a, made g_a here (assembled again before its next use)
    h *= 0.5 * (lambda - lambda0);
    h += dissipation_gradient;
    ga_x1 = dot(h, x1), ga_x2 = dot(h, x2);
    g_lambda = 0.5 * (F0 + F) + dot(top_indicator, h);
  } else {
    ga_x1 = gauge(x1), ga_x2 = gauge(x2);
    g_lambda = 0.0;
  }
  const double denominator = ga_x2 + g_lambda;
  if (denominator == 0.0 || !std::isfinite(denominator)) {
    report.failure = "the path constraint has no derivative";
    return false;
  }
  // The bordered step with an approximate g_a can overshoot: at most one initial load step of
  // platen travel per iteration, the whole correction scaled alike.
  double dlambda = -(g + ga_x1) / denominator, scale = 1.0;
  // An iterate where no damage grows (the committed one: ε̄ = κ) has the unloading tangent, and
  // an elastic step dissipates nothing to first order: the denominator is rounding and so is
  // the step's sign. Unloading would stay elastic and Newton would cycle there; step the way
  // the platen force works, which loads.
  if (dissipation && std::abs(denominator) <= 1e-8 * std::abs(F0) && dlambda * F0 < 0.0) dlambda = -dlambda;
  const double largest = settings.initial_step * scene.geometry.height;
  if (std::abs(dlambda) > largest) scale = largest / std::abs(dlambda), dlambda *= scale;
  solution.add(scale, x1, dlambda, x2);
  solution.add(dlambda, top_indicator);
  lambda += dlambda;
  distribute(hanging, solution);
  return true;
}

// Energy dissipated from the committed state to the iterate (Verhoosel, Remmers & Gutiérrez
// 2009, the general form for dissipative materials): the work of the platen beyond the
// confinement, ½(F0 + F)Δλ (trapezoidal, exact in an elastic step), plus the confining
// pressure's work σ_c·ΔV on the volume change, minus the change of the stored energy ½σ:εᵉ.
// Zero for elastic loading and unloading alike, so it grows only by plastic flow or damage.
double GradientDamageSolver::Impl::dissipation_of_iterate(double F0, double F) const {
  double volume_change = 0.0, stored = 0.0;
  for_each_point([&](const PointHistory& point) {
    const material::State &a = point.iterate, &b = point.committed;
    volume_change += point.weight * (a.strain.trace() - b.strain.trace());
    stored += point.weight * 0.5 *
              ((a.stress.array() * a.elastic_strain.array()).sum() - (b.stress.array() * b.elastic_strain.array()).sum());
  });
  std::array<double, 2> sums{volume_change, stored};
  sum_over_ranks(sums.data(), sums.size());
  volume_change = sums[0], stored = sums[1];
  return 0.5 * (F0 + F) * (top_displacement - committed_top_displacement) +
         scene.loading.confining * volume_change - stored;
}

// The step's energies first (they compare the committed state with the iterate), then every
// point's iterate becomes its committed state.
void GradientDamageSolver::Impl::commit() {
  commit_step();
  for_each_point([](PointHistory& point) { point.commit(); });
  committed_solution = solution;
  committed_full_residual = full_residual;
  committed_top_displacement = top_displacement;
  time += dt;
}

// The committed step's energies (energy.hpp) and, in dynamics, v_n+1 = v_n + Δt[(1 − γ)a_n +
// γ a_n+1] (the platens' at their speed) and a_n+1.
void GradientDamageSolver::Impl::commit_step() {
  const double F0 = dot(committed_full_residual, top_indicator), F = dot(full_residual, top_indicator);
  energy.external += 0.5 * (F0 + F) * (top_displacement - committed_top_displacement);
  std::array<double, 3> step{};  // plastic, damage, confinement
  for_each_point([&](const PointHistory& point) {
    const material::StepEnergy e = material::step_energy(parameters_at(point), options.degradation, point.committed,
                                                         point.iterate, scene.loading.confining);
    step[0] += point.weight * e.plastic;
    step[1] += point.weight * e.damage;
    step[2] += point.weight * e.confinement;
  });
  sum_over_ranks(step.data(), step.size());
  energy.plastic += step[0], energy.damage += step[1], energy.confinement += step[2];
  if (!dynamic) return;
  for (unsigned i = 0; i < owned_dof.size(); ++i) {
    const OwnedDof& d = owned_dof[i];
    const double v_n = velocity.local_element(i), a_n = acceleration.local_element(i);
    const double a = iterate_acceleration.local_element(i);
    velocity.local_element(i) = d.platen     ? (d.top_y ? -platen_velocity : 0.0)
                                : d.nonlocal ? 0.0
                                             : v_n + step_time * ((1.0 - integrator.gamma) * a_n + integrator.gamma * a);
  }
  velocity.update_ghost_values();
  acceleration = iterate_acceleration;
  dynamic_time += step_time;
}

void GradientDamageSolver::Impl::reject() {
  solution = committed_solution;
  for_each_point([](PointHistory& point) { point.reject(); });
  top_displacement = committed_top_displacement;
}

// Each process sends its cells to the first, which orders them by their keys: the checkpoint
// does not depend on the partition, so a run resumes on any number of processes.
GradientDamageSolver::Impl::CheckpointCells GradientDamageSolver::Impl::checkpoint_cells() const {
  const auto vectors = checkpointed_vectors(*this);
  CheckpointCells mine;
  Vector<double> values(fe.n_dofs_per_cell());
  for (const auto& cell : dof_handler.active_cell_iterators())
    if (owned(cell)) {
      mine.keys.push_back(cell->id().template to_binary<2>());
      for (const DistributedVector* v : vectors) {
        cell->get_dof_values(*v, values);
        mine.dof_values.insert(mine.dof_values.end(), values.begin(), values.end());
      }
      for (const auto& point : cell_history[cell->active_cell_index()]) mine.states.push_back(point->committed);
    }
  const std::vector<CheckpointCells> parts = Utilities::MPI::gather(communicator, mine, 0);
  CheckpointCells all;
  if (rank != 0) return all;
  std::vector<std::pair<CellKey, std::pair<unsigned, std::size_t>>> order;  // key, (part, cell)
  for (unsigned p = 0; p < parts.size(); ++p)
    for (std::size_t c = 0; c < parts[p].keys.size(); ++c) order.push_back({parts[p].keys[c], {p, c}});
  std::sort(order.begin(), order.end());
  const std::size_t per_cell = vectors.size() * fe.n_dofs_per_cell(), points = quadrature.size();
  for (const auto& [key, where] : order) {
    const CheckpointCells& part = parts[where.first];
    all.keys.push_back(key);
    const auto values_of = part.dof_values.begin() + std::ptrdiff_t(where.second * per_cell);
    all.dof_values.insert(all.dof_values.end(), values_of, values_of + std::ptrdiff_t(per_cell));
    const auto states_of = part.states.begin() + std::ptrdiff_t(where.second * points);
    all.states.insert(all.states.end(), states_of, states_of + std::ptrdiff_t(points));
  }
  return all;
}

// Every process reads the whole mesh's cells and keeps its own: their points' states and the
// values at the dofs it owns.
void GradientDamageSolver::Impl::restore_cells(const CheckpointCells& cells) {
  const auto vectors = checkpointed_vectors(*this);
  const std::size_t per_cell = vectors.size() * fe.n_dofs_per_cell(), points = quadrature.size();
  const auto n_cells = triangulation.n_global_active_cells();
  if (cells.keys.size() != n_cells || cells.dof_values.size() != cells.keys.size() * per_cell ||
      cells.states.size() != cells.keys.size() * points)
    throw std::invalid_argument("a state of " + std::to_string(cells.keys.size()) + " cells for a mesh of " +
                                std::to_string(n_cells));
  std::map<CellKey, std::size_t> index;
  for (std::size_t c = 0; c < cells.keys.size(); ++c) index.emplace(cells.keys[c], c);
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
  std::string missing;
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!owned(cell)) continue;
    const auto found = index.find(cell->id().template to_binary<2>());
    if (found == index.end()) {
      missing = "no state for the cell " + cell->id().to_string();
      break;
    }
    const std::size_t c = found->second;
    cell->get_dof_indices(dofs);
    for (std::size_t v = 0; v < vectors.size(); ++v)
      for (std::size_t i = 0; i < dofs.size(); ++i)
        if (owned_dofs.is_element(dofs[i]))
          (*vectors[v])(dofs[i]) = cells.dof_values[c * per_cell + v * dofs.size() + i];
    const auto& history = cell_history[cell->active_cell_index()];
    for (std::size_t q = 0; q < points; ++q) history[q]->committed = history[q]->iterate = cells.states[c * points + q];
  }
  if (failed_on_any_rank(missing)) throw std::invalid_argument(missing);
  for (DistributedVector* v : vectors) v->update_ghost_values();
}

// L2 projection of a quadrature-point quantity onto continuous Q1 nodal values: M x = ∫ φ_i f,
// by conjugate gradients with Jacobi's preconditioner (M is well conditioned) to 1e-13 of the
// initial residual.
PETScWrappers::MPI::Vector GradientDamageSolver::Impl::project(
    const std::function<double(const material::State&)>& f) const {
  PETScWrappers::MPI::Vector rhs(projection_owned, communicator), nodal(projection_owned, communicator);
  FEValues<2> v(projection_fe, quadrature, update_values | update_JxW_values);
  Vector<double> local(projection_fe.n_dofs_per_cell());
  std::vector<types::global_dof_index> dofs(projection_fe.n_dofs_per_cell());
  for (const auto& cell : projection_dofs.active_cell_iterators()) {
    if (!owned(cell)) continue;
    v.reinit(cell);
    local = 0.0;
    const std::vector<std::shared_ptr<PointHistory>>& points = cell_history[cell->active_cell_index()];
    for (unsigned q = 0; q < quadrature.size(); ++q)
      for (unsigned i = 0; i < local.size(); ++i) local(i) += v.shape_value(i, q) * f(points[q]->committed) * v.JxW(q);
    cell->get_dof_indices(dofs);
    projection_constraints.distribute_local_to_global(local, dofs, rhs);
  }
  rhs.compress(VectorOperation::add);
  ReductionControl control(1000, 1e-300, 1e-13);
  PETScWrappers::SolverCG cg(control, communicator);
  PETScWrappers::PreconditionJacobi jacobi(projection_mass);
  cg.solve(projection_mass, nodal, rhs, jacobi);
  projection_constraints.distribute(nodal);
  PETScWrappers::MPI::Vector ghosted(projection_owned, projection_relevant, communicator);
  ghosted = nodal;
  return ghosted;
}

const std::vector<std::pair<std::string, std::function<double(const material::State&)>>>&
GradientDamageSolver::Impl::output_fields() {
  static const std::vector<std::pair<std::string, std::function<double(const material::State&)>>> fields = {
      {"damage", [](const material::State& s) { return s.damage; }},
      {"kappa", [](const material::State& s) { return s.kappa; }},
      {"pc", [](const material::State& s) { return s.pc; }},
      {"eps_acc_p", [](const material::State& s) { return s.accumulated_plastic_strain; }},
      {"stress_xx", [](const material::State& s) { return s.stress(0, 0); }},
      {"stress_yy", [](const material::State& s) { return s.stress(1, 1); }},
      {"stress_zz", [](const material::State& s) { return s.stress(2, 2); }},
      {"stress_xy", [](const material::State& s) { return s.stress(0, 1); }}};
  return fields;
}

// ½ vᵀMv with the consistent mass M = ∫ρ φ_i·φ_j, as ½ ∫ρ|v_h|² over this process's cells in
// cell order (one thread, so the same bits every run), summed over the processes: the assembly's
// Gauss rule integrates |v_h|² exactly on the (affine) cells.
double GradientDamageSolver::Impl::kinetic_energy() const {
  FEValues<2> values(fe, quadrature, update_values | update_JxW_values);
  std::vector<Tensor<1, 2>> v(quadrature.size());
  double sum = 0.0;
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!owned(cell)) continue;
    values.reinit(cell);
    values[displacement].get_function_values(velocity, v);
    for (unsigned q = 0; q < quadrature.size(); ++q) sum += v[q].norm_square() * values.JxW(q);
  }
  sum *= 0.5 * density;
  sum_over_ranks(&sum, 1);
  return sum;
}

// Cell values of the state (averages over the cell's points) for output and sampling.
double GradientDamageSolver::Impl::cell_average(const typename Triangulation<2>::active_cell_iterator& cell,
                                                const std::function<double(const material::State&)>& f) const {
  double sum = 0.0;
  for (const auto& point : cell_history[cell->active_cell_index()]) sum += f(point->committed);
  return sum / double(quadrature.size());
}

// Of the cells that hold the point, the one of the least key: its owner's ghost layer holds all
// of them, so the owner, and only it, finds it here, whatever the partition.
std::optional<GradientDamageSolver::Impl::CellPoint> GradientDamageSolver::Impl::owned_cell_around(double x,
                                                                                                   double y) const {
  std::optional<CellPoint> first;
  try {
    for (const auto& [cell, unit] : GridTools::find_all_active_cells_around_point(
             MappingQ1<2>(), static_cast<const Triangulation<2>&>(triangulation), Point<2>(x, y), 1e-10))
      if (!cell->is_artificial() && (!first || cell->id() < first->first->id())) first = CellPoint(cell, unit);
  } catch (const std::exception&) {  // no cell of this process's part of the mesh holds it
  }
  if (first && owned(first->first)) return first;
  return std::nullopt;
}

GradientDamageSolver::GradientDamageSolver(const scene::Scene& scene, Customisation custom)
    : impl_(std::make_unique<Impl>(scene, std::move(custom))) {}
GradientDamageSolver::~GradientDamageSolver() = default;

NewtonReport GradientDamageSolver::solve(double top_displacement, double dt) {
  impl_->dt = dt;
  return impl_->newton(top_displacement);
}

NewtonReport GradientDamageSolver::solve_dissipation(double released, double dt) {
  impl_->dt = dt;
  return impl_->newton_constrained(true, released);
}

NewtonReport GradientDamageSolver::solve_neck(double shortening, double dt) {
  impl_->dt = dt;
  return impl_->newton_constrained(false, shortening);
}

double GradientDamageSolver::neck_shortening() const { return impl_->gauge(impl_->committed_solution); }

double GradientDamageSolver::platen_displacement() const { return impl_->top_displacement; }

double GradientDamageSolver::step_dissipation() const {
  const Impl& m = *impl_;
  return m.dissipation_of_iterate(m.dot(m.committed_full_residual, m.top_indicator),
                                  m.dot(m.full_residual, m.top_indicator));
}

void GradientDamageSolver::commit() { impl_->commit(); }

void GradientDamageSolver::reject() { impl_->reject(); }

std::string GradientDamageSolver::committed_state() const {
  const Impl& m = *impl_;
  std::ostringstream bytes;
  {
    boost::archive::binary_oarchive archive(bytes);
    archive << m.checkpoint_cells() << m.committed_top_displacement << m.dynamic_time << m.time << m.energy.external
            << m.energy.plastic << m.energy.damage << m.energy.confinement;
  }
  return bytes.str();
}

void GradientDamageSolver::restore_committed_state(const std::string& archive_bytes) {
  Impl& m = *impl_;
  std::istringstream bytes(archive_bytes);
  boost::archive::binary_iarchive archive(bytes);
  Impl::CheckpointCells cells;
  double top_displacement = 0.0;
  double dynamic_time = 0.0, time = 0.0;
  Impl::EnergySums energy;
  archive >> cells >> top_displacement >> dynamic_time >> time >> energy.external >> energy.plastic >> energy.damage >>
      energy.confinement;
  m.restore_cells(cells);
  m.solution = m.committed_solution;
  m.committed_top_displacement = m.top_displacement = top_displacement;
  m.dynamic_time = dynamic_time, m.time = time;  // the VTU's TIME goes on from the checkpoint's
  m.energy = energy;
}

unsigned GradientDamageSolver::processes() const { return impl_->n_ranks; }
bool GradientDamageSolver::first_process() const { return impl_->rank == 0; }

bool GradientDamageSolver::on_any_process(bool flag) const { return impl_->max_over_ranks(flag ? 1.0 : 0.0) > 0.0; }

int GradientDamageSolver::largest_on_processes(int value) const { return int(impl_->max_over_ranks(double(value))); }

Measures GradientDamageSolver::measures() const {
  const Impl& m = *impl_;
  Measures out;
  const double W = m.scene.geometry.width, sigma_c = m.scene.loading.confining;
  std::array<double, 2> reactions{};  // top, bottom
  for (unsigned i = 0; i < m.owned_dof.size(); ++i) {
    if (m.owned_dof[i].top_y) reactions[0] += m.committed_full_residual.local_element(i);
    if (m.owned_dof[i].bottom_y) reactions[1] += m.committed_full_residual.local_element(i);
  }
  m.sum_over_ranks(reactions.data(), reactions.size());
  const double top_reaction = reactions[0], bottom_reaction = reactions[1];
  const double H = m.scene.geometry.height;
  out.axial_strain = -m.committed_top_displacement / H;
  out.axial_force = top_reaction + sigma_c * W;
  out.bottom_force = sigma_c * W - bottom_reaction;
  out.axial_stress = out.axial_force / W;
  out.differential_stress = sigma_c - out.axial_stress;
  FEValues<2> values(m.fe, m.quadrature, update_JxW_values);
  FEFaceValues<2> face(m.fe, m.face_quadrature, update_JxW_values | update_quadrature_points);
  double q_sum = 0.0, volume = 0.0, excess_yy = 0.0;
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!m.owned(cell)) continue;
    values.reinit(cell);
    const std::vector<std::shared_ptr<PointHistory>>& points = m.cell_history[cell->active_cell_index()];
    for (unsigned q = 0; q < m.quadrature.size(); ++q) {
      const material::State& s = points[q]->committed;
      q_sum += material::von_mises(s.stress) * values.JxW(q);
      excess_yy += (s.stress(1, 1) - sigma_c) * values.JxW(q);
      volume += values.JxW(q);
      out.max_damage = std::max(out.max_damage, s.damage);
    }
    for (unsigned f = 0; f < cell->n_faces(); ++f)
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == top) {
        face.reinit(cell, f);
        // σ_yy of the cell's points, averaged: the face integral of a cell-wise constant.
        const double syy = m.cell_average(cell, [](const material::State& s) { return s.stress(1, 1); });
        for (unsigned q = 0; q < m.face_quadrature.size(); ++q) out.face_force += syy * face.JxW(q);
      }
  }
  m.for_each_point([&](const PointHistory& point) {
    out.elastic_energy +=
        point.weight * material::stored_energy(m.parameters_at(point), m.options.degradation, point.committed, sigma_c);
  });
  std::array<double, 5> sums{q_sum, volume, excess_yy, out.face_force, out.elastic_energy};
  m.sum_over_ranks(sums.data(), sums.size());
  q_sum = sums[0], volume = sums[1], excess_yy = sums[2], out.face_force = sums[3], out.elastic_energy = sums[4];
  out.max_damage = m.max_over_ranks(out.max_damage);
  out.von_mises = q_sum / volume;
  out.volume_force = excess_yy / H + sigma_c * W;
  if (m.dynamic) out.kinetic_energy = m.kinetic_energy();
  out.external_work = m.energy.external;
  out.plastic_dissipation = m.energy.plastic;
  out.damage_dissipation = m.energy.damage;
  out.confinement_plastic_work = m.energy.confinement;
  out.time = m.dynamic_time;
  return out;
}

double GradientDamageSolver::nonlocal_strain_at(double x, double y) const {
  const Impl& m = *impl_;
  if (!m.gradient) return m.cell_value_at(x, y, [](const material::State& s) { return s.kappa; });
  return m.value_at(x, y, [&m](const Impl::CellPoint& cell) {
    FEValues<2> values(m.fe, Quadrature<2>(cell.second), update_values);
    values.reinit(typename DoFHandler<2>::active_cell_iterator(&m.triangulation, cell.first->level(),
                                                                cell.first->index(), &m.dof_handler));
    std::vector<double> value(1);
    values[m.nonlocal].get_function_values(m.committed_solution, value);
    return value[0];
  });
}

double GradientDamageSolver::accumulated_plastic_strain_at(double x, double y) const {
  return impl_->cell_value_at(x, y, [](const material::State& s) { return s.accumulated_plastic_strain; });
}

double GradientDamageSolver::damage_at(double x, double y) const {
  return impl_->cell_value_at(x, y, [](const material::State& s) { return s.damage; });
}

// Every cell on every process, in the order of their keys: each process gives its own cells.
std::vector<CellSample> GradientDamageSolver::cell_samples() const {
  const Impl& m = *impl_;
  std::vector<std::pair<CellKey, std::array<double, 8>>> mine;
  for (const auto& cell : m.triangulation.active_cell_iterators())
    if (m.owned(cell))
      mine.push_back({cell->id().template to_binary<2>(),
                      {cell->center()[0], cell->center()[1], cell->extent_in_direction(0), cell->extent_in_direction(1),
                       m.cell_average(cell, [](const material::State& s) { return s.accumulated_plastic_strain; }),
                       m.cell_average(cell, [](const material::State& s) { return s.damage; }),
                       m.cell_average(cell, [](const material::State& s) { return s.pc; }),
                       m.cell_average(cell, [](const material::State& s) { return s.kappa; })}});
  std::vector<std::pair<CellKey, std::array<double, 8>>> all;
  for (auto& part : Utilities::MPI::all_gather(m.communicator, mine))
    all.insert(all.end(), part.begin(), part.end());
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CellSample> out;
  out.reserve(all.size());
  for (const auto& [key, v] : all) out.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  return out;
}

unsigned set_threads(int threads) {
  if (threads > 0) {
    MultithreadInfo::set_thread_limit(unsigned(threads));
    return MultithreadInfo::n_threads();
  }
  // deal.II counts the machine's cores; a process bound to fewer (by mpirun, taskset or a
  // scheduler) would run several threads on one core.
  cpu_set_t bound;
  unsigned cores = MultithreadInfo::n_cores();
  if (sched_getaffinity(0, sizeof bound, &bound) == 0) cores = std::min(cores, unsigned(std::max(1, CPU_COUNT(&bound))));
  if (Utilities::MPI::job_supports_mpi()) {  // the node's cores shared among the run's processes on it
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    const unsigned on_node = Utilities::MPI::n_mpi_processes(node);
    MPI_Comm_free(&node);
    cores = std::min(cores, std::max(1u, MultithreadInfo::n_cores() / on_node));
  }
  MultithreadInfo::set_thread_limit(cores);
  return MultithreadInfo::n_threads();
}

std::vector<double> GradientDamageSolver::nodal_field(const std::string& name) const {
  for (const auto& [field, f] : Impl::output_fields())
    if (field == name) {
      const PETScWrappers::MPI::Vector v = impl_->project(f);
      std::vector<double> values;
      for (const auto i : impl_->projection_owned) values.push_back(v(i));
      return values;
    }
  throw std::invalid_argument("no output field '" + name + "'");
}

namespace {
// The phases in the order of a Newton iteration, then the caller's; TimerOutput keeps them by name.
const std::vector<std::string> phase_order = {"setup", "assembly", "factorisation", "solve", "constraints", "output",
                                              "figures"};
}  // namespace

std::vector<PhaseTime> GradientDamageSolver::phase_times() const {
  const Impl& m = *impl_;
  const auto seconds = m.timer.get_summary_data(TimerOutput::total_wall_time);
  const auto calls = m.timer.get_summary_data(TimerOutput::n_calls);
  std::vector<PhaseTime> out;
  double timed = 0.0;
  for (const std::string& name : phase_order)
    if (const auto it = seconds.find(name); it != seconds.end()) {
      out.push_back({name, static_cast<unsigned long>(calls.at(name)), it->second});
      timed += it->second;
    }
  out.push_back({"material update (in assembly)", m.material_updates, m.material_seconds});
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - m.started).count();
  out.push_back({"other", 0, std::max(0.0, total - timed)});
  return out;
}

std::string GradientDamageSolver::phase_table() const {
  const Impl& m = *impl_;
  m.timer_text.str("");
  m.timer.print_summary();
  char line[160];
  std::snprintf(line, sizeof line, "of assembly: material update %.3g s in %lu point updates (summed over threads)\n",
                m.material_seconds, m.material_updates);
  return m.timer_text.str() + line + m.factorisation->describe();
}

void GradientDamageSolver::timed(const std::string& phase, const std::function<void()>& work) const {
  TimerOutput::Scope scope(impl_->timer, phase);
  work();
}

std::size_t GradientDamageSolver::dofs() const { return impl_->dof_handler.n_dofs(); }
std::size_t GradientDamageSolver::cells() const { return impl_->triangulation.n_global_active_cells(); }
double GradientDamageSolver::width() const { return impl_->scene.geometry.width; }
double GradientDamageSolver::height() const { return impl_->scene.geometry.height; }
double GradientDamageSolver::time() const { return impl_->time; }

std::string GradientDamageSolver::write_snapshot(const std::filesystem::path& folder, std::size_t index) const {
  const Impl& m = *impl_;
  DataOut<2> out;
  out.attach_dof_handler(m.dof_handler);
  std::vector<std::string> names = {"u", "u", "nonlocal_eq_strain"};
  std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds = {
      DataComponentInterpretation::component_is_part_of_vector, DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_scalar};
  out.add_data_vector(m.committed_solution, names, DataOut<2>::type_dof_data, kinds);
  // The material state projected to nodes (L2, continuous Q1), one field each.
  std::vector<PETScWrappers::MPI::Vector> nodal;
  for (const auto& [name, f] : Impl::output_fields()) nodal.push_back(m.project(f));
  for (std::size_t k = 0; k < nodal.size(); ++k)
    out.add_data_vector(m.projection_dofs, nodal[k], Impl::output_fields()[k].first);
  out.build_patches(unsigned(m.settings.degree_displacement));
  // The physical time goes in as VTK's TIME field; the pvd's timestep is γ_a, as in the SPH's XDMF.
  DataOutBase::VtkFlags flags(m.time);
  flags.physical_units = {{"u", "m"}, {"stress_xx", "Pa"}, {"stress_yy", "Pa"}, {"stress_zz", "Pa"},
                          {"stress_xy", "Pa"}, {"pc", "Pa"}};
  out.set_flags(flags);
  const std::string series = "solution", stem = series + "_" + std::to_string(index);  // deal.II's naming
  std::string listed = stem + ".vtu", failure;
  try {
    if (m.n_ranks == 1) {
      std::ofstream vtu(folder / listed);
      out.write_vtu(vtu);
      if (!vtu) failure = (folder / listed).string() + ": cannot write";
    } else {
      listed = std::filesystem::path(out.write_vtu_with_pvtu_record(folder.string() + "/", series, unsigned(index),
                                                                    m.communicator, numbers::invalid_unsigned_int, 0))
                   .filename()
                   .string();
    }
  } catch (const std::exception& e) {
    failure = folder.string() + ": cannot write " + stem + " (" + e.what() + ")";
  }
  if (m.failed_on_any_rank(failure)) throw std::runtime_error(failure);
  return listed;
}

}  // namespace crushband::fem
