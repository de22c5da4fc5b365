// crushband: command-line entry points. Each subcommand registers its options (add_*) and runs
// (run_*) by calling a library; main parses and turns the library's errors into exit codes.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <iostream>

#include "crushband/fem/gradient_damage.hpp"
#include "crushband/io/errors.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/io/interrupt.hpp"
#include "crushband/io/run_folder.hpp"
#include "crushband/io/run_summary.hpp"
#include "crushband/scene/input.hpp"
#include "crushband/scene/point_case.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/sph/run.hpp"
#include "crushband/sph/solver.hpp"
#include "crushband/verification/band_angles.hpp"
#include "crushband/verification/band_width.hpp"
#include "crushband/verification/compare.hpp"
#include "crushband/verification/material_point_driver.hpp"
#include "crushband/verification/studies.hpp"
#include "crushband/verification/study_jobs.hpp"
#include "crushband/verification/suites.hpp"
#include "crushband/version.hpp"

namespace fs = std::filesystem;
using namespace crushband;

namespace {

// A number option checked like a scene key: finite, inside `range`, and said in the same words.
CLI::Validator in(const scene::Range& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0') return "'" + text + "' is not a number";
        return range.contains(v) ? "" : text + " must be in " + range.str();
      },
      range.str(), "");
}

const scene::Range at_least_one{1.0, INFINITY, false, true};

// --out "" would name no folder; without this check it fell back to the default one.
const CLI::Validator a_folder(
    [](std::string& text) -> std::string { return text.empty() ? "an empty path names no folder" : ""; }, "FOLDER", "");

// What every command records in its outputs: the version and the commit of the build.
struct Build {
  std::string version = std::string(crushband::version()) + " (commit " + std::string(crushband::commit()) + ")";
  std::string commit = std::string(crushband::commit());
};

const std::string set_help = "override a scene value, KEY=VALUE with a dotted key and a TOML value (repeatable)";

// One rule for every run's output folder: the folder resumed, else --out, else the scene's
// [output] directory (its fem/ subfolder for the FEM), else out/<name> (out/<name>_fem).
fs::path output_folder(const fs::path& resume, const fs::path& out, const scene::Scene& s, bool fem) {
  if (!resume.empty()) return resume;
  if (!out.empty()) return out;
  if (!s.output.directory.empty()) return fem ? s.output.directory / "fem" : s.output.directory;
  return fs::path("out") / (fem ? s.name + "_fem" : s.name);
}

// A run is given a scene, or the folder of an earlier run to resume with its own scene.toml.
scene::Scene scene_of_run(const char* command, const fs::path& file, const fs::path& resume,
                          const std::vector<std::string>& overrides) {
  if (file.empty() == resume.empty()) throw scene::InputError(std::string(command) + ": give either SCENE or --resume DIR");
  if (resume.empty()) return scene::load_scene(file, overrides);
  // A scene without `name` is named by its file: the run keeps the name it started with, not "scene".
  scene::Scene s = scene::load_scene(resume / "scene.toml");
  s.name = io::read_run_record(resume / "summary.json").scene_name;
  return s;
}

// Options shared by the two solver runs.
struct RunArguments {
  fs::path scene, out, resume;
  std::vector<std::string> overrides;
  bool no_figures = false, overwrite = false;
};

void add_run_arguments(CLI::App* c, RunArguments& a, const std::string& default_out) {
  c->add_option("SCENE", a.scene, "scene file (TOML)");
  auto* out = c->add_option("--out", a.out, "output directory (default " + default_out + ")")->check(a_folder);
  c->add_option("--resume", a.resume, "continue the interrupted run in this directory")->excludes(out)->check(a_folder);
  c->add_flag("--no-figures", a.no_figures, "skip the gnuplot figures");
  c->add_flag("--overwrite", a.overwrite, "replace the run that the output directory holds (its files are deleted first)")
      ->excludes("--resume");
  c->add_option("--set", a.overrides, set_help)->excludes("--resume");
}

// crushband run: the SPH solver on a scene.
struct SphRunCommand {
  RunArguments a;
  long steps = -1;
};

void add_sph_run(CLI::App& app, SphRunCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("run", "Run the SPH solver on a scene; writes curve.csv, particles.h5/.xdmf, figures");
  add_run_arguments(sub, c.a, "out/<scene name>");
  sub->add_option("--steps", c.steps, "stop after this many steps (a short check of a scene)")->check(in(at_least_one));
}

