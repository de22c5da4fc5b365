// crushband: command-line entry points. Each subcommand parses its options and calls a library.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "crushband/scene/input.hpp"
#include "crushband/scene/point_case.hpp"
#include "crushband/verification/material_point_driver.hpp"

namespace fs = std::filesystem;
using namespace crushband;

int main(int argc, char** argv) {
  CLI::App app{"crushband: compaction bands in porous rock (SPH and FEM with nonlocal damage)"};
  app.set_version_flag("--version", std::string(CRUSHBAND_VERSION));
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

  CLI11_PARSE(app, argc, argv);
  try {
    if (*point) {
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
  } catch (const scene::InputError& e) {
    std::cerr << "crushband: input error: " << e.what() << "\n";
    return 2;
  } catch (const verification::PathFailure& e) {
    std::cerr << "crushband: stopped: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "crushband: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
