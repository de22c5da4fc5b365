#include "crushband/io/gnuplot.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace crushband::io {

namespace {
int column_index(const std::filesystem::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string header, cell;
  std::getline(in, header);
  std::stringstream s(header);
  for (int i = 1; std::getline(s, cell, ','); ++i)
    if (cell == name) return i;
  throw std::runtime_error(csv.string() + ": no column '" + name + "' to plot");
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' ? std::string("\\\"") : std::string(1, c));
  return out + "\"";
}

void run_gnuplot(const std::filesystem::path& script) {
  const std::string command = "gnuplot " + quoted(script.string()) + " 2>&1";
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error(script.string() + ": gnuplot failed (is gnuplot-nox installed?)");
}
}  // namespace

std::string plain_text(std::string name) {
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

void write_figure(const std::filesystem::path& png, const std::vector<Panel>& panels, int width,
                  int height_per_panel) {
  std::filesystem::path script = png;
  script.replace_extension(".gp");
  std::ofstream gp(script);
  gp << "set terminal pngcairo size " << width << "," << height_per_panel * panels.size()
     << " enhanced font 'Sans,10'\n"
     << "set output " << quoted(png.string()) << "\n"
     << "set datafile separator ','\nset grid\nset key below\n"
     << "set multiplot layout " << panels.size() << ",1\n";
  for (const Panel& p : panels) {
    gp << "set title " << quoted(p.title) << "\nset xlabel " << quoted(p.xlabel) << "\nset ylabel "
       << quoted(p.ylabel) << "\n";
    if (!p.y2label.empty()) gp << "set y2label " << quoted(p.y2label) << "\nset y2tics\nset ytics nomirror\n";
    else gp << "unset y2label\nunset y2tics\nset ytics mirror\n";
    gp << (p.log_x ? "set logscale x\n" : "unset logscale x\n") << (p.log_y ? "set logscale y\n" : "unset logscale y\n");
    gp << "plot ";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const PlotSeries& s = p.series[i];
      std::ostringstream y;
      y << "$" << column_index(s.csv, s.y) << "*" << s.y_scale;
      std::string value = p.log_y ? "abs(" + y.str() + ")" : y.str();
      if (!s.only_where.empty()) {
        std::ostringstream test;
        test.precision(17);
        test << "(abs($" << column_index(s.csv, s.only_where) << " - (" << s.only_value << ")) <= 1e-9*abs("
             << s.only_value << ") ? " << value << " : 1/0)";
        value = test.str();
      }
      gp << (i ? ", " : "") << quoted(s.csv.string()) << " every ::1 using ($" << column_index(s.csv, s.x) << "*"
         << s.x_scale << "):(" << value << ") with " << (s.points ? "linespoints pt 7 ps 0.8" : "lines") << " lw 2"
         << (s.right_axis ? " axes x1y2" : "") << " title " << quoted(s.title);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  gp.close();
  run_gnuplot(script);
}

void write_particle_maps(const std::filesystem::path& png, const std::filesystem::path& csv, const std::string& x,
                         const std::string& y, const std::vector<MapPanel>& maps, double length_scale,
                         const std::string& length_label, int width, int height) {
  std::filesystem::path script = png;
  script.replace_extension(".gp");
  std::ofstream gp(script);
  const int cx = column_index(csv, x), cy = column_index(csv, y);
  gp << "set terminal pngcairo size " << width << "," << height << " enhanced font 'Sans,10'\n"
     << "set output " << quoted(png.string()) << "\n"
     << "set datafile separator ','\nset size ratio -1\nset palette rgb 33,13,10\nunset key\n"
     << "set xlabel " << quoted(length_label) << "\nset ylabel " << quoted(length_label) << "\n"
     << "set multiplot layout 1," << maps.size() << "\n";
  for (const MapPanel& m : maps)
    gp << "set title " << quoted(m.title) << "\nplot " << quoted(csv.string()) << " every ::1 using ($" << cx << "*"
       << length_scale << "):($" << cy << "*" << length_scale << "):($" << column_index(csv, m.value) << "*"
       << m.scale << ") with points pt 5 ps 0.5 palette\n";
  gp << "unset multiplot\n";
  gp.close();
  run_gnuplot(script);
}

}  // namespace crushband::io
