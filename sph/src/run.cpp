#include "crushband/sph/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <optional>

#include "crushband/io/csv.hpp"
#include "crushband/io/run_summary.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/io/hdf5.hpp"
#include "crushband/io/interrupt.hpp"
#include "crushband/io/particle_snapshots.hpp"
#include "crushband/sph/solver.hpp"

namespace crushband::sph {

namespace {

const std::vector<std::string> specimen_curve_columns = {
    "step", "time", "axial_strain", "axial_force", "axial_stress", "differential_stress", "von_mises_q",
    "bottom_force", "kinetic_energy", "external_work", "confinement_work", "ekin_over_wext", "ekin_over_work",
    "max_damage", "crushed_fraction"};
// The clamped plate has no platen: its curve is the tip's deflection and the energies.
const std::vector<std::string> plate_curve_columns = {"step",           "time",           "tip_deflection",
                                                      "kinetic_energy", "elastic_energy", "viscous_work"};

const std::vector<std::string>& curve_columns(const scene::Scene& s) {
  return s.geometry.plate ? plate_curve_columns : specimen_curve_columns;
}

io::TimeAxis time_axis(const scene::Scene& s) {
  return s.geometry.plate ? io::TimeAxis::time : io::TimeAxis::axial_strain;
}

std::vector<double> curve_row(const Solver& s, const Measures& m) {
  if (s.scene().geometry.plate)
    return {double(s.step_count()), s.time(), m.tip_deflection, m.kinetic_energy, m.elastic_energy, m.viscous_work};
  return {double(s.step_count()), s.time(), m.axial_strain, m.axial_force, m.axial_stress, m.differential_stress,
          m.von_mises, m.bottom_force, m.kinetic_energy, m.external_work, m.confinement_plastic_work, m.quasi_static,
          m.ekin_over_work, m.max_damage, m.crushed_fraction};
}

// The fields of a snapshot, in reusable buffers (one per field, particle-major).
class SnapshotFields {
 public:
  explicit SnapshotFields(std::size_t n) : position_(2 * n), velocity_(3 * n), stress_(9 * n), strain_(9 * n) {
    for (auto* v : {&damage_, &kappa_, &pc_, &plastic_, &density_, &nonlocal_, &kind_}) v->assign(n, 0.0);
  }
  void write(io::ParticleSnapshots& out, const Solver& s) {
    const Particles& p = s.particles();
    const std::size_t n = std::size_t(p.x.cols());
    for (std::size_t i = 0; i < n; ++i) {
      position_[2 * i] = p.x(0, Eigen::Index(i));
      position_[2 * i + 1] = p.x(1, Eigen::Index(i));
      velocity_[3 * i] = p.v(0, Eigen::Index(i));
      velocity_[3 * i + 1] = p.v(1, Eigen::Index(i));
      density_[i] = p.rho[i];
      kind_[i] = double(p.kind[i]);
      const bool domain = i < std::size_t(p.domain);
      const material::State* st = domain ? &p.state[i] : nullptr;
      for (std::size_t c = 0; c < 9; ++c) {  // row-major
        stress_[9 * i + c] = p.stress[i](Eigen::Index(c / 3), Eigen::Index(c % 3));
        strain_[9 * i + c] = domain ? st->strain(Eigen::Index(c / 3), Eigen::Index(c % 3)) : 0.0;
      }
      damage_[i] = domain ? st->damage : 0.0;
      kappa_[i] = domain ? st->kappa : 0.0;
      pc_[i] = domain ? st->pc : 0.0;
      plastic_[i] = domain ? st->accumulated_plastic_strain : 0.0;
      nonlocal_[i] = domain ? p.nonlocal_strain[i] : 0.0;
    }
    using io::FieldType;
    const io::ParticleField fields[] = {
        {"velocity", FieldType::vector, velocity_}, {"stress", FieldType::tensor, stress_},
        {"strain", FieldType::tensor, strain_},     {"damage", FieldType::scalar, damage_},
        {"kappa", FieldType::scalar, kappa_},       {"pc", FieldType::scalar, pc_},
        {"eps_acc_p", FieldType::scalar, plastic_}, {"density", FieldType::scalar, density_},
        {"nonlocal_eq_strain", FieldType::scalar, nonlocal_}, {"kind", FieldType::scalar, kind_}};
    out.write({s.step_count(), s.measures().axial_strain, s.time()}, position_, fields);
  }

