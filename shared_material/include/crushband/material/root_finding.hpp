#pragma once
// Safeguarded Newton for one unknown (after rtsafe): Newton steps while they stay inside the
// bracket that the evaluated signs define, bisection otherwise. Before a sign change is seen,
// Newton steps are kept inside the hard bounds [lo, hi]. Used by the return mapping and the
// material-point driver.
#include <cmath>

namespace crushband::material {

struct RootResult {
  double x = 0.0;
  bool converged = false;
  int iterations = 0;
};

// fn(x) returns {value, slope}; stops when |value| <= tolerance, or when a Newton step no longer
// moves x beyond rounding (the root is then resolved to machine precision).
template <class Fn>
RootResult find_root(Fn&& fn, double x, double lo, double hi, double tolerance, int max_iterations) {
  double x_pos = std::nan(""), x_neg = std::nan("");
  for (int it = 1; it <= max_iterations; ++it) {
    const auto [f, slope] = fn(x);
    if (!std::isfinite(f)) return {x, false, it};
    if (std::abs(f) <= tolerance) return {x, true, it};
    if (std::abs(f / slope) <= 4e-16 * std::abs(x)) return {x, true, it};
    (f > 0 ? x_pos : x_neg) = x;
    const bool bracketed = !std::isnan(x_pos) && !std::isnan(x_neg);
    double next = x - f / slope;
    if (bracketed) {
      const double a = std::min(x_pos, x_neg), b = std::max(x_pos, x_neg);
      if (!std::isfinite(next) || next <= a || next >= b) next = 0.5 * (a + b);
    } else {
      if (!std::isfinite(next)) return {x, false, it};
      if (next <= lo) next = 0.5 * (x + lo);
      if (next >= hi) next = 0.5 * (x + hi);
    }
    if (next == x) return {x, false, it};
    x = next;
  }
  return {x, false, max_iterations};
}

}  // namespace crushband::material
