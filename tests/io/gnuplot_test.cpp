// Map figures (io/gnuplot): the script draws with viridis, damage on [0, 1], the strain in the
// title, a uniform field on a range that starts at its value, and runs from any folder.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"

namespace fs = std::filesystem;
using namespace crushband;

namespace {
// A 4 × 8 lattice of spacing 1 mm with a uniform plastic strain and a damage rising with y.
fs::path write_lattice(const fs::path& dir, double plastic_strain) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path csv = dir / "cells.csv";
  io::CsvWriter table(csv, {"x", "y", "eps_acc_p", "damage"});
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 8; ++j) table.row({i * 1e-3, j * 1e-3, plastic_strain, j / 8.0});
  return csv;
}

io::MapFigure figure(const fs::path& csv) {
  const io::MapData cells{csv, "x", "y", 1e-3};
  return {"lattice at γ_a = 1.00 %",
          {{cells, "accumulated plastic strain", "eps_acc_p"}, {cells, "damage d", "damage", 1.0, 0.0, 1.0}}};
}

std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What gnuplot prints after running the script and then `command`.
std::string gnuplot_after(const fs::path& script, const std::string& command) {
  const std::string line = "gnuplot -e 'load \"" + script.string() + "\"; " + command + "' 2>&1";
  FILE* out = popen(line.c_str(), "r");
  std::string text;
  for (char buffer[256]; std::fgets(buffer, sizeof buffer, out);) text += buffer;
  pclose(out);
  return text;
}
}  // namespace

TEST(MapFigure, ScriptDrawsViridisWithDamageOnZeroToOneAndTheStrainInTheTitle) {
  const fs::path dir = fs::temp_directory_path() / "crushband_io_test" / "script";
  io::write_maps(dir / "final_state.png", figure(write_lattice(dir, 0.01)));
  const std::string gp = text_of(dir / "final_state.gp");
  EXPECT_NE(gp.find(io::viridis_palette), std::string::npos) << gp;
  EXPECT_NE(gp.find("'#440154'"), std::string::npos);  // viridis's first colour, dark purple
  EXPECT_NE(gp.find("set cbrange [0:1]"), std::string::npos) << gp;
  EXPECT_NE(gp.find("title \"lattice at γ_a = 1.00 %\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("boxxyerror"), std::string::npos);  // cells drawn at their size, not as points
  EXPECT_GT(fs::file_size(dir / "final_state.png"), 1000u);
  EXPECT_GT(fs::file_size(dir / "final_state.pdf"), 1000u);
}

// gnuplot alone would draw a zero field on [−1, 1]; the script starts the bar at the value.
TEST(MapFigure, UniformFieldGetsARangeThatStartsAtItsValue) {
  const fs::path dir = fs::temp_directory_path() / "crushband_io_test" / "uniform";
  io::write_maps(dir / "zero.png", figure(write_lattice(dir, 0.0)));
  EXPECT_EQ(gnuplot_after(dir / "zero.gp", "print sprintf(\"%g %g\", low1, high1)"), "0 1\n");
  io::write_maps(dir / "negative.png", figure(write_lattice(dir, -250.0)));
  EXPECT_EQ(gnuplot_after(dir / "negative.gp", "print sprintf(\"%g %g\", low1, high1)"), "-250 0\n");
}

// Written with a relative path, run from another folder by its absolute path.
TEST(MapFigure, ScriptRunsFromAnyFolder) {
  const fs::path base = fs::temp_directory_path() / "crushband_io_test";
  const fs::path dir = base / "relative";
  write_lattice(dir, 0.01);
  const fs::path before = fs::current_path();
  fs::current_path(base);
  io::write_maps("relative/final_state.png", figure("relative/cells.csv"));
  fs::current_path(before);
  fs::remove(dir / "final_state.png");
  fs::remove(dir / "final_state.pdf");
  const std::string command = "cd / && gnuplot " + (dir / "final_state.gp").string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
  EXPECT_GT(fs::file_size(dir / "final_state.png"), 1000u);
  EXPECT_GT(fs::file_size(dir / "final_state.pdf"), 1000u);
}