 private:
  std::vector<double> position_, velocity_, stress_, strain_, damage_, kappa_, pc_, plastic_, density_, nonlocal_,
      kind_;
};

void write_final_particles(const std::filesystem::path& file, const Solver& s) {
  io::CsvWriter csv(file, {"x", "y", "eps_acc_p", "damage", "pc", "kappa"});
  const Particles& p = s.particles();
  for (int i = 0; i < int(p.domain); ++i)
    csv.row({p.x(0, i), p.x(1, i), p.state[i].accumulated_plastic_strain, p.state[i].damage, p.state[i].pc,
             p.state[i].kappa});
}

std::string strain_text(double strain) {
  char text[48];
  std::snprintf(text, sizeof text, "γ_a = %.2f %%", 100.0 * strain);
  return text;
}

// The snapshots of particles.h5 that show the band forming: those nearest to five evenly spaced
// steps after the last snapshot without plastic strain (after the unloaded first one when only
// the last has any), the last among them.
std::vector<std::string> band_snapshot_groups(const io::Hdf5File& h5) {
  std::vector<std::string> groups;
  std::vector<double> steps;
  for (const std::string& name : h5.children("/snapshots")) {
    groups.push_back("/snapshots/" + name);
    steps.push_back(std::stod(h5.read_attribute(groups.back(), "step")));
  }
  auto plastic = [&](std::size_t i) {
    const std::vector<double> e = h5.read(groups[i] + "/eps_acc_p");
    return std::any_of(e.begin(), e.end(), [](double v) { return v > 0.0; });
  };
  std::size_t before = 0;  // the last snapshot without plastic strain
  for (std::size_t i = 1; i + 1 < groups.size() && !plastic(i); ++i) before = i;
  if (before + 2 == groups.size()) before = 0;
  constexpr int panels = 5;
  std::vector<std::string> picked;
  for (int k = 1; k <= panels; ++k) {
    const double target = steps[before] + (steps.back() - steps[before]) * k / panels;
    const auto nearest = std::min_element(steps.begin(), steps.end(), [&](double a, double b) {
      return std::abs(a - target) < std::abs(b - target);
    });
    const std::string& group = groups[std::size_t(nearest - steps.begin())];
    if (picked.empty() || picked.back() != group) picked.push_back(group);
  }
  return picked;
}

// bands.png: ε^p_acc of the specimen at the snapshots of band_snapshot_groups, on one colour
// range so that its growth shows; the tables drawn go to figures_data/.
void write_band_series(const std::filesystem::path& dir, const std::string& name, double spacing) {
  const io::Hdf5File h5(dir / "particles.h5", io::Hdf5File::Mode::read);
  const auto curve = io::read_csv(dir / "curve.csv");
  const std::vector<double>& steps = curve.at("step");
  std::filesystem::create_directories(dir / "figures_data");
  io::MapFigure figure{name + " (SPH): accumulated plastic strain ε^p_{acc} as the band forms", {}, true};
  figure.width = 1500, figure.height = 680;
  for (const std::string& group : band_snapshot_groups(h5)) {
    const long step = std::stol(h5.read_attribute(group, "step"));
    const std::filesystem::path csv = dir / "figures_data" / ("bands_step_" + std::to_string(step) + ".csv");
    {
      io::CsvWriter table(csv, {"x", "y", "eps_acc_p"});
      const std::vector<double> x = h5.read(group + "/position"), plastic = h5.read(group + "/eps_acc_p"),
                                kind = h5.read(group + "/kind");
      for (std::size_t i = 0; i < kind.size(); ++i)
        if (kind[i] == double(ParticleKind::domain)) table.row({x[2 * i], x[2 * i + 1], plastic[i]});
    }
    const auto row = std::find(steps.begin(), steps.end(), double(step));
    const std::string title = row == steps.end() ? "step " + std::to_string(step)
                                                 : strain_text(curve.at("axial_strain")[std::size_t(row - steps.begin())]);
    figure.panels.push_back({{csv, "x", "y", spacing}, title, "eps_acc_p", 1.0, 0.0, {}});
  }
  io::write_maps(dir / "bands.png", figure);
}

// tip_deflection.png: the clamped plate's tip against time, and its energies on the right axis.
void write_plate_figure(const std::filesystem::path& dir, const scene::Scene& scene) {
  const std::filesystem::path curve = dir / "curve.csv";
  io::write_figure(dir / "tip_deflection.png",
                   {{io::plain_text(scene.name) + ": tip deflection and energies against time", "time t [s]",
                     "tip deflection [mm]", "energy [J/m]",
                     {{curve, "time", "tip_deflection", "tip deflection", 1.0, 1e3},
                      {curve, "time", "kinetic_energy", "E_{kin}", 1.0, 1.0, true},
                      {curve, "time", "elastic_energy", "W_{el}", 1.0, 1.0, true}}}});
}

void write_figures(const std::filesystem::path& dir, const scene::Scene& scene, double strain) {
  if (scene.geometry.plate) return write_plate_figure(dir, scene);
  const std::string name = io::plain_text(scene.name);
  const std::filesystem::path curve = dir / "curve.csv";
  io::write_figure(dir / "force_strain.png",
                      {{name + ": differential stress against axial strain", "axial strain γ_a [%]", "stress [MPa]",
                        "E_{kin}/W_{ext}",
                        {{curve, "axial_strain", "differential_stress", "q_d = σ_c − F/W", 100.0, 1e-6},
                         {curve, "axial_strain", "von_mises_q", "particle-averaged von Mises q", 100.0, 1e-6},
                         {curve, "axial_strain", "ekin_over_wext", "E_{kin}/W_{ext}", 100.0, 1.0, true}}}});
  const io::MapData particles{dir / "final_particles.csv", "x", "y", scene.sph->spacing};
  io::write_maps(dir / "final_state.png",
                 {name + " (SPH) at " + strain_text(strain),
                  {{particles, "accumulated plastic strain ε^p_{acc}", "eps_acc_p", 1.0, 0.0, {}},
                   {particles, "damage d", "damage", 1.0, 0.0, 1.0}}});
  write_band_series(dir, name, scene.sph->spacing);
}

std::string duration(double seconds) {
  char text[32];
  const long s = long(seconds);
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  return text;
}

// The progress of this invocation (its steps, and the time they leave) on stderr: on a terminal
// one line rewritten in place each second; in a log file a plain line every 30 s and one at the
// end, never a '\r'.
class ProgressLine {
 public:
  ProgressLine(long first_step, long planned_steps)
      : terminal_(isatty(STDERR_FILENO)), first_step_(first_step), planned_(planned_steps) {}
  void update(const Solver& s) {
    if (clock::now() - last_ > std::chrono::seconds(terminal_ ? 1 : 30)) print(s);
  }
  // The last line (where the run stopped), and a line end on a terminal.
  void finish(const Solver& s) {
    if (s.step_count() > first_step_) print(s);
    if (terminal_) std::cerr << "\n" << std::flush;
  }

