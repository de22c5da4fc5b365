#pragma once
// Figures written by gnuplot from the program's CSV files: a PNG (pngcairo) and a PDF
// (pdfcairo) of each. The script is kept beside them so a user can edit and re-run it; it refers
// to its data relative to its own folder, so `gnuplot /any/path/figure.gp` works from anywhere
// and a copied run folder keeps working figures.
#include <filesystem>
#include <optional>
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

// Panels stacked in one figure (png, with the PDF beside it). Throws if a column is missing or
// gnuplot fails.
void write_figure(const std::filesystem::path& png, const std::vector<Panel>& panels, int width = 900,
                  int height_per_panel = 420);

}  // namespace crushband::io

namespace crushband::io {

// A run or file name as a title: '_' would be a subscript in gnuplot's enhanced text.
std::string plain_text(std::string name);

// Maps of values at particles or cells: each row of a CSV is drawn as a filled rectangle of its
// size centred on (x, y), so a lattice of particles or a mesh of cells covers the specimen
// without gaps. Colours are viridis (perceptually uniform, readable in grey).
struct MapData {
  std::filesystem::path csv;
  std::string x = "x", y = "y";  // centre columns [m]
  double side = 0.0;             // side of every square [m] (particles: the spacing Δ) ...
  std::string width, height;     // ... or, when set, columns of each rectangle's size (mesh cells)
};

struct MapPanel {
  MapData data;
  std::string title, value;  // value: the column that sets the colour
  double scale = 1.0;
  // The colour range; an unset end follows the data. A field whose values are all equal, v,
  // gets [v, v + max(1, |v|)]: drawn in the palette's first colour with v at the foot of the
  // colour bar (gnuplot alone would centre it on a bar [v − 1, v + 1]).
  std::optional<double> low, high;
};

struct MapFigure {
  std::string title;  // the scene and the strain of the state shown
  std::vector<MapPanel> panels;  // side by side
  bool shared_range = false;     // one colour bar, beside the last panel, serves every panel
  double length_scale = 1e3;
  std::string length_label = "[mm]";
  int width = 1200, height = 900;
};

// Writes the figure (png and pdf) and its script; throws if a column is missing or gnuplot fails.
void write_maps(const std::filesystem::path& png, const MapFigure& figure);

// The viridis palette as a gnuplot command: matplotlib's colour map at 9 evenly spaced points.
extern const char* const viridis_palette;

}  // namespace crushband::io
