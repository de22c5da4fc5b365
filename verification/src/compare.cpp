#include "crushband/verification/compare.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"

namespace crushband::verification {

namespace {
double interpolate(const Curve& c, double x) {
  const auto it = std::upper_bound(c.strain.begin(), c.strain.end(), x);
  if (it == c.strain.begin()) return c.stress.front();
  if (it == c.strain.end()) return c.stress.back();
  const std::size_t k = std::size_t(it - c.strain.begin());
  const double t = (x - c.strain[k - 1]) / (c.strain[k] - c.strain[k - 1]);
  return (1.0 - t) * c.stress[k - 1] + t * c.stress[k];
}

std::size_t peak(const Curve& c) {
  return std::size_t(std::max_element(c.stress.begin(), c.stress.end()) - c.stress.begin());
}
}  // namespace

Curve read_curve(const std::filesystem::path& csv) {
  const auto columns = io::read_csv(csv);
  for (const char* name : {"axial_strain", "differential_stress"})
    if (!columns.count(name)) throw std::runtime_error(csv.string() + ": no column '" + name + "'");
  Curve c{columns.at("axial_strain"), columns.at("differential_stress")};
  for (std::size_t k = 1; k < c.strain.size(); ++k)
    if (!(c.strain[k] > c.strain[k - 1]))
      throw std::runtime_error(csv.string() + ": axial_strain does not increase at row " + std::to_string(k + 1));
  if (c.strain.size() < 2) throw std::runtime_error(csv.string() + ": fewer than two rows");
  return c;
}

CurveComparison compare_curves(const Curve& a, const Curve& b) {
  CurveComparison r;
  const std::size_t pa = peak(a), pb = peak(b);
  r.peak_a = a.stress[pa], r.peak_b = b.stress[pb];
  r.strain_at_peak_a = a.strain[pa], r.strain_at_peak_b = b.strain[pb];
  r.relative_peak_difference = (r.peak_a - r.peak_b) / r.peak_b;
  r.common_from = std::max(a.strain.front(), b.strain.front());
  r.common_to = std::min(a.strain.back(), b.strain.back());
  if (!(r.common_to > r.common_from)) throw std::runtime_error("compare: the curves share no strain range");
  const int n = 2000;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = r.common_from + (r.common_to - r.common_from) * (k + 0.5) / n;
    const double d = interpolate(a, x) - interpolate(b, x);
    sum += d * d;
  }
  r.rms_distance = std::sqrt(sum / n);
  return r;
}

void plot_curves(const std::filesystem::path& png, const std::filesystem::path& a, const std::string& label_a,
                 const std::filesystem::path& b, const std::string& label_b) {
  io::write_figure(png, {{"differential stress against axial strain", "axial strain γ_a [%]", "q_d [MPa]", "",
                             {{a, "axial_strain", "differential_stress", label_a, 100.0, 1e-6},
                              {b, "axial_strain", "differential_stress", label_b, 100.0, 1e-6}}}});
}

}  // namespace crushband::verification
