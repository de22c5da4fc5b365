#include <unistd.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <functional>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "crushband/fem/checkpoint.hpp"
#include "crushband/fem/gradient_damage.hpp"
#include "crushband/io/csv.hpp"
#include "crushband/io/run_summary.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/io/interrupt.hpp"
#include "crushband/material/energy.hpp"
#include "parallel_runtime.hpp"

namespace crushband::fem {

LoadPathState load_path_start(const GradientDamageSolver& solver, const scene::Scene& scene) {
  LoadPathState s;
  s.strain = solver.measures().axial_strain;
  s.step_size = scene.fem->initial_step;
  return s;
}

namespace {

// After a converged step: a larger increment after three easy ones and, once damage grows, the
// hand-over from the platen displacement to [fem] control (the energy dissipated per step keeps
// growing through a snap-back, the platen displacement does not; so does the neck shortening).
void adapt_after_step(LoadPathState& s, const NewtonReport& r, const GradientDamageSolver& solver,
                      const scene::FemSettings& f, double dissipated, double shortening_before) {
  s.easy_steps = r.iterations <= easy_step_iterations ? s.easy_steps + 1 : 0;
  if (s.mode != scene::PathControl::displacement) {
    if (s.easy_steps >= 3) s.increment *= 1.5, s.easy_steps = 0;
    return;
  }
  if (s.easy_steps >= 3) s.step_size = std::min(1.5 * s.step_size, f.initial_step), s.easy_steps = 0;
  if (f.control != scene::PathControl::displacement && solver.measures().max_damage > 0.0 && dissipated > 0.0) {
    s.mode = f.control;
    s.increment = s.mode == scene::PathControl::dissipation ? dissipated : solver.neck_shortening() - shortening_before;
    s.first_increment = s.increment;
  }
}

// --verbose: one load step's Newton residuals (u, ε̄) on stderr.
void print_newton_report(const NewtonReport& r, double strain, const char* step, double size) {
  std::fprintf(stderr, "gamma_a %.6e, %s %.3e: %s after %d:", strain, step, size, r.converged ? "converged" : "failed",
               r.iterations);
  for (std::size_t k = 0; k < r.residuals.size(); ++k)
    std::fprintf(stderr, " (%.1e, %.1e)", r.residuals[k], r.nonlocal_residuals[k]);
  std::fprintf(stderr, "%s%s\n", r.failure.empty() ? "" : " ", r.failure.c_str());
}

// Why a path stopped: its step fell below the minimum, after the Newton failure `r`.
std::string below_minimum(const NewtonReport& r, const char* what, double size, double minimum, double strain) {
  char text[200];
  std::snprintf(text, sizeof text, "%s %.3g below its minimum %.3g at gamma_a = %.6g (", what, size, minimum, strain);
  return text + r.failure + ")";
}

// A step that did not converge: the solver back to the last committed state, the count of cuts
// up, and no run of easy steps (the caller has halved the step).
void reject_step(GradientDamageSolver& solver, LoadPathState& s) {
  solver.reject();
  ++s.cuts;
  s.easy_steps = 0;
}

}  // namespace

LoadPathResult follow_load_path(GradientDamageSolver& solver, const scene::Scene& scene, double target,
                                LoadPathState& s,
                                const std::function<bool(const NewtonReport&, double, double)>& on_step,
                                bool verbose) {
  const scene::FemSettings& f = *scene.fem;
  const double H = scene.geometry.height, direction = target >= 0.0 ? 1.0 : -1.0;
  LoadPathResult out;
  auto report = [&](const NewtonReport& r, const char* step, double size) {
    if (verbose) print_newton_report(r, s.strain, step, size);
  };
  auto stop = [&](const NewtonReport& r, const char* what, double size, double minimum) {
    out.diagnostic = below_minimum(r, what, size, minimum, s.strain);
    return out;
  };
  while (direction * (target - s.strain) > std::abs(target) * 1e-12) {
    const double shortening_before = solver.neck_shortening();
    NewtonReport r;
    double d = 0.0;
    if (s.mode == scene::PathControl::displacement) {
      d = direction * std::min(s.step_size, direction * (target - s.strain));
      s.dt = std::abs(d) * H / scene.loading.platen_speed;
      r = solver.solve(-(s.strain + d) * H, s.dt);
      report(r, "dgamma", d);
      if (!r.converged) {
        s.step_size = 0.5 * std::abs(d);
        reject_step(solver, s);
        if (s.step_size < f.min_step) return stop(r, "load step", s.step_size, f.min_step);
        continue;
      }
    } else {
      const bool dissipation = s.mode == scene::PathControl::dissipation;
      r = dissipation ? solver.solve_dissipation(s.increment, s.dt)
                      : solver.solve_neck(solver.neck_shortening() + s.increment, s.dt);
      report(r, dissipation ? "released" : "neck shortening +", s.increment);
      if (!r.converged) {
        s.increment *= 0.5;
        reject_step(solver, s);
        // The smallest increment: the first one scaled as min_step is to initial_step.
        const double minimum = s.first_increment * f.min_step / f.initial_step;
        if (s.increment < minimum)
          return stop(r, dissipation ? "released energy" : "neck shortening step", s.increment, minimum);
        continue;
      }
      d = -solver.platen_displacement() / H - s.strain;
    }
    // Only a displacement step that may hand over to the path control needs its dissipation.
    const bool may_switch = s.mode == scene::PathControl::displacement && f.control != scene::PathControl::displacement;
    const double dissipated = may_switch ? solver.step_dissipation() : 0.0;
    solver.commit();
    s.strain += d;
    ++s.steps;
    s.newton_iterations += r.iterations;
    adapt_after_step(s, r, solver, f, dissipated, shortening_before);
    if (!on_step(r, s.strain, d)) return out;
  }
  out.completed = true;
  return out;
}

namespace {
// ParaView's index of the VTU series, timestep γ_a; replaced whole, so it is never half written.
void write_pvd(const std::filesystem::path& file, const std::vector<std::pair<double, std::string>>& outputs) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out.precision(17);  // γ_a as curve.csv has it
    dealii::DataOutBase::write_pvd_record(out, outputs);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, file);
}

