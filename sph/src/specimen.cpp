#include "crushband/sph/specimen.hpp"

#include <cmath>

namespace crushband::sph {

namespace {
void set_positions(Specimen& s, const std::vector<Eigen::Vector2d>& points) {
  s.positions.resize(2, Eigen::Index(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p) s.positions.col(Eigen::Index(p)) = points[p];
}
}  // namespace

Specimen generate_specimen(const scene::Geometry& g, double spacing, long layers) {
  Specimen s;
  s.spacing = spacing;
  const long nx = std::max(1L, std::lround(g.width / spacing));
  const long ny = std::max(1L, std::lround(g.height / spacing));
  s.width = double(nx) * spacing;
  s.height = double(ny) * spacing;
  const double mid = 0.5 * s.height;
  std::vector<Eigen::Vector2d> points;
  auto column_x = [&](long i) { return (double(i) - 0.5 * double(nx - 1)) * spacing; };
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const double x = column_x(i), y = (double(j) + 0.5) * spacing;
      const double inward = 0.5 * s.width - std::abs(x);
      if (g.notch && scene::in_notch(*g.notch, inward, y, mid)) continue;
      points.emplace_back(x, y);
      s.kind.push_back(ParticleKind::domain);
    }
  s.domain_count = long(points.size());
  for (long k = 0; k < layers; ++k)
    for (long i = 0; i < nx; ++i) {
      points.emplace_back(column_x(i), -(double(k) + 0.5) * spacing);
      s.kind.push_back(ParticleKind::bottom_platen);
      points.emplace_back(column_x(i), s.height + (double(k) + 0.5) * spacing);
      s.kind.push_back(ParticleKind::top_platen);
    }
  set_positions(s, points);
  s.region = Eigen::AlignedBox2d(Eigen::Vector2d(-s.width, -0.5 * s.height), Eigen::Vector2d(s.width, 1.5 * s.height));
  return s;
}

Specimen generate_plate(const scene::Plate& plate, double spacing, long layers) {
  Specimen s;
  s.spacing = spacing;
  const long free = std::max(1L, std::lround(plate.length / spacing));
  const long clamped = std::max(1L, std::lround(plate.clamp_length / spacing));
  const long rows = std::max(1L, std::lround(plate.thickness / spacing));
  s.width = double(free) * spacing;
  s.height = double(rows) * spacing;
  std::vector<Eigen::Vector2d> points;
  auto add = [&](long i, long j, ParticleKind kind) {  // cell (i, j): i = 0 is the first free column
    points.emplace_back((double(i) + 0.5) * spacing, (double(j) + 0.5 - 0.5 * double(rows)) * spacing);
    s.kind.push_back(kind);
  };
  for (long i = -clamped; i < free; ++i)
    for (long j = 0; j < rows; ++j) {
      if (i == free - 1) s.tip.push_back(int(points.size()));
      add(i, j, ParticleKind::domain);
    }
  s.domain_count = long(points.size());
  for (long i = -clamped; i < 0; ++i)
    for (long k = 0; k < layers; ++k) {
      add(i, -1 - k, ParticleKind::clamp);
      add(i, rows + k, ParticleKind::clamp);
    }
  for (long i = -clamped - layers; i < -clamped; ++i)
    for (long j = -layers; j < rows + layers; ++j) add(i, j, ParticleKind::clamp);
  set_positions(s, points);
  const double reach = s.width + double(clamped) * spacing;  // the plate's length beyond it all round
  s.region = Eigen::AlignedBox2d(Eigen::Vector2d(-2.0 * reach, -reach), Eigen::Vector2d(reach + s.width, reach));
  return s;
}

double first_bending_mode_velocity(double x, double length, double tip_speed) {
  if (x <= 0.0) return 0.0;
  const double kl = 1.875, k = kl / length;
  const double m = std::sin(kl) + std::sinh(kl), n = std::cos(kl) + std::cosh(kl);
  const double q = 2.0 * (std::cos(kl) * std::sinh(kl) - std::sin(kl) * std::cosh(kl));
  return tip_speed * (m * (std::cos(k * x) - std::cosh(k * x)) - n * (std::sin(k * x) - std::sinh(k * x))) / q;
}

Specimen generate_particles(const scene::Geometry& geometry, double spacing, long layers) {
  return geometry.plate ? generate_plate(*geometry.plate, spacing, layers) : generate_specimen(geometry, spacing, layers);
}

}  // namespace crushband::sph