// The clamped plate's lines: it has no platen, no strain and no peak.
void print_plate_run(const scene::Scene& s, const sph::RunSummary& r, const fs::path& out, bool figures) {
  std::cout << (r.interrupted ? "interrupted" : r.reached_end ? "finished" : "stopped after --steps") << ": "
            << s.name << ", " << r.domain_particles << " plate + " << r.particles - r.domain_particles
            << " clamp particles, " << r.steps << " steps, " << r.wall_seconds << " s\n"
            << "wrote " << out.string() << "/{curve.csv, particles.h5, particles.xdmf, checkpoint.h5"
            << (figures ? ", tip_deflection.png with its .pdf and .gp" : "") << "}\n";
}

int run_sph_run(const SphRunCommand& c, const Build& build) {
  const bool resume = !c.a.resume.empty();
  const auto s = scene_of_run("run", c.a.scene, c.a.resume, c.a.overrides);
  const fs::path out = output_folder(c.a.resume, c.a.out, s, false);
  const bool figures = s.output.figures && !c.a.no_figures;
  const auto r = sph::run(s, {out, resume, c.steps, figures, build.version, c.a.overwrite, build.commit});
  if (s.geometry.plate) print_plate_run(s, r, out, figures);
  else
    std::cout << (r.interrupted ? "interrupted" : r.reached_end ? "finished" : "stopped after --steps") << ": "
              << s.name << ", " << r.domain_particles
              << " specimen + " << r.particles - r.domain_particles << " platen particles, " << r.steps
              << " steps to gamma_a = " << 100.0 * r.final_strain << " %, " << r.wall_seconds << " s\n"
              << "peak q_d = " << r.peak_differential_stress * 1e-6 << " MPa at gamma_a = "
              << 100.0 * r.strain_at_peak << " %; largest Ekin/Wext at an output " << r.max_quasi_static
              << ", Ekin/(Wext + Wcp) " << r.max_ekin_over_work << "\n"
              << "wrote " << out.string() << "/{curve.csv, particles.h5, particles.xdmf, checkpoint.h5"
              << (figures ? ", force_strain.png, final_state.png, bands.png, each with its .pdf and .gp" : "")
              << "}\n";
  if (r.interrupted) {
    std::cout << "continue with: crushband run --resume " << out.string() << "\n";
    return io::exit_code_of_signal(r.stop_signal);
  }
  return 0;
}

// crushband fem: the deal.II reference on a scene's [fem] section.
struct FemRunCommand {
  RunArguments a;
  int threads = 0;
  bool verbose = false;
};

void add_fem_run(CLI::App& app, FemRunCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("fem", "Run the deal.II gradient-damage reference on a scene's [fem] section");
  add_run_arguments(sub, c.a, "out/<scene name>_fem");
  sub->add_option("--threads", c.threads, "assembly threads of each process (default 0: the cores it is bound to, shared among the processes on the node)")->check(in(scene::Range::non_negative()));
  sub->add_flag("--verbose", c.verbose, "print the Newton residuals (u, nonlocal) of every load step");
}

int run_fem_run(const FemRunCommand& c, const Build& build) {
  const bool resume = !c.a.resume.empty();
  const auto s = scene_of_run("fem", c.a.scene, c.a.resume, c.a.overrides);
  if (s.geometry.plate)
    throw scene::InputError(s.file.string() + ": the clamped plate is an SPH-only benchmark (run it with crushband run)");
  const fs::path out = output_folder(c.a.resume, c.a.out, s, true);
  const bool figures = s.output.figures && !c.a.no_figures;
  const auto r =
      fem::run(s, {out, figures, build.version, c.threads, c.verbose, resume, c.a.overwrite, build.commit});
  const int code = r.interrupted ? io::exit_code_of_signal(r.signal_number) : r.stopped ? 5 : 0;
  if (!r.first_process) return code;  // under mpirun the first process reports
  std::cout << (r.interrupted ? "interrupted" : r.stopped ? "stopped" : "finished") << ": " << s.name << " (FEM), "
            << r.cells << " cells, " << r.dofs << " dofs, " << r.steps << " load steps (" << r.cuts << " cuts), "
            << r.newton_iterations << " Newton iterations, gamma_a = " << 100.0 * r.final_strain << " %, "
            << r.wall_seconds << " s" << (r.processes > 1 ? " on " + std::to_string(r.processes) + " processes" : "")
            << "\n"
            << "peak q_d = " << r.peak_differential_stress * 1e-6 << " MPa at gamma_a = " << 100.0 * r.strain_at_peak
            << " %\n"
            << "wrote " << out.string() << "/{curve.csv, solution.pvd, "
            << (r.processes > 1 ? "solution_*.pvtu + solution_*.<process>.vtu" : "solution_*.vtu")
            << ", final_cells.csv, checkpoint"
            << (figures ? ", force_strain.png, final_state.png, each with its .pdf and .gp" : "") << "}\n"
            << r.phase_table;
  if (r.interrupted) std::cout << "continue with: crushband fem --resume " << out.string() << "\n";
  if (r.stopped) std::cerr << "crushband: FEM stopped: " << r.diagnostic << " (the curve is kept)\n";
  return code;
}