// The curve, and the cells' values at the end drawn as the cells themselves (filled rectangles).
void write_figures(const std::filesystem::path& dir, const scene::Scene& scene, double strain) {
  const std::string name = io::plain_text(scene.name);
  const auto c = dir / "curve.csv";
  io::write_figure(dir / "force_strain.png",
                   {{name + " (FEM): differential stress against axial strain", "axial strain γ_a [%]", "stress [MPa]", "",
                     {{c, "axial_strain", "differential_stress", "q_d = σ_c − F/W", 100.0, 1e-6},
                      {c, "axial_strain", "von_mises_q", "volume-averaged von Mises q", 100.0, 1e-6}}}});
  char at[48];
  std::snprintf(at, sizeof at, " (FEM) at γ_a = %.2f %%", 100.0 * strain);
  const io::MapData cells{dir / "final_cells.csv", "x", "y", 0.0, "width", "height"};
  io::write_maps(dir / "final_state.png", {name + at,
                                           {{cells, "accumulated plastic strain ε^p_{acc}", "eps_acc_p", 1.0, 0.0, {}},
                                            {cells, "damage d", "damage", 1.0, 0.0, 1.0}}});
}

const std::vector<std::string> curve_columns = {
    "step",        "axial_strain", "axial_force", "axial_stress",      "differential_stress", "von_mises_q",
    "bottom_force", "face_force",  "max_damage",  "newton_iterations", "load_step", "kinetic_energy",
    "external_work", "confinement_work", "ekin_over_wext", "ekin_over_work", "time"};

// The samples and measures are gathered on every process; the first writes them.
void write_final_outputs(const scene::Scene& scene, const GradientDamageSolver& solver, const RunOptions& o) {
  solver.timed("output", [&] {
    const std::vector<CellSample> samples = solver.cell_samples();
    if (!solver.first_process()) return;
    io::CsvWriter cells(o.out / "final_cells.csv", {"x", "y", "width", "height", "eps_acc_p", "damage", "pc", "kappa"});
    for (const CellSample& c : samples)
      cells.row({c.x, c.y, c.width, c.height, c.accumulated_plastic_strain, c.damage, c.pc, c.kappa});
  });
  const double strain = solver.measures().axial_strain;
  if (o.figures && solver.first_process()) solver.timed("figures", [&] { write_figures(o.out, scene, strain); });
}