 private:
  using clock = std::chrono::steady_clock;
  void print(const Solver& s) {
    last_ = clock::now();
    const long done = s.step_count() - first_step_;
    const double rate = double(done) / std::chrono::duration<double>(last_ - start_).count();
    const Measures m = s.measures();
    char line[200];
    std::snprintf(line, sizeof line, "step %ld/%ld  γ_a %.4f %%  F %.4g N/m  Ekin/W %.2e  remaining %s", done,
                  planned_, 100.0 * m.axial_strain, m.axial_force, m.ekin_over_work,
                  duration(double(planned_ - done) / rate).c_str());
    std::cerr << (terminal_ ? "\r" : "") << line << (terminal_ ? "   " : "\n") << std::flush;
  }
  bool terminal_;
  long first_step_, planned_;
  clock::time_point start_ = clock::now(), last_ = start_;
};

// The peak and the largest kinetic ratios of the rows a resumed run keeps.
void summarise_kept_curve(const std::filesystem::path& curve_csv, RunSummary& summary) {
  const auto t = io::read_csv(curve_csv);
  const auto &strain = t.at("axial_strain"), &q = t.at("differential_stress"), &quasi = t.at("ekin_over_wext"),
             &over_work = t.at("ekin_over_work");
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (q[k] > summary.peak_differential_stress) summary.peak_differential_stress = q[k], summary.strain_at_peak = strain[k];
    summary.max_quasi_static = std::max(summary.max_quasi_static, quasi[k]);
    summary.max_ekin_over_work = std::max(summary.max_ekin_over_work, over_work[k]);
  }
}

using clock = std::chrono::steady_clock;

void warn_if_gradient_form_amplifies_noise(const Solver& solver, const scene::Scene& scene) {
  if (const double f = solver.gradient_checkerboard_factor(); f < 0.0)
    std::cerr << "crushband: warning: " << scene.file.string() << ": with this l the gradient form (Eq. 33) "
              << (f < -1.0 ? "amplifies" : "flips the sign of") << " particle-scale noise in ε_eq (factor " << f
              << " on the checkerboard mode; keep l below about 0.6Δ at k_h = 1.5, or use the integral model)\n";
}

// The curve, the snapshots and the checkpoint of a run, with at most one curve row and one
// snapshot per step (a resumed run already holds its checkpoint's).
class RunOutputs {
 public:
  RunOutputs(const scene::Scene& scene, const RunOptions& o, const Solver& solver, RunSummary& summary)
      : curve_(o.resume ? io::CsvWriter(o.out / "curve.csv", curve_columns(scene), double(solver.step_count()))
                        : io::CsvWriter(o.out / "curve.csv", curve_columns(scene))),
        snapshots_(o.resume ? io::ParticleSnapshots(o.out / "particles.h5", solver.step_count(), time_axis(scene))
                            : io::ParticleSnapshots(o.out / "particles.h5", scene.text, o.version, time_axis(scene))),
        fields_(std::size_t(solver.particles().x.cols())),
        checkpoint_(o.out / "checkpoint.h5"),
        crushed_interval_(scene.sph->output_crushed_interval),
        last_row_(o.resume ? solver.step_count() : -1),
        last_snapshot_(last_row_),
        crushed_at_snapshot_(o.resume ? solver.crushed_fraction() : 0.0) {
    if (o.resume && !scene.geometry.plate) summarise_kept_curve(o.out / "curve.csv", summary);
  }

