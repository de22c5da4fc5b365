#include "crushband/sph/specimen.hpp"

#include <cmath>

namespace crushband::sph {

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
  s.positions.resize(2, Eigen::Index(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p) s.positions.col(Eigen::Index(p)) = points[p];
  return s;
}

}  // namespace crushband::sph