// crushband bench: SPH particle-steps per second, and the time of each phase of a step.
struct BenchCommand {
  fs::path scene;
  long steps = 500;
  std::vector<std::string> overrides;
};

void add_bench(CLI::App& app, BenchCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("bench", "SPH particle-steps per second on 1 and 2 threads");
  sub->add_option("SCENE", c.scene, "scene file (TOML)")->required();
  sub->add_option("--steps", c.steps, "timed steps per thread count")->check(in(at_least_one));
  sub->add_option("--set", c.overrides, set_help);
}

// One row per phase: its time per step [µs] and its share of the step, on 1 and on 2 threads.
void print_phase_table(const sph::BenchResult& one, const sph::BenchResult& two, long steps) {
  const auto total = [](const sph::BenchResult& r) {
    double sum = 0.0;
    for (const sph::PhaseTime& phase : r.phases) sum += phase.seconds;
    return sum;
  };
  const double total_one = total(one), total_two = total(two), per_step = 1e6 / double(steps);
  std::printf("%-20s %14s %7s %14s %7s\n", "phase", "1 thread us", "share", "2 threads us", "share");
  for (std::size_t k = 0; k < one.phases.size(); ++k)
    std::printf("%-20s %14.2f %6.1f%% %14.2f %6.1f%%\n", one.phases[k].name.c_str(), one.phases[k].seconds * per_step,
                100.0 * one.phases[k].seconds / total_one, two.phases[k].seconds * per_step,
                100.0 * two.phases[k].seconds / total_two);
  std::printf("%-20s %14.2f %6.1f%% %14.2f %6.1f%%\n", "step", total_one * per_step, 100.0, total_two * per_step, 100.0);
}

int run_bench(const BenchCommand& c) {
  const auto s = scene::load_scene(c.scene, c.overrides);
  const sph::BenchResult one = sph::bench(s, c.steps, 1), two = sph::bench(s, c.steps, 2);
  std::cout << s.name << ": particle-steps/s: 1 thread " << one.particle_steps_per_second << ", 2 threads "
            << two.particle_steps_per_second << " (" << two.particle_steps_per_second / 2.0 << " per core; speed-up "
            << two.particle_steps_per_second / one.particle_steps_per_second << ")\n"
            << "1 thread over CPU time " << one.cpu_particle_steps_per_second << " particle-steps/s; " << one.particles
            << " particles, " << one.bytes_per_particle << " bytes of resident memory per particle\n";
  print_phase_table(one, two, c.steps);
  return 0;
}

// crushband point and bifurcation: one material point along a path.
struct PointCommand {
  fs::path file, out, plot;
  bool bifurcation = false;
};

void add_point(CLI::App& app, PointCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("point", "Drive one material point along the [path] of FILE");
  sub->add_option("FILE", c.file, "point file (TOML)")->required();
  sub->add_option("--out", c.out, "CSV to write")->required();
  sub->add_flag("--bifurcation", c.bifurcation, "add min det A/det Ae over beta and its beta");
  sub->add_option("--plot", c.plot, "PNG of the stress path, damage and plastic strain (gnuplot)");
}

int run_point(const PointCommand& c) {
  const auto p = scene::load_point_case(c.file);
  verification::write_point_history(p, c.out, c.bifurcation);
  std::cout << "wrote " << c.out.string() << " (" << p.path.steps << " steps)\n";
  if (!c.plot.empty()) {
    verification::plot_point_history(c.out, c.plot, c.bifurcation);
    std::cout << "wrote " << c.plot.string() << "\n";
  }
  return 0;
}

void add_bifurcation(CLI::App& app, PointCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("bifurcation", "det A/det Ae against beta at the end of the [path]");
  sub->add_option("FILE", c.file, "point file (TOML)")->required();
  sub->add_option("--out", c.out, "CSV to write")->required();
}