  // [sph] output_crushed_interval: the crushed fraction has grown by it since the last snapshot
  // (a resumed run's checkpoint is its last snapshot). Counted, each step, only where the scene asks for it.
  bool crushing_snapshot_due(const Solver& solver) const {
    return crushed_interval_ > 0.0 && solver.crushed_fraction() >= crushed_at_snapshot_ + crushed_interval_;
  }

  // A curve row with the summary's peak and largest E_kin/W_ext; with `snapshot`, also the
  // particle snapshot and a checkpoint.
  void record(const Solver& solver, RunSummary& summary, bool snapshot) {
    const Measures m = solver.measures();
    if (solver.step_count() != last_row_) {
      curve_.row(curve_row(solver, m));
      last_row_ = summary.steps = solver.step_count();
      summary.final_strain = m.axial_strain;
      if (m.differential_stress > summary.peak_differential_stress) {
        summary.peak_differential_stress = m.differential_stress;
        summary.strain_at_peak = m.axial_strain;
      }
      summary.max_quasi_static = std::max(summary.max_quasi_static, m.quasi_static);
      summary.max_ekin_over_work = std::max(summary.max_ekin_over_work, m.ekin_over_work);
    }
    if (snapshot && solver.step_count() != last_snapshot_) {
      fields_.write(snapshots_, solver);
      solver.write_checkpoint(checkpoint_);
      last_snapshot_ = solver.step_count();
      crushed_at_snapshot_ = m.crushed_fraction;
    }
  }

  // The state that went unstable, for diagnosis; the checkpoint stays at the last good output.
  void snapshot_unstable(const Solver& solver) { fields_.write(snapshots_, solver); }

