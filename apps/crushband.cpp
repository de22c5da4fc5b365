// crushband: command-line entry points. Each subcommand parses its options and calls a library.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "crushband/fem/gradient_damage.hpp"
#include "crushband/io/errors.hpp"
#include "crushband/io/interrupt.hpp"
#include "crushband/io/run_folder.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/scene/input.hpp"
#include "crushband/scene/point_case.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/sph/run.hpp"
#include "crushband/sph/solver.hpp"
#include "crushband/verification/band_width.hpp"
#include "crushband/verification/compare.hpp"
#include "crushband/verification/material_point_driver.hpp"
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"crushband: compaction bands in porous rock (SPH and FEM with nonlocal damage)"};
  // Recorded in every output, so that a result names the commit that made it.
  const std::string build = std::string(crushband::version()) + " (commit " + std::string(crushband::commit()) + ")";
  app.set_version_flag("--version", build);
  app.require_subcommand(1);

  fs::path point_file, point_out, point_plot;
  bool point_bifurcation = false;
  auto* point = app.add_subcommand("point", "Drive one material point along the [path] of FILE");
  point->add_option("FILE", point_file, "point file (TOML)")->required();
  point->add_option("--out", point_out, "CSV to write")->required();
  point->add_flag("--bifurcation", point_bifurcation, "add min det A/det Ae over beta and its beta");
  point->add_option("--plot", point_plot, "PNG of the stress path, damage and plastic strain (gnuplot)");

  fs::path bif_file, bif_out;
  auto* bif = app.add_subcommand("bifurcation", "det A/det Ae against beta at the end of the [path]");
  bif->add_option("FILE", bif_file, "point file (TOML)")->required();
  bif->add_option("--out", bif_out, "CSV to write")->required();

  fs::path run_file, run_out, run_resume;
  long run_steps = -1;
  bool run_no_figures = false;
  auto* run = app.add_subcommand("run", "Run the SPH solver on a scene; writes curve.csv, particles.h5/.xdmf, figures");
  run->add_option("SCENE", run_file, "scene file (TOML)");
  run->add_option("--out", run_out, "output directory (default out/<scene name>)")->check(a_folder);
  run->add_option("--resume", run_resume, "continue the interrupted run in this directory")->check(a_folder);
  run->add_option("--steps", run_steps, "stop after this many steps (a short check of a scene)")->check(in(at_least_one));
  run->add_flag("--no-figures", run_no_figures, "skip the gnuplot figures");
  bool run_overwrite = false;
  run->add_flag("--overwrite", run_overwrite, "replace the run that the output directory holds (its files are deleted first)")
      ->excludes("--resume");
  std::vector<std::string> overrides;
  const std::string set_help = "override a scene value, KEY=VALUE with a dotted key and a TOML value (repeatable)";
  run->add_option("--set", overrides, set_help)->excludes("--resume");

  fs::path bench_file;
  long bench_steps = 500;
  auto* bench = app.add_subcommand("bench", "SPH particle-steps per second on 1 and 2 threads");
  bench->add_option("SCENE", bench_file, "scene file (TOML)")->required();
  bench->add_option("--steps", bench_steps, "timed steps per thread count")->check(in(at_least_one));
  bench->add_option("--set", overrides, set_help);

  fs::path fem_file, fem_out;
  bool fem_no_figures = false;
  int fem_threads = 0;
  auto* fem = app.add_subcommand("fem", "Run the deal.II gradient-damage reference on a scene's [fem] section");
  fem->add_option("SCENE", fem_file, "scene file (TOML)")->required();
  fem->add_option("--out", fem_out, "output directory (default out/<scene name>_fem)")->check(a_folder);
  fem->add_option("--threads", fem_threads, "assembly threads (default 0: all)")->check(in(scene::Range::non_negative()));
  fem->add_flag("--no-figures", fem_no_figures, "skip the gnuplot figures");
  fem->add_option("--set", overrides, set_help);
  bool fem_verbose = false;
  fem->add_flag("--verbose", fem_verbose, "print the Newton residuals (u, nonlocal) of every load step");

  fs::path band_dir;
  std::vector<double> band_x = {-6e-3, 0.0, 6e-3};
  auto* band = app.add_subcommand("bandwidth", "Gaussian FWHM of eps_acc^p across the band at the end of an SPH run");
  band->add_option("DIR", band_dir, "output directory of crushband run")->required();
  band->add_option("--x", band_x, "x of the vertical sections [m] (default -6e-3 0 6e-3)")->check(in({}));

  fs::path compare_a, compare_b, compare_plot;
  auto* compare = app.add_subcommand("compare", "Peak, strain at peak and RMS distance of two curve.csv files (SPH or FEM)");
  compare->add_option("A", compare_a, "first curve.csv")->required();
  compare->add_option("B", compare_b, "second curve.csv")->required();
  compare->add_option("--plot", compare_plot, "PNG with both curves (gnuplot)");

  std::string verify_suite;
  verification::SuiteOptions verify_options;
  double verify_final_strain = 0.0, verify_speed_scale = 0.0;
  bool verify_no_figures = false;
  auto* verify = app.add_subcommand("verify", "Run a verification suite: CSV tables, PNG figures and a summary");
  verify->add_option("SUITE", verify_suite, "kernel, laplacian, stability, bandwidth, compare, resolution, length_scale, "
                                           "readings or tradeoff")->required();
  verify->add_option("--out", verify_options.out, "directory of the suites' tables and figures (default out/verify)");
  verify->add_option("--cases", verify_options.cases, "directory of the shipped scenes (default cases)");
  verify->add_option("--runs", verify_options.runs, "solver runs of the studies, reused when unchanged (default out/runs)");
  verify->add_option("--final-strain", verify_final_strain, "shorter platen travel gamma_a for the studies' runs")
      ->check(in({0.0, 0.5, true, false}));
  verify->add_option("--speed-scale", verify_speed_scale, "coarser SPH time scaling for the studies' runs")
      ->check(in(at_least_one));
  verify->add_option("--set", verify_options.overrides, set_help + ", for every scene of the study");
  verify->add_flag("--no-figures", verify_no_figures, "skip the figures of the solver runs");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a bad command line is an input error like a bad scene.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*run) {
      if (run_file.empty() == run_resume.empty()) throw scene::InputError("run: give either SCENE or --resume DIR");
      const bool resume = !run_resume.empty();
      const auto s = resume ? scene::load_scene(run_resume / "scene.toml") : scene::load_scene(run_file, overrides);
      const fs::path out = resume                    ? run_resume
                           : !run_out.empty()        ? run_out
                           : !s.output.directory.empty() ? s.output.directory
                                                     : fs::path("out") / s.name;
      const bool figures = s.output.figures && !run_no_figures;
      const auto r = sph::run(s, {out, resume, run_steps, figures, build, run_overwrite, std::string(commit())});
      std::cout << (r.interrupted ? "interrupted" : r.reached_end ? "finished" : "stopped after --steps") << ": "
                << s.name << ", " << r.domain_particles
                << " specimen + " << r.particles - r.domain_particles << " platen particles, " << r.steps
                << " steps to gamma_a = " << 100.0 * r.final_strain << " %, " << r.wall_seconds << " s\n"
                << "peak q_d = " << r.peak_differential_stress * 1e-6 << " MPa at gamma_a = " << 100.0 * r.strain_at_peak
                << " %; largest Ekin/Wext at an output " << r.max_quasi_static << "\n"
                << "wrote " << out.string() << "/{curve.csv, particles.h5, particles.xdmf, checkpoint.h5"
                << (figures ? ", force_strain.png, final_state.png" : "") << "}\n";
      if (r.interrupted) {
        std::cout << "continue with: crushband run --resume " << out.string() << "\n";
        return io::exit_code_of_signal(r.stop_signal);
      }
    } else if (*fem) {
      const auto s = scene::load_scene(fem_file, overrides);
      const fs::path out = !fem_out.empty()               ? fem_out
                           : !s.output.directory.empty() ? s.output.directory / "fem"
                                                         : fs::path("out") / (s.name + "_fem");
      const bool figures = s.output.figures && !fem_no_figures;
      const auto r = fem::run(s, {out, figures, build, fem_threads, fem_verbose});
      std::cout << (r.stopped ? "stopped" : "finished") << ": " << s.name << " (FEM), " << r.cells << " cells, " << r.dofs
                << " dofs, " << r.steps << " load steps (" << r.cuts << " cuts), " << r.newton_iterations
                << " Newton iterations, gamma_a = " << 100.0 * r.final_strain << " %, " << r.wall_seconds << " s\n"
                << "peak q_d = " << r.peak_differential_stress * 1e-6 << " MPa at gamma_a = " << 100.0 * r.strain_at_peak
                << " %\n"
                << "wrote " << out.string() << "/{curve.csv, solution.pvd, solution_*.vtu, final_cells.csv"
                << (figures ? ", force_strain.png, final_state.png" : "") << "}\n";
      if (r.stopped) {
        std::cerr << "crushband: FEM stopped: " << r.diagnostic << " (the curve is kept)\n";
        return 5;
      }
    } else if (*verify) {
      if (verify_final_strain > 0.0) verify_options.final_strain = verify_final_strain;
      if (verify_speed_scale > 0.0) verify_options.speed_scale = verify_speed_scale;
      verify_options.figures = !verify_no_figures;
      verify_options.version = build;
      const auto report = verification::run_suite(verify_suite, verify_options);
      std::cout << "verify " << verify_suite << ":\n";
      for (const auto& line : report.lines) std::cout << "  " << line << "\n";
      std::cout << "wrote";
      for (const auto& f : report.files) std::cout << " " << f.string();
      std::cout << "\n";
    } else if (*compare) {
      const auto c = verification::compare_curves(verification::read_curve(compare_a), verification::read_curve(compare_b));
      std::cout << "peak q_d: A " << c.peak_a * 1e-6 << " MPa at gamma_a = " << 100.0 * c.strain_at_peak_a << " %, B "
                << c.peak_b * 1e-6 << " MPa at " << 100.0 * c.strain_at_peak_b << " %; (A - B)/B = "
                << 100.0 * c.relative_peak_difference << " %\n"
                << "RMS distance over gamma_a = " << 100.0 * c.common_from << " ... " << 100.0 * c.common_to
                << " %: " << c.rms_distance * 1e-6 << " MPa\n";
      if (!compare_plot.empty()) {
        // Run folders name the curves.
        auto label = [](const fs::path& csv) { return io::plain_text(fs::absolute(csv).parent_path().filename().string()); };
        verification::plot_curves(compare_plot, compare_a, label(compare_a), compare_b, label(compare_b));
        std::cout << "wrote " << compare_plot.string() << "\n";
      }
    } else if (*band) {
      double sum = 0.0;
      int found = 0;
      for (const auto& b : verification::band_widths_of_run(band_dir, band_x)) {
        if (!b.fit.found) {
          std::cout << "x = " << b.x * 1e3 << " mm: no plastic strain on this section\n";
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
    } else if (*bench) {
      const auto s = scene::load_scene(bench_file, overrides);
      const double one = sph::particle_steps_per_second(s, bench_steps, 1);
      const double two = sph::particle_steps_per_second(s, bench_steps, 2);
      std::cout << s.name << ": particle-steps/s: 1 thread " << one << ", 2 threads " << two << " (" << two / 2.0
                << " per core; speed-up " << two / one << ")\n";
    } else if (*point) {
      const auto c = scene::load_point_case(point_file);
      verification::write_point_history(c, point_out, point_bifurcation);
      std::cout << "wrote " << point_out.string() << " (" << c.path.steps << " steps)\n";
      if (!point_plot.empty()) {
        verification::plot_point_history(point_out, point_plot, point_bifurcation);
        std::cout << "wrote " << point_plot.string() << "\n";
      }
    } else if (*bif) {
      const auto c = scene::load_point_case(bif_file);
      verification::write_end_state_bifurcation(c, bif_out);
      std::cout << "wrote " << bif_out.string() << "\n";
    }
  } catch (const verification::StudyInterrupted& e) {
    std::cerr << "crushband: " << e.what() << "; the finished runs are kept, run the same command to continue\n";
    return 130;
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
  return 0;
}