int run_bifurcation(const PointCommand& c) {
  verification::write_end_state_bifurcation(scene::load_point_case(c.file), c.out);
  std::cout << "wrote " << c.out.string() << "\n";
  return 0;
}

// crushband bandwidth: the band's FWHM at vertical sections of a finished run.
struct BandwidthCommand {
  fs::path dir;
  std::vector<double> x = {-6e-3, 0.0, 6e-3};
};

void add_bandwidth(CLI::App& app, BandwidthCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("bandwidth", "Gaussian FWHM of eps_acc^p across the band at the end of an SPH or FEM run");
  sub->add_option("DIR", c.dir, "output directory of crushband run or crushband fem")->required();
  sub->add_option("--x", c.x, "x of the vertical sections [m] (default -6e-3 0 6e-3)")->check(in({}));
}

int run_bandwidth(const BandwidthCommand& c) {
  double sum = 0.0;
  int found = 0;
  for (const auto& b : verification::band_widths_of_run(c.dir, c.x)) {
    if (!b.fit.found) {
      std::cout << "x = " << b.x * 1e3 << " mm: "
                << (b.fit.flat ? "no band: plastic strain all along this section (the fitted FWHM exceeds it)"
                               : "no plastic strain on this section")
                << "\n";
      continue;
    }
    std::cout << "x = " << b.x * 1e3 << " mm: FWHM " << b.fit.fwhm * 1e3 << " mm, centre y = " << b.fit.centre * 1e3
              << " mm, peak eps_acc^p " << b.fit.amplitude << ", rms misfit " << b.fit.rms_misfit
              << "; with a baseline: FWHM " << b.with_baseline.fwhm * 1e3 << " mm, baseline "
              << b.with_baseline.baseline << ", rms misfit " << b.with_baseline.rms_misfit << "\n";
    sum += b.fit.fwhm;
    ++found;
  }
  if (found) std::cout << "mean FWHM over " << found << " sections: " << sum / found * 1e3 << " mm\n";
  return 0;
}

// crushband bands: the crushed zone's pattern at the end of a finished run of either solver.
struct BandsCommand {
  fs::path dir;
};

void add_bands(CLI::App& app, BandsCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("bands", "Mode, band angles, conjugate bands and the neck at the end of an SPH or FEM run");
  sub->add_option("DIR", c.dir, "output directory of crushband run or crushband fem")->required();
}

int run_bands(const BandsCommand& c) {
  const verification::EndField f = verification::end_field_of_run(c.dir);
  const verification::BandPattern p = verification::band_pattern(f.x, f.y, f.damage, f.spacing);
  std::cout << "mode: " << p.mode << "; crushed (d >= 0.5) " << 100.0 * p.crushed_fraction << " % of the "
            << (f.fem ? "cells" : "particles") << "; fullest 4-spacing strip at beta = " << p.angle_deg
            << " deg from the horizontal, holding " << 100.0 * p.concentration << " % of them\n";
  const verification::ConjugateBands b = verification::conjugate_bands(f.x, f.y, f.damage, f.spacing);
  for (const verification::StraightBand& band : b.bands)
    std::cout << "band: beta = " << band.beta_deg << " deg, " << band.angle_to_sigma1_deg << " deg to sigma1, "
              << 100.0 * band.share << " % of the crushed, FWHM of d " << band.width * 1e3 << " mm\n";
  if (b.crushed_zone)
    std::cout << "no band: d has no peak across the fullest strip within 16 spacings (a crushed zone)\n";
  std::cout << "conjugate: " << (b.conjugate ? "yes" : "no") << "; neck " << (b.neck_intact ? "intact" : "crushed")
            << " (" << 100.0 * b.neck_crushed_fraction << " % crushed)\n";
  return 0;
}

// crushband compare: two force curves side by side.
struct CompareCommand {
  fs::path a, b, plot;
};

void add_compare(CLI::App& app, CompareCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("compare", "Peak, strain at peak and RMS distance of two curve.csv files (SPH or FEM)");
  sub->add_option("A", c.a, "first curve.csv")->required();
  sub->add_option("B", c.b, "second curve.csv")->required();
  sub->add_option("--plot", c.plot, "PNG with both curves (gnuplot)");
}