 private:
  io::CsvWriter curve_;
  io::ParticleSnapshots snapshots_;
  SnapshotFields fields_;
  std::filesystem::path checkpoint_;
  double crushed_interval_;
  long last_row_, last_snapshot_;
  double crushed_at_snapshot_;
};

// The run in its folder: the solver, its curve, snapshots and checkpoints, step by step.
void run_in_folder(const scene::Scene& scene, const RunOptions& o, RunSummary& summary) {
  const auto start = clock::now();
  // From the start: a signal while the checkpoint is read or the outputs reopened ends the run
  // after its first step, with a checkpoint, not outright.
  std::optional<io::InterruptGuard> interrupt(std::in_place);
  Solver solver(scene);
  if (o.resume) solver.read_checkpoint(o.out / "checkpoint.h5");
  summary.particles = long(solver.particles().x.cols());
  summary.domain_particles = solver.particles().domain;
  warn_if_gradient_form_amplifies_noise(solver, scene);
  RunOutputs outputs(scene, o, solver, summary);
  outputs.record(solver, summary, true);

  const scene::SphSettings& sph = *scene.sph;
  const long total = solver.step_count() + solver.steps_to_finish();
  const double between = sph.output_interval / scene::run_extent(scene);  // the run's fraction between snapshots
  const long curve_every = std::max(1L, long(double(total) * between / 20.0));
  const long snapshot_every = std::max(1L, long(double(total) * between));
  const long first_step = solver.step_count();
  ProgressLine progress(first_step, o.max_steps < 0 ? solver.steps_to_finish()
                                                    : std::min(o.max_steps, solver.steps_to_finish()));
  try {
    while (!solver.finished() && (o.max_steps < 0 || solver.step_count() - first_step < o.max_steps)) {
      solver.step();
      const long n = solver.step_count();
      const bool snapshot = n % snapshot_every == 0 || outputs.crushing_snapshot_due(solver);
      if (snapshot || n % curve_every == 0) outputs.record(solver, summary, snapshot);
      if (interrupt->requested()) {
        summary.interrupted = true;
        summary.stop_signal = interrupt->signal_number();
        break;
      }
      progress.update(solver);
    }
  } catch (const Instability&) {
    summary.phases = solver.phase_times();
    outputs.snapshot_unstable(solver);
    progress.finish(solver);
    throw;
  }
  interrupt.reset();
  progress.finish(solver);
  outputs.record(solver, summary, true);
  write_final_particles(o.out / "final_particles.csv", solver);
  if (o.figures) write_figures(o.out, scene, solver.measures().axial_strain);
  summary.steps = solver.step_count();
  summary.reached_end = solver.finished();
  summary.final_strain = solver.measures().axial_strain;
  summary.phases = solver.phase_times();
  summary.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
}

// summary.json's fields from the summary so far (partial when the run failed).
io::RunRecord record_of(io::RunRecord r, const RunSummary& s) {
  r.steps = s.steps, r.size = s.particles;
  r.final_strain = s.final_strain;
  r.peak_differential_stress = s.peak_differential_stress, r.strain_at_peak = s.strain_at_peak;
  r.max_ekin_over_wext = s.max_quasi_static;
  r.max_ekin_over_work = s.max_ekin_over_work;
  for (const PhaseTime& phase : s.phases) r.phase_seconds.emplace_back(phase.name, phase.seconds);
  return r;
}

// The resident set of this process [bytes] (Linux: /proc/self/statm's second field), 0 where unknown.
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double size = 0.0, resident = 0.0;
  if (!(statm >> size >> resident)) return 0.0;
  return resident * double(sysconf(_SC_PAGESIZE));
}

}  // namespace

RunSummary run(const scene::Scene& scene, const RunOptions& o) {
  const io::OwnedRun owned({o.out, o.resume, o.overwrite, scene.text,
                            {.solver = "sph",
                             .scene_name = scene.name,
                             .scene_file = scene.file.string(),
                             .version = o.version,
                             .commit = o.commit,
                             .target_strain = scene.loading.final_strain}});
  RunSummary summary;
  try {
    run_in_folder(scene, o, summary);
  } catch (const std::exception& e) {
    const bool unstable = dynamic_cast<const Instability*>(&e) != nullptr;
    owned.end_after_error(record_of(owned.record(), summary), unstable ? "unstable" : "failed", e);
    throw;
  }
  const std::string status = summary.interrupted ? "interrupted" : summary.reached_end ? "finished" : "step_limit";
  const std::string reason = summary.interrupted ? "signal " + std::to_string(summary.stop_signal)
                             : summary.reached_end ? ""
                                                   : "stopped after " + std::to_string(o.max_steps) + " steps (--steps)";
  owned.end(record_of(owned.record(), summary), status, reason);
  return summary;
}

BenchResult bench(const scene::Scene& scene, long steps, int threads) {
  omp_set_num_threads(threads);
  const double resident_before = resident_bytes();
  Solver solver(scene);
  for (int i = 0; i < 20; ++i) solver.step();
  const long particles = long(solver.particles().x.cols());
  const double bytes_per_particle = (resident_bytes() - resident_before) / double(particles);
  solver.reset_phase_times();
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (long i = 0; i < steps; ++i) solver.step();
  const double cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double particle_steps = double(steps) * double(particles);
  return {particle_steps / seconds, particle_steps / cpu_seconds, solver.phase_times(), particles, bytes_per_particle};
}

}  // namespace crushband::sph
