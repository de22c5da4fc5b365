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

// A data file as the script names it: relative to the script's folder, which the script enters.
std::string data_path(const std::filesystem::path& csv, const std::filesystem::path& script) {
  return quoted(std::filesystem::relative(csv, std::filesystem::absolute(script).parent_path()).generic_string());
}

// The script's head: it enters its own folder (ARG0 is the script as gnuplot was given it), so
// that it runs from any folder; empty when the script is piped in, then it runs where it is.
void write_prologue(std::ostream& gp) {
  gp << "# Written by crushband; run from any folder: gnuplot /path/to/this.gp\n"
     << "here = ARG0\n"
     << "while (strlen(here) > 0 && here[strlen(here):strlen(here)] ne \"/\") { here = here[1:strlen(here) - 1] }\n"
     << "if (strlen(here) > 0) { cd here }\n"
     << "set datafile separator ','\n";
}

// Opens the drawing loop: the same figure as png (pixels) and pdf (at 72 pixels per inch, so
// that text and lines keep their proportions).
void open_formats(std::ostream& gp, const std::filesystem::path& png, int width, int height) {
  gp << "do for [format in \"png pdf\"] {\n"
     << "if (format eq \"png\") { set terminal pngcairo size " << width << "," << height
     << " enhanced font 'Sans,10' } else { set terminal pdfcairo size " << width / 72.0 << "in," << height / 72.0
     << "in enhanced font 'Sans,10' }\n"
     << "set output " << quoted(png.stem().string()) << ".'.'.format\n";
}

void close_formats(std::ostream& gp) { gp << "unset output\n}\n"; }

std::string number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// Script lines that compute the colour range of each panel: "[low:high]" per panel.
std::vector<std::string> write_colour_ranges(std::ostream& gp, const std::filesystem::path& script,
                                             const MapFigure& f) {
  gp << "# A field whose values are all equal, v, is drawn on [v, v + max(1, |v|)], v at the foot of the bar.\n"
     << "unit(v) = abs(v) > 1 ? abs(v) : 1\n"
     << "top(low, high) = high - low > 1e-12 * (unit(low) > unit(high) ? unit(low) : unit(high)) ? high : low + unit(low)\n";
  std::vector<std::string> ranges;
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const MapPanel& m = f.panels[i];
    const std::string n = std::to_string(i + 1);
    if (m.low && m.high && !f.shared_range) {
      std::ostringstream range;
      range << "[" << number(*m.low) << ":" << number(*m.high) << "]";
      ranges.push_back(range.str());
      continue;
    }
    gp << "stats " << data_path(m.data.csv, script) << " every ::1 using ($" << column_index(m.data.csv, m.value)
       << "*" << m.scale << ") name 'F" << n << "' nooutput\n"
       << "low" << n << " = " << (m.low ? number(*m.low) : "F" + n + "_min") << "; high" << n << " = "
       << (m.high ? number(*m.high) : "F" + n + "_max") << "\n";
    if (!f.shared_range) {
      gp << "high" << n << " = top(low" << n << ", high" << n << ")\n";
      ranges.push_back("[low" + n + ":high" + n + "]");
    }
  }
  if (f.shared_range) {
    gp << "low = low1; high = high1\n";
    for (std::size_t i = 2; i <= f.panels.size(); ++i)
      gp << "low = low" << i << " < low ? low" << i << " : low; high = high" << i << " > high ? high" << i << " : high\n";
    gp << "high = top(low, high)\n";
    ranges.assign(f.panels.size(), "[low:high]");
  }
  return ranges;
}

// The plot command of a map: one filled rectangle per row, 10 % larger than its cell so that
// neighbours overlap and no anti-aliasing seam (or a slightly stretched lattice) shows between them.
std::string map_plot(const MapPanel& m, const std::filesystem::path& script, double length_scale) {
  const MapData& d = m.data;
  const double half = 0.55 * length_scale;
  auto half_size = [&](const std::string& column) {
    std::ostringstream size;
    if (column.empty()) size << "(" << number(half * d.side) << ")";
    else size << "($" << column_index(d.csv, column) << "*" << number(half) << ")";
    return size.str();
  };
  std::ostringstream plot;
  plot << "plot " << data_path(d.csv, script) << " every ::1 using ($" << column_index(d.csv, d.x) << "*"
       << length_scale << "):($" << column_index(d.csv, d.y) << "*" << length_scale << "):" << half_size(d.width) << ":"
       << half_size(d.height) << ":($" << column_index(d.csv, m.value) << "*" << m.scale
       << ") with boxxyerror fs solid 1.0 noborder lc palette\n";
  return plot.str();
}
}  // namespace

std::string plain_text(std::string name) {
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

const char* const viridis_palette =
    "set palette defined (0 '#440154', 1 '#472d7b', 2 '#3b528b', 3 '#2c728e', 4 '#21918c', 5 '#28ae80', "
    "6 '#5ec962', 7 '#addc30', 8 '#fde725')";

void write_figure(const std::filesystem::path& png, const std::vector<Panel>& panels, int width,
                  int height_per_panel) {
  std::filesystem::path script = png;
  script.replace_extension(".gp");
  std::ofstream gp(script);
  write_prologue(gp);
  gp << "set grid\nset key below\n";
  open_formats(gp, png, width, height_per_panel * int(panels.size()));
  gp << "set multiplot layout " << panels.size() << ",1\n";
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
      gp << (i ? ", " : "") << data_path(s.csv, script) << " every ::1 using ($" << column_index(s.csv, s.x) << "*"
         << s.x_scale << "):(" << value << ") with " << (s.points ? "linespoints pt 7 ps 0.8" : "lines") << " lw 2"
         << (s.right_axis ? " axes x1y2" : "") << " title " << quoted(s.title);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  close_formats(gp);
  gp.close();
  run_gnuplot(script);
}

// A shared colour range draws every panel on the same plot area, with one colour bar at the
// right; otherwise each panel has its own bar.
void write_maps(const std::filesystem::path& png, const MapFigure& f) {
  std::filesystem::path script = png;
  script.replace_extension(".gp");
  std::ofstream gp(script);
  write_prologue(gp);
  gp << viridis_palette << "\nset size ratio -1\nset autoscale fix\nunset key\nset xlabel " << quoted("x " + f.length_label)
     << "\nset ylabel " << quoted("y " + f.length_label) << "\n";
  const std::vector<std::string> ranges = write_colour_ranges(gp, script, f);
  open_formats(gp, png, f.width, f.height);
  gp << "set multiplot layout 1," << f.panels.size() << " title " << quoted(f.title) << " font ',12'";
  if (f.shared_range) gp << " margins 0.06,0.9,0.08,0.88 spacing 0.01\nset colorbox user origin 0.92,0.2 size 0.015,0.6";
  gp << "\n";
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const MapPanel& m = f.panels[i];
    gp << "set title " << quoted(m.title) << "\nset cbrange " << ranges[i] << "\n";
    if (f.shared_range) {
      gp << (i + 1 == f.panels.size() ? "set colorbox\n" : "unset colorbox\n");
      if (i == 1) gp << "unset ylabel\nset format y ''\n";
    }
    gp << map_plot(m, script, f.length_scale);
  }
  gp << "unset multiplot\n";
  if (f.shared_range) gp << "set ylabel " << quoted("y " + f.length_label) << "\nset format y '% h'\n";
  close_formats(gp);
  gp.close();
  run_gnuplot(script);
}

}  // namespace crushband::io