// How the run ended: interrupted by the signal (0: none), stopped short, or finished.
RunSummary summary_of(const GradientDamageSolver& solver, const RunProgress& p, const LoadPathResult& path,
                      int signal_number) {
  RunSummary summary;
  summary.interrupted = signal_number != 0;
  summary.signal_number = signal_number;
  summary.stopped = !path.completed && !summary.interrupted;
  summary.first_process = solver.first_process();
  summary.processes = solver.processes();
  summary.dofs = solver.dofs();
  summary.cells = solver.cells();
  summary.steps = p.path.steps;
  summary.newton_iterations = p.path.newton_iterations;
  summary.cuts = p.path.cuts;
  summary.diagnostic = path.diagnostic;
  summary.peak_differential_stress = p.peak_differential_stress;
  summary.strain_at_peak = p.strain_at_peak;
  summary.max_ekin_over_wext = p.max_ekin_over_wext;
  summary.max_ekin_over_work = p.max_ekin_over_work;
  summary.final_strain = p.path.strain;
  summary.wall_seconds = p.wall_seconds;
  summary.phases = solver.phase_times();
  summary.phase_table = solver.phase_table();
  return summary;
}

// One row of curve.csv (written by the first process) after a converged load step, and the peak so far.
void record_curve_row(io::CsvWriter* curve, const GradientDamageSolver& solver, RunProgress& p, int iterations,
                      double load_step) {
  const Measures m = solver.measures();
  const double ekin_over_wext = material::kinetic_over_work(m.kinetic_energy, m.external_work);
  const double ekin_over_work =
      material::kinetic_over_work(m.kinetic_energy, m.external_work + m.confinement_plastic_work);
  if (curve)
    curve->row({double(p.path.steps), m.axial_strain, m.axial_force, m.axial_stress, m.differential_stress, m.von_mises,
             m.bottom_force, m.face_force, m.max_damage, double(iterations), load_step, m.kinetic_energy,
             m.external_work, m.confinement_plastic_work, ekin_over_wext, ekin_over_work, m.time});
  p.max_ekin_over_wext = std::max(p.max_ekin_over_wext, ekin_over_wext);
  p.max_ekin_over_work = std::max(p.max_ekin_over_work, ekin_over_work);
  if (m.differential_stress > p.peak_differential_stress) {
    p.peak_differential_stress = m.differential_stress;
    p.strain_at_peak = m.axial_strain;
  }
}

using clock = std::chrono::steady_clock;

// On a terminal one line rewritten in place; a log gets no '\r' and the last line only.
void show_progress(long steps, double strain, int iterations, double load_step) {
  std::cerr << "\rFEM step " << steps << "  gamma_a " << 100.0 * strain << " %  Newton " << iterations << "  dgamma "
            << load_step << "      " << std::flush;
}

