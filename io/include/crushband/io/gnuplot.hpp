#pragma once
// Figures written by gnuplot (pngcairo) from the program's CSV files. The script is kept beside
// the PNG so a user can edit and re-run it.
#include <filesystem>
#include <string>
#include <vector>

namespace crushband::io {

struct PlotSeries {
  std::filesystem::path csv;
  std::string x, y;        // column names in the CSV header
  std::string title;
  double x_scale = 1.0, y_scale = 1.0;
  bool right_axis = false;
  std::string only_where;   // when set, plot only the rows whose column only_where equals only_value
  double only_value = 0.0;
  bool points = false;      // linespoints instead of lines (tables of a few rows)
};

// The series restricted to the rows of a table whose `column` equals `value` (one curve per
// group of a long table), drawn with points unless `points` is false.
inline PlotSeries rows_where(PlotSeries s, const std::string& column, double value, bool points = true) {
  s.only_where = column, s.only_value = value, s.points = points;
  return s;
}

struct Panel {
  std::string title, xlabel, ylabel, y2label;
  std::vector<PlotSeries> series;
  bool log_x = false, log_y = false;  // convergence plots; y plotted as |y| when logarithmic
};

// Panels stacked in one PNG. Throws if a column is missing or gnuplot fails.
void write_figure(const std::filesystem::path& png, const std::vector<Panel>& panels, int width = 900,
                  int height_per_panel = 420);

}  // namespace crushband::io

namespace crushband::io {

// A run or file name as a title: '_' would be a subscript in gnuplot's enhanced text.
std::string plain_text(std::string name);

// Maps of particle values, side by side: each panel colours the points (x, y) of the CSV by
// one column, with equal axis scales.
struct MapPanel {
  std::string title, value;
  double scale = 1.0;
};
void write_particle_maps(const std::filesystem::path& png, const std::filesystem::path& csv, const std::string& x,
                         const std::string& y, const std::vector<MapPanel>& maps, double length_scale,
                         const std::string& length_label, int width = 1200, int height = 900);

}  // namespace crushband::io
