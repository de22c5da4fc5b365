#pragma once
// Straight bands in a map of crushed particles (d ≥ 0.5) at the end of a run: the fullest strip
// (band_pattern in studies.hpp names the mode by it) and the conjugate pair of Berea's chevrons
// (paper §4.2, Fig. 8: two bands at ±53…61° to the vertical σ1, the neck between the notches
// nearly intact).
//
//   const auto p = io::read_csv(run_dir / "final_particles.csv");
//   const ConjugateBands c = conjugate_bands(p.at("x"), p.at("y"), p.at("damage"), scene.sph->spacing);
//   for (const StraightBand& b : c.bands) ... b.angle_to_sigma1_deg, b.width ...; c.conjugate, c.neck_intact
#include <cstddef>
#include <span>
#include <vector>

namespace crushband::verification {

// The indices of the crushed particles, d ≥ 0.5, in increasing order.
std::vector<std::size_t> crushed_particles(std::span<const double> damage);

// Their share of all particles (0 without particles).
double crushed_fraction(std::span<const double> damage);

// Under this crushed fraction a field has no band (band_pattern, conjugate_bands, band growth):
// a few scattered crushed particles are noise, not a zone.
inline constexpr double no_band_below_crushed_fraction = 0.005;

// Where a strip of given width holds most of the particles `members`: β from the horizontal
// (−89 … 89°, 1° steps, direction (cos β, sin β)), its particles and their position along the
// normal (−sin β, cos β). Ties go to the strip whose particles lie closest together across it
// (a strip a few degrees off a straight band can still hold all of it). Without members, none.
struct Strip {
  int beta_deg = 0;
  std::vector<std::size_t> particles;  // indices into x, y of the members inside the strip
  double offset = 0.0;                 // their mean position along the normal [m]
};
Strip fullest_strip(std::span<const double> x, std::span<const double> y, std::span<const std::size_t> members,
                    double width);

// One straight band: the fullest strip of the crushed particles it was found among, 4Δ wide, or
// the band's FWHM + Δ when that is wider (a 4Δ strip laid diagonally across a wide band would
// hold more than one along it).
struct StraightBand {
  double beta_deg = 0.0;             // from the horizontal, signed, as Strip
  double angle_to_sigma1_deg = 0.0;  // from the vertical: > 0 when the band's upper end is right of its
                                     // lower end ("/"), < 0 for "\"; 90 − |β| in magnitude
  double share = 0.0;                // of all crushed particles inside its strip
  double offset = 0.0;               // of its strip's particles along the normal (−sin β, cos β) [m]
  double width = 0.0;                // full width at half maximum of d across it [m]
};

// Up to two straight bands, fullest first. The first is the fullest strip of all crushed
// particles; the second the fullest of those outside the first's crushed zone (within half its
// width, at least 2Δ, plus Δ of its centre: so a band wider than its strip is one band) holding
// at least a quarter as many as the first (a strip through scattered crushed particles holds a
// few). A strip whose d has no peak across it (band_profile's width 0: crushed all along its
// ±16Δ line, as in a whole crushed specimen) is a crushed zone (`crushed_zone`), not a band. `conjugate`: two bands of opposite signs whose magnitudes to σ1 differ by ≤ 10° (twice
// the scorecard's ±5° on each). The neck: the disc of radius 2Δ at the centre of the particles'
// bounding box (the notched specimen's centre, between the notch tips), crushed fraction of its
// particles; intact below 0.5. A band through the centre fills the disc (its half-width is 2Δ);
// one whose centre line passes ≥ 4Δ away leaves it empty. Under 0.5 % crushed there is no band
// (as band_pattern).
struct ConjugateBands {
  double crushed_fraction = 0.0;
  bool crushed_zone = false;  // crushed, but d has no peak across the fullest strip: no band
  std::vector<StraightBand> bands;
  bool conjugate = false;
  double neck_crushed_fraction = 0.0;
  bool neck_intact = true;
};
ConjugateBands conjugate_bands(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                               double spacing);

// The FWHM of d across a band and the midpoint of its half maxima along the normal: d
// interpolated (Shepard, Wendland C2 with h = Δ: its support 2Δ is half a 4Δ strip, so a top-hat
// band keeps its peak and its edges at half of it) along the normal over ±16Δ of the band's
// strip, at the quarter, middle and three-quarter points of its particles along it; the medians
// of the three, so a band crossing one section does not widen it. The half maxima are found by
// linear interpolation outwards from the peak: the edges of a top-hat and the FWHM of a Gaussian
// alike. Zero width when no section has a peak inside the line.
struct BandProfile {
  double width = 0.0;   // [m]
  double centre = 0.0;  // along the normal (−sin β, cos β) [m]
};
BandProfile band_profile(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                         const Strip& band, double spacing);

}  // namespace crushband::verification