int run_compare(const CompareCommand& c) {
  const auto cmp = verification::compare_curves(verification::read_curve(c.a), verification::read_curve(c.b));
  std::cout << "peak q_d: A " << cmp.peak_a * 1e-6 << " MPa at gamma_a = " << 100.0 * cmp.strain_at_peak_a << " %, B "
            << cmp.peak_b * 1e-6 << " MPa at " << 100.0 * cmp.strain_at_peak_b << " %; (A - B)/B = "
            << 100.0 * cmp.relative_peak_difference << " %\n"
            << "RMS distance over gamma_a = " << 100.0 * cmp.common_from << " ... " << 100.0 * cmp.common_to
            << " %: " << cmp.rms_distance * 1e-6 << " MPa\n";
  if (!c.plot.empty()) {
    // Run folders name the curves.
    auto label = [](const fs::path& csv) { return io::plain_text(fs::absolute(csv).parent_path().filename().string()); };
    verification::plot_curves(c.plot, c.a, label(c.a), c.b, label(c.b));
    std::cout << "wrote " << c.plot.string() << "\n";
  }
  return 0;
}

// crushband verify: a verification suite.
struct VerifyCommand {
  std::string suite;
  verification::SuiteOptions options;
  double final_strain = 0.0, speed_scale = 0.0;
  bool no_figures = false, no_fem = false;
  fs::path plan;
};

// --plan: a file that can be written (not a folder, in a folder that exists and is writable).
const CLI::Validator a_writable_file(
    [](std::string& text) -> std::string {
      if (text.empty()) return "an empty path names no file";
      if (fs::is_directory(text)) return text + " is a folder; name a file";
      const fs::path folder = fs::path(text).parent_path().empty() ? fs::path(".") : fs::path(text).parent_path();
      if (!fs::is_directory(folder)) return "no folder " + folder.string() + " to write " + text + " into";
      if (::access(folder.c_str(), W_OK) != 0 || (fs::exists(text) && ::access(text.c_str(), W_OK) != 0))
        return "cannot write " + text;
      return "";
    },
    "FILE", "");

void add_verify(CLI::App& app, VerifyCommand& c, CLI::App*& sub) {
  sub = app.add_subcommand("verify", "Run a verification suite: CSV tables, PNG figures and a summary");
  sub->add_option("SUITE", c.suite, "kernel, laplacian, stability, bandwidth, compare, resolution, length_scale, "
                                    "readings, tradeoff or paper")->required();
  sub->add_option("--out", c.options.out, "directory of the suites' tables and figures (default out/verify)");
  sub->add_option("--cases", c.options.cases, "directory of the shipped scenes (default cases)");
  sub->add_option("--runs", c.options.runs, "solver runs of the studies, reused when unchanged (default out/runs)");
  sub->add_option("--final-strain", c.final_strain, "shorter platen travel gamma_a for the studies' runs")
      ->check(in({0.0, 0.5, true, false}));
  sub->add_option("--speed-scale", c.speed_scale, "coarser SPH time scaling for the studies' runs")->check(in(at_least_one));
  sub->add_option("--set", c.options.overrides, set_help + ", for every scene of the study");
  sub->add_flag("--no-figures", c.no_figures, "skip the figures of the solver runs");
  sub->add_option("--tier", c.options.tier, "paper suite: full (the paper's settings, default) or quick (C0 = 0.5, "
                                            "speed scale 2000: 10x fewer steps)")
      ->check(CLI::IsMember({"quick", "full"}));
  sub->add_flag("--collect", c.options.collect, "paper suite: score the runs the cache holds finished and make none; "
                                               "the rows of the others read 'not run'");
  sub->add_flag("--no-fem", c.no_fem, "paper suite: leave out the FEM runs (about 1.6 hours of one core in the "
                                           "full tier); the scorecard's FEM cells stay empty");
  sub->add_option("--jobs", c.options.jobs, "solver runs at once, each a child process with cores/N threads (default 1: "
                                            "one after the other in this process)")
      ->check(in(at_least_one));
  sub->add_option("--plan", c.plan, "write the study's unfinished runs to FILE, one `crushband run|fem` shell line "
                                    "each, and run nothing; the suite then collects them from --runs")
      ->check(a_writable_file);
}