// The run in its folder: the solver, its curve, VTU series and checkpoints, load step by load step.
// On N processes all of them compute, the first writes.
RunSummary run_in_folder(const scene::Scene& scene, const RunOptions& o) {
  const auto start = clock::now();
  // From the start, so that a signal during the setup still ends in a checkpoint.
  std::optional<io::InterruptGuard> interrupt(std::in_place);
  set_threads(o.threads);
  GradientDamageSolver solver(scene);
  const double final_strain = scene.loading.final_strain;
  const double output_interval = scene.sph ? scene.sph->output_interval : final_strain / 20.0;
  const auto checkpoint_file = o.out / "checkpoint";
  RunProgress p;
  if (o.resume) p = read_checkpoint(checkpoint_file, scene, solver);
  else p.path = load_path_start(solver, scene), p.next_output = output_interval;
  const double earlier_seconds = p.wall_seconds;
  const bool writes = solver.first_process();
  // A resumed curve drops the rows written after its checkpoint.
  std::optional<io::CsvWriter> curve;
  if (writes && o.resume) curve.emplace(o.out / "curve.csv", curve_columns, double(p.path.steps));
  else if (writes) curve.emplace(o.out / "curve.csv", curve_columns);
  auto record = [&](int iterations, double load_step) {
    solver.timed("output", [&] { record_curve_row(curve ? &*curve : nullptr, solver, p, iterations, load_step); });
  };
  auto snapshot = [&](double strain) {
    solver.timed("output", [&] {
      p.outputs.emplace_back(strain, solver.write_snapshot(o.out, p.outputs.size()));
      if (writes) write_pvd(o.out / "solution.pvd", p.outputs);
    });
  };
  auto checkpoint = [&] {
    p.wall_seconds = earlier_seconds + std::chrono::duration<double>(clock::now() - start).count();
    solver.timed("output", [&] { write_checkpoint(checkpoint_file, scene, solver, p); });
  };
  if (!o.resume) record(0, 0.0), snapshot(0.0);
  else if (writes) write_pvd(o.out / "solution.pvd", p.outputs);  // the entries up to the checkpoint

  const bool terminal = writes && isatty(STDERR_FILENO);
  const LoadPathResult path = follow_load_path(
      solver, scene, final_strain, p.path,
      [&](const NewtonReport& r, double strain, double d) {
        record(r.iterations, d);
        if (p.output_due(strain, output_interval)) {
          snapshot(strain);
          checkpoint();
        }
        if (!o.verbose && terminal) show_progress(p.path.steps, strain, r.iterations, d);
        // Every process stops at the same step when any of them is signalled.
        return !solver.on_any_process(interrupt->requested());
      },
      o.verbose && writes);
  const int signal_number = solver.largest_on_processes(interrupt->signal_number());
  interrupt.reset();
  if (terminal) std::cerr << "\n";
  if (writes) std::cerr << "FEM step " << p.path.steps << "  gamma_a " << 100.0 * p.path.strain << " %\n";
  if (p.outputs.back().first != p.path.strain) snapshot(p.path.strain);
  checkpoint();
  write_final_outputs(scene, solver, o);
  return summary_of(solver, p, path, signal_number);
}

io::RunRecord record_of(io::RunRecord r, const RunSummary& s) {
  r.steps = s.steps, r.size = long(s.dofs), r.processes = long(s.processes);
  for (const PhaseTime& phase : s.phases) r.phase_seconds.emplace_back(phase.name, phase.seconds);
  r.final_strain = s.final_strain;
  r.peak_differential_stress = s.peak_differential_stress, r.strain_at_peak = s.strain_at_peak;
  r.max_ekin_over_wext = s.max_ekin_over_wext;
  r.max_ekin_over_work = s.max_ekin_over_work;
  return r;
}

}  // namespace

RunSummary run(const scene::Scene& scene, const RunOptions& o) {
  // MPI and PETSc first: they reset the signal handlers the run installs.
  start_parallel_runtime();
  std::optional<io::OwnedRun> owned;
  std::exception_ptr refused;
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) try {
      owned.emplace(io::OwnedRun::Start{o.out, o.resume, o.overwrite, scene.text,
                                        {.solver = "fem",
                                         .scene_name = scene.name,
                                         .scene_file = scene.file.string(),
                                         .version = o.version,
                                         .commit = o.commit,
                                         .target_strain = scene.loading.final_strain,
                                         .processes = long(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD))}});
    } catch (...) {
      refused = std::current_exception();
    }
  // The first process owns the folder; the others stop with it when it cannot.
  if (dealii::Utilities::MPI::max(refused ? 1 : 0, MPI_COMM_WORLD) > 0) {
    if (refused) std::rethrow_exception(refused);
    throw std::runtime_error(o.out.string() + ": the first process could not take the run folder");
  }
  RunSummary s;
  try {
    s = run_in_folder(scene, o);
  } catch (const std::exception& e) {
    if (owned) owned->end_after_error(owned->record(), "failed", e);
    throw;
  }
  if (!owned) return s;
  const std::string status = s.interrupted ? "interrupted" : s.stopped ? "stopped" : "finished";
  const std::string reason = s.interrupted ? "signal " + std::to_string(s.signal_number) : s.diagnostic;
  owned->end(record_of(owned->record(), s), status, reason);
  return s;
}

}  // namespace crushband::fem
