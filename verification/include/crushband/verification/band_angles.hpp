#pragma once
// Straight bands in a map of crushed particles (d ≥ 0.5) at the end of a run: the fullest strip
// (band_pattern in studies.hpp names the mode by it) and the conjugate pair of Berea's chevrons
// (paper §4.2, Fig. 8: two bands at ±53…61° to the vertical σ1, the neck between the notches
// nearly intact).
//
//   const ConjugateBands c = conjugate_bands(data.at("x"), data.at("y"), data.at("damage"), delta);
//   if (c.bands.size() == 2 && c.conjugate) mean = 0.5 * (std::abs(c.bands[0].angle_to_sigma1_deg) + ...);
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace crushband::verification {

// The indices of the crushed particles, d ≥ 0.5, in increasing order.
std::vector<std::size_t> crushed_particles(std::span<const double> damage);

// Where a strip of given width holds most of the particles `members`: β from the horizontal
// (−89 … 89°, 1° steps, direction (cos β, sin β)), its particles and their position along the
// normal (−sin β, cos β). Ties go to the strip whose particles lie closest together across it
// (a strip a few degrees off a straight band can still hold all of it). `allowed(β)` excludes
// directions from the scan; with none allowed, or no members, count = 0.
struct Strip {
  int beta_deg = 0;
  std::vector<std::size_t> particles;  // indices into x, y of the members inside the strip
  double offset = 0.0;                 // their mean position along the normal [m]
};
Strip fullest_strip(std::span<const double> x, std::span<const double> y, std::span<const std::size_t> members,
                    double width, const std::function<bool(int beta_deg)>& allowed = nullptr);

// One straight band: the fullest strip of width 4Δ of the crushed particles it was found among.
struct StraightBand {
  double beta_deg = 0.0;             // from the horizontal, signed, as Strip
  double angle_to_sigma1_deg = 0.0;  // from the vertical: > 0 when the band's upper end is right of its
                                     // lower end ("/"), < 0 for "\"; 90 − |β| in magnitude
  double share = 0.0;                // of all crushed particles inside its strip
  double offset = 0.0;               // along the normal (−sin β, cos β) from the origin [m]
  double width = 0.0;                // full width at half maximum of d across it [m]; 0 if none
};

// Up to two straight bands, fullest first. The first is the fullest strip of all crushed
// particles; the second the fullest of those left outside it, at a direction ≥ 15° from the
// first (the rest of a band wider than its strip lies parallel to it) and holding at least a
// quarter as many (a strip through scattered crushed particles holds a few). `conjugate`: two
// bands of opposite signs whose magnitudes to σ1 differ by ≤ 10° (twice the scorecard's ±5° on
// each). The neck: the disc of radius 2Δ at the centre of the particles' bounding box (the
// notched specimen's centre, between the notch tips), crushed fraction of its particles; intact
// below 0.5. A band through the centre fills the disc (its half-width is 2Δ); one whose centre
// line passes ≥ 4Δ away leaves it empty. Under 0.5 % crushed there is no band (band_pattern).
struct ConjugateBands {
  double crushed_fraction = 0.0;
  std::vector<StraightBand> bands;
  bool conjugate = false;
  double neck_crushed_fraction = 0.0;
  bool neck_intact = true;
};
ConjugateBands conjugate_bands(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                               double spacing);

// The FWHM of d across a band: d interpolated (Shepard, Wendland C2 with h = Δ: its support 2Δ is
// half a 4Δ strip, so a top-hat band keeps its peak and its edges at half of it) along the
// normal over ±4·(4Δ) of the band's centre line at the quarter, middle and three-quarter points
// of its particles along it; the median of the three widths, so a crossing band at one point
// does not widen it. The half maximum is found by linear interpolation outwards from the peak:
// exact for a top-hat's edges and for a Gaussian alike. 0 when no section has a peak.
double band_fwhm(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                 const Strip& band, double spacing);

}  // namespace crushband::verification
