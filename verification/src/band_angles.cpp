#include "crushband/verification/band_angles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "crushband/verification/band_width.hpp"

namespace crushband::verification {

namespace {

double radians(int degrees) { return degrees * std::numbers::pi / 180.0; }

// The position along the normal (−sin β, cos β) of the direction β.
double across(double x, double y, int beta_deg) {
  return -std::sin(radians(beta_deg)) * x + std::cos(radians(beta_deg)) * y;
}

// The members farther than `half_width` from the line at `centre` along the normal of β.
std::vector<std::size_t> outside_band(std::span<const double> x, std::span<const double> y,
                                      const std::vector<std::size_t>& members, int beta_deg, double centre,
                                      double half_width) {
  std::vector<std::size_t> rest;
  for (std::size_t i : members)
    if (std::abs(across(x[i], y[i], beta_deg) - centre) > half_width) rest.push_back(i);
  return rest;
}

// The crushed fraction of the particles within 2Δ of the centre of their bounding box.
double neck_crushed_fraction(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                             double spacing) {
  if (x.empty()) return 0.0;
  const auto [x_min, x_max] = std::minmax_element(x.begin(), x.end());
  const auto [y_min, y_max] = std::minmax_element(y.begin(), y.end());
  const double xc = 0.5 * (*x_min + *x_max), yc = 0.5 * (*y_min + *y_max);
  std::size_t inside = 0, crushed = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::hypot(x[i] - xc, y[i] - yc) <= 2.0 * spacing) ++inside, crushed += damage[i] >= 0.5;
  return inside ? double(crushed) / double(inside) : 0.0;
}

// The width between the half maxima either side of the peak of f(s), by linear interpolation,
// and their midpoint; nothing without a positive peak or when f stays above half of it to an
// end of the line.
std::optional<BandProfile> half_maximum_section(std::span<const double> s, std::span<const double> f) {
  const std::size_t peak = std::size_t(std::max_element(f.begin(), f.end()) - f.begin());
  const double half = 0.5 * f[peak];
  if (!(half > 0.0)) return std::nullopt;
  auto crossing = [&](bool right) {  // where f falls to half from the peak, to the right or left
    for (std::size_t k = peak; right ? k + 1 < f.size() : k > 0; right ? ++k : --k)
      if (const std::size_t next = right ? k + 1 : k - 1; f[next] < half)
        return s[k] + (f[k] - half) / (f[k] - f[next]) * (s[next] - s[k]);
    return double(NAN);
  };
  const double upper = crossing(true), lower = crossing(false);
  if (!std::isfinite(upper - lower)) return std::nullopt;
  return BandProfile{upper - lower, 0.5 * (upper + lower)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct FoundBand {
  Strip strip;
  BandProfile profile;
};

// The fullest strip of the members, 4Δ wide, or as wide as the band plus Δ when its FWHM exceeds
// 4Δ + Δ: a narrow strip laid diagonally across a wide band holds more than one along it.
FoundBand find_band(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                    std::span<const std::size_t> members, double spacing) {
  FoundBand b{fullest_strip(x, y, members, 4.0 * spacing), {}};
  b.profile = band_profile(x, y, damage, b.strip, spacing);
  if (b.profile.width > 5.0 * spacing) {
    b.strip = fullest_strip(x, y, members, b.profile.width + spacing);
    b.profile = band_profile(x, y, damage, b.strip, spacing);
  }
  return b;
}

StraightBand straight_band(const FoundBand& found, std::size_t crushed) {
  StraightBand b;
  b.beta_deg = found.strip.beta_deg;
  b.angle_to_sigma1_deg = b.beta_deg >= 0 ? 90.0 - b.beta_deg : -90.0 - b.beta_deg;
  b.share = double(found.strip.particles.size()) / double(crushed);
  b.offset = found.strip.offset;
  b.width = found.profile.width;
  return b;
}

}  // namespace

std::vector<std::size_t> crushed_particles(std::span<const double> damage) {
  std::vector<std::size_t> crushed;
  for (std::size_t i = 0; i < damage.size(); ++i)
    if (damage[i] >= 0.5) crushed.push_back(i);
  return crushed;
}

double crushed_fraction(std::span<const double> damage) {
  return damage.empty() ? 0.0 : double(crushed_particles(damage).size()) / double(damage.size());
}

Strip fullest_strip(std::span<const double> x, std::span<const double> y, std::span<const std::size_t> members,
                    double width) {
  Strip best;
  std::size_t best_count = 0;
  double best_spread = INFINITY, best_lower = 0.0;
  std::vector<double> s(members.size()), sum(members.size() + 1), sum2(members.size() + 1);
  for (int degrees = -89; degrees <= 89; ++degrees) {
    for (std::size_t k = 0; k < members.size(); ++k) s[k] = across(x[members[k]], y[members[k]], degrees);
    std::sort(s.begin(), s.end());
    for (std::size_t k = 0; k < s.size(); ++k) sum[k + 1] = sum[k] + s[k], sum2[k + 1] = sum2[k] + s[k] * s[k];
    for (std::size_t lo = 0, hi = 0; lo < s.size(); ++lo) {  // windows [s_lo, s_lo + width]
      while (hi < s.size() && s[hi] <= s[lo] + width) ++hi;
      const std::size_t count = hi - lo;
      const double mean = (sum[hi] - sum[lo]) / double(count);
      const double spread = (sum2[hi] - sum2[lo]) / double(count) - mean * mean;
      if (count > best_count || (count == best_count && spread < best_spread))
        best_count = count, best_spread = spread, best_lower = s[lo], best.beta_deg = degrees, best.offset = mean;
    }
  }
  if (best_count == 0) return {};
  for (std::size_t i : members)
    if (const double si = across(x[i], y[i], best.beta_deg); si >= best_lower && si <= best_lower + width)
      best.particles.push_back(i);
  return best;
}

BandProfile band_profile(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                         const Strip& band, double spacing) {
  if (band.particles.empty()) return {};
  const double c = std::cos(radians(band.beta_deg)), s = std::sin(radians(band.beta_deg));
  std::vector<double> along(x.size()), normal(x.size()), band_along;  // band-aligned coordinates
  for (std::size_t i = 0; i < x.size(); ++i) along[i] = c * x[i] + s * y[i], normal[i] = -s * x[i] + c * y[i];
  for (std::size_t i : band.particles) band_along.push_back(along[i]);
  std::sort(band_along.begin(), band_along.end());
  std::vector<double> line;
  for (double u = -16.0 * spacing; u <= 16.0 * spacing; u += 0.25 * spacing) line.push_back(band.offset + u);
  std::vector<double> widths, centres;
  for (double quantile : {0.25, 0.5, 0.75}) {
    const double t0 = band_along[std::size_t(quantile * double(band_along.size() - 1))];
    const auto f = sample_vertical_line(along, normal, damage, spacing, t0, line);
    if (const auto section = half_maximum_section(line, f))
      widths.push_back(section->width), centres.push_back(section->centre);
  }
  if (widths.empty()) return {};
  return {median(widths), median(centres)};
}

ConjugateBands conjugate_bands(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                               double spacing) {
  ConjugateBands c;
  const std::vector<std::size_t> crushed = crushed_particles(damage);
  c.crushed_fraction = crushed_fraction(damage);
  c.neck_crushed_fraction = neck_crushed_fraction(x, y, damage, spacing);
  c.neck_intact = c.neck_crushed_fraction < 0.5;
  if (c.crushed_fraction < no_band_below_crushed_fraction) return c;
  const FoundBand first = find_band(x, y, damage, crushed, spacing);
  if ((c.crushed_zone = first.profile.width == 0.0)) return c;  // crushed all across its line
  // The whole crushed zone of the first band goes, so that the rest of it is no second band.
  const double centre = first.profile.centre;
  const double half_zone = 0.5 * std::max(first.profile.width, 4.0 * spacing) + spacing;
  const FoundBand second =
      find_band(x, y, damage, outside_band(x, y, crushed, first.strip.beta_deg, centre, half_zone), spacing);
  c.bands.push_back(straight_band(first, crushed.size()));
  if (4 * second.strip.particles.size() >= first.strip.particles.size() && second.profile.width > 0.0)
    c.bands.push_back(straight_band(second, crushed.size()));
  c.conjugate = c.bands.size() == 2 &&
                c.bands[0].angle_to_sigma1_deg * c.bands[1].angle_to_sigma1_deg < 0.0 &&
                std::abs(std::abs(c.bands[0].angle_to_sigma1_deg) - std::abs(c.bands[1].angle_to_sigma1_deg)) <= 10.0;
  return c;
}

}  // namespace crushband::verification
