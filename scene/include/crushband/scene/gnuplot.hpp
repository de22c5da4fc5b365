#pragma once
// Figures written by gnuplot (pngcairo) from the program's CSV files. The script is kept beside
// the PNG so a user can edit and re-run it.
#include <filesystem>
#include <string>
#include <vector>

namespace crushband::scene {

struct PlotSeries {
  std::filesystem::path csv;
  std::string x, y;        // column names in the CSV header
  std::string title;
  double x_scale = 1.0, y_scale = 1.0;
  bool right_axis = false;
};

struct Panel {
  std::string title, xlabel, ylabel, y2label;
  std::vector<PlotSeries> series;
};

// Panels stacked in one PNG. Throws if a column is missing or gnuplot fails.
void write_figure(const std::filesystem::path& png, const std::vector<Panel>& panels, int width = 900,
                  int height_per_panel = 420);

}  // namespace crushband::scene
