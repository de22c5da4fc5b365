#include <deal.II/base/data_out_base.h>

#include <chrono>
#include <functional>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "crushband/fem/gradient_damage.hpp"
#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/io/interrupt.hpp"

namespace crushband::fem {

LoadPathResult follow_load_path(GradientDamageSolver& solver, const scene::Scene& scene, double target,
                                const std::function<bool(const NewtonReport&, double, double)>& on_step,
                                bool verbose) {
  const scene::FemSettings& f = *scene.fem;
  const double H = scene.geometry.height, direction = target >= 0.0 ? 1.0 : -1.0;
  LoadPathResult out;
  double strain = solver.measures().axial_strain, step_size = f.initial_step, dt = 0.0;
  // Once damage grows, [fem] control may switch from the platen displacement to the energy
  // released per step or to the neck shortening per step (`increment`).
  scene::PathControl mode = scene::PathControl::displacement;
  double increment = 0.0, first_increment = 0.0;
  int easy = 0;
  auto report = [&](const NewtonReport& r, const char* step, double size) {
    if (!verbose) return;
    std::fprintf(stderr, "gamma_a %.6e, %s %.3e: %s after %d:", strain, step, size, r.converged ? "converged" : "failed",
                 r.iterations);
    for (std::size_t k = 0; k < r.residuals.size(); ++k)
      std::fprintf(stderr, " (%.1e, %.1e)", r.residuals[k], r.nonlocal_residuals[k]);
    std::fprintf(stderr, "%s%s\n", r.failure.empty() ? "" : " ", r.failure.c_str());
  };
  auto stop = [&](const NewtonReport& r, const char* what, double size, double minimum) {
    char text[200];
    std::snprintf(text, sizeof text, "%s %.3g below its minimum %.3g at gamma_a = %.6g (", what, size, minimum, strain);
    out.diagnostic = text + r.failure + ")";
    out.reached = strain;
    return out;
  };
  while (direction * (target - strain) > std::abs(target) * 1e-12) {
    const double shortening_before = solver.neck_shortening();
    NewtonReport r;
    double d = 0.0;
    if (mode == scene::PathControl::displacement) {
      d = direction * std::min(step_size, direction * (target - strain));
      dt = std::abs(d) * H / scene.loading.platen_speed;
      r = solver.solve(-(strain + d) * H, dt);
      report(r, "dgamma", d);
      if (!r.converged) {
        solver.reject();
        ++out.cuts;
        step_size = 0.5 * std::abs(d);
        easy = 0;
        if (step_size < f.min_step) return stop(r, "load step", step_size, f.min_step);
        continue;
      }
    } else {
      const bool dissipation = mode == scene::PathControl::dissipation;
      r = dissipation ? solver.solve_dissipation(increment, dt)
                      : solver.solve_neck(solver.neck_shortening() + increment, dt);
      report(r, dissipation ? "released" : "neck shortening +", increment);
      if (!r.converged) {
        solver.reject();
        ++out.cuts;
        increment *= 0.5;
        easy = 0;
        // The smallest increment: the first one scaled as min_step is to initial_step.
        const double minimum = first_increment * f.min_step / f.initial_step;
        if (increment < minimum) return stop(r, dissipation ? "released energy" : "neck shortening step", increment, minimum);
        continue;
      }
      d = -solver.platen_displacement() / H - strain;
    }
    // Only a displacement step that may hand over to the path control needs its dissipation.
    const bool may_switch = mode == scene::PathControl::displacement && f.control != scene::PathControl::displacement;
    const double dissipated = may_switch ? solver.step_dissipation() : 0.0;
    solver.commit();
    strain += d;
    ++out.steps;
    out.newton_iterations += r.iterations;
    out.reached = strain;
    if (!on_step(r, strain, d)) return out;
    easy = r.iterations <= 4 ? easy + 1 : 0;
    if (mode != scene::PathControl::displacement) {
      if (easy >= 3) increment *= 1.5, easy = 0;
      continue;
    }
    if (easy >= 3) step_size = std::min(1.5 * step_size, f.initial_step), easy = 0;
    // Once damage grows, the path is followed by the energy dissipated per step (it keeps growing
    // through a snap-back, the platen displacement does not) or by the neck shortening.
    if (may_switch && solver.measures().max_damage > 0.0 && dissipated > 0.0) {
      mode = f.control;
      increment = mode == scene::PathControl::dissipation ? dissipated : solver.neck_shortening() - shortening_before;
      first_increment = increment;
    }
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
}  // namespace

RunSummary run(const scene::Scene& scene, const RunOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  set_threads(o.threads);
  std::filesystem::create_directories(o.out);
  std::ofstream(o.out / "scene.toml") << scene.text;
  GradientDamageSolver solver(scene);
  RunSummary summary;
  summary.dofs = solver.dofs();
  summary.cells = solver.cells();
  const double final_strain = scene.loading.final_strain;
  const double output_interval = scene.sph ? scene.sph->output_interval : final_strain / 20.0;

  io::CsvWriter curve(o.out / "curve.csv",
                         {"step", "axial_strain", "axial_force", "axial_stress", "differential_stress", "von_mises_q",
                          "bottom_force", "face_force", "max_damage", "newton_iterations", "load_step"});
  auto record = [&](long step, int iterations, double load_step) {
    const Measures m = solver.measures();
    curve.row({double(step), m.axial_strain, m.axial_force, m.axial_stress, m.differential_stress, m.von_mises,
               m.bottom_force, m.face_force, m.max_damage, double(iterations), load_step});
    if (m.differential_stress > summary.peak_differential_stress) {
      summary.peak_differential_stress = m.differential_stress;
      summary.strain_at_peak = m.axial_strain;
    }
  };
  std::vector<std::pair<double, std::string>> outputs;
  auto snapshot = [&](double strain) {
    const std::string name = "solution_" + std::to_string(outputs.size()) + ".vtu";
    solver.write_vtu(o.out / name);
    outputs.emplace_back(strain, name);
    write_pvd(o.out / "solution.pvd", outputs);
  };
  record(0, 0, 0.0);
  snapshot(0.0);

  std::optional<io::InterruptGuard> interrupt(std::in_place);
  double next_output = output_interval;
  long step = 0;
  const LoadPathResult path = follow_load_path(
      solver, scene, final_strain,
      [&](const NewtonReport& r, double strain, double d) {
        record(++step, r.iterations, d);
        if (strain >= next_output * (1.0 - 1e-9)) {
          snapshot(strain);
          next_output += output_interval;
        }
        if (!o.verbose)
          std::cerr << "\rFEM step " << step << "  gamma_a " << 100.0 * strain << " %  Newton " << r.iterations
                    << "  dgamma " << d << "      " << std::flush;
        return !interrupt->requested();
      },
      o.verbose);
  summary.steps = path.steps;
  summary.newton_iterations = path.newton_iterations;
  summary.cuts = path.cuts;
  summary.stopped = !path.completed && !interrupt->requested();
  summary.diagnostic = path.diagnostic;
  const double strain = path.reached;
  summary.interrupted = interrupt->requested();
  interrupt.reset();
  std::cerr << "\n";
  if (outputs.back().first != strain) snapshot(strain);
  {
    io::CsvWriter cells(o.out / "final_cells.csv", {"x", "y", "eps_acc_p", "damage", "pc", "kappa"});
    for (const CellSample& c : solver.cell_samples()) cells.row({c.x, c.y, c.accumulated_plastic_strain, c.damage, c.pc, c.kappa});
  }
  if (o.figures) {
    const std::string name = io::plain_text(scene.name);
    const auto c = o.out / "curve.csv";
    io::write_figure(o.out / "force_strain.png",
                        {{name + " (FEM): differential stress against axial strain", "axial strain γ_a [%]",
                          "stress [MPa]", "",
                          {{c, "axial_strain", "differential_stress", "q_d = σ_c − F/W", 100.0, 1e-6},
                           {c, "axial_strain", "von_mises_q", "volume-averaged von Mises q", 100.0, 1e-6}}}});
    io::write_particle_maps(o.out / "final_state.png", o.out / "final_cells.csv", "x", "y",
                               {{"accumulated plastic strain ε^p_{acc}", "eps_acc_p"}, {"damage d", "damage"}}, 1e3,
                               "[mm]");
  }
  summary.final_strain = strain;
  summary.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return summary;
}

}  // namespace crushband::fem