// `program`: how the user called crushband, which the plan's lines call.
int run_verify(VerifyCommand c, const Build& build, const std::string& program) {
  if (c.final_strain > 0.0) c.options.final_strain = c.final_strain;
  if (c.speed_scale > 0.0) c.options.speed_scale = c.speed_scale;
  c.options.figures = !c.no_figures;
  c.options.fem = !c.no_fem;
  c.options.version = build.version;
  c.options.commit = build.commit;
  if (c.suite != "paper" && c.options.tier != "full")
    throw scene::InputError("--tier " + c.options.tier + ": tiers are the paper suite's; " + c.suite + " has none");
  if (c.suite != "paper" && c.no_fem)
    throw scene::InputError("--no-fem: the FEM column is the paper suite's; " + c.suite + " has none");
  if (c.suite != "paper" && c.options.collect)
    throw scene::InputError("--collect: the paper suite's; " + c.suite + " needs every run of its study");
  if (!c.plan.empty()) {
    const std::size_t lines = verification::write_plan(c.plan, verification::study_runs(c.suite, c.options), program);
    std::cout << "wrote " << c.plan.string() << ": " << lines << " runs of " << c.suite
              << " to make (nothing run); run its lines from this folder, then this command without --plan collects them\n";
    return 0;
  }
  c.options.program = fs::read_symlink("/proc/self/exe");  // the children run this very binary
  const auto report = verification::run_suite(c.suite, c.options);
  std::cout << "verify " << c.suite << ":\n";
  for (const auto& line : report.lines) std::cout << "  " << line << "\n";
  std::cout << "wrote";
  for (const auto& f : report.files) std::cout << " " << f.string();
  std::cout << "\n";
  return 0;
}

// The library's errors as exit codes: 2 bad input, file or folder; 3 a material path that cannot
// be followed; 4 an unstable run; 130 or 143 a study interrupted by SIGINT or SIGTERM; 1 anything
// else.
int exit_code_of_error() {
  try {
    throw;
  } catch (const verification::StudyInterrupted& e) {
    std::cerr << "crushband: " << e.what() << "; the finished runs are kept, run the same command to continue\n";
    return io::exit_code_of_signal(e.signal_number);
  } catch (const scene::InputError& e) {
    std::cerr << "crushband: input error: " << e.what() << "\n";
    return 2;
  } catch (const io::FormatError& e) {
    std::cerr << "crushband: bad file: " << e.what() << "\n";
    return 2;
  } catch (const io::FolderError& e) {
    std::cerr << "crushband: output folder: " << e.what() << "\n";
    return 2;
  } catch (const io::WriteError& e) {
    std::cerr << "crushband: write failed: " << e.what() << " (what was written before is kept)\n";
    return 1;
  } catch (const sph::Instability& e) {
    std::cerr << "crushband: unstable run stopped: " << e.what() << " (the outputs keep every row and snapshot written)\n";
    return 4;
  } catch (const verification::PathFailure& e) {
    std::cerr << "crushband: stopped: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "crushband: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"crushband: compaction bands in porous rock (SPH and FEM with nonlocal damage)"};
  const Build build;  // recorded in every output, so that a result names the commit that made it
  app.set_version_flag("--version", build.version);
  app.require_subcommand(1);
  PointCommand point, bifurcation;
  SphRunCommand sph_run;
  FemRunCommand fem_run;
  BenchCommand bench;
  BandwidthCommand bandwidth;
  BandsCommand bands;
  CompareCommand compare;
  VerifyCommand verify;
  CLI::App *point_app, *bifurcation_app, *sph_app, *bench_app, *fem_app, *bandwidth_app, *bands_app, *compare_app,
      *verify_app;
  add_point(app, point, point_app);
  add_bifurcation(app, bifurcation, bifurcation_app);
  add_sph_run(app, sph_run, sph_app);
  add_bench(app, bench, bench_app);
  add_fem_run(app, fem_run, fem_app);
  add_bandwidth(app, bandwidth, bandwidth_app);
  add_bands(app, bands, bands_app);
  add_compare(app, compare, compare_app);
  add_verify(app, verify, verify_app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a bad command line is an input error like a bad scene.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*sph_app) return run_sph_run(sph_run, build);
    if (*fem_app) return run_fem_run(fem_run, build);
    if (*verify_app) return run_verify(verify, build, argv[0]);
    if (*compare_app) return run_compare(compare);
    if (*bandwidth_app) return run_bandwidth(bandwidth);
    if (*bands_app) return run_bands(bands);
    if (*bench_app) return run_bench(bench);
    if (*point_app) return run_point(point);
    if (*bifurcation_app) return run_bifurcation(bifurcation);
  } catch (...) {
    return exit_code_of_error();
  }
  return 0;
}

