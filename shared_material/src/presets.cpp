#include "crushband/material/presets.hpp"

#include <array>

namespace crushband::material {

namespace {
// docs/model.md §8; k̄ is not in the paper: 1e-6 (docs/model.md §1).
constexpr Parameters bentheim{.E = 19.2e9, .nu = 0.27, .rho0 = 1980.0, .M = 1.2, .void_ratio = 0.2953,
                              .pc0 = -420e6, .theta = 0.88, .k = 10.0, .a = 1.0, .b = 380.0,
                              .lambda = 0.12, .kappa_swelling = 0.07, .lambda_d = 2.2,
                              .kappa0 = 1.2e-4, .kbar = 1e-6};
constexpr Parameters berea{.E = 9.24e9, .nu = 0.25, .rho0 = 2100.0, .M = 1.05, .void_ratio = 0.2658,
                           .pc0 = -400e6, .theta = 0.85, .k = 15.0, .a = 1.0, .b = 385.0,
                           .lambda = 0.21, .kappa_swelling = 0.016, .lambda_d = 2.5,
                           .kappa0 = 1.4e-4, .kbar = 1e-6};
constexpr Parameters tuffeau{.E = 1.0e9, .nu = 0.14, .rho0 = 1700.0, .M = 1.65, .void_ratio = 1.096,
                             .pc0 = -6.7e6, .theta = 0.9, .k = 10.0, .a = 1.0, .b = 390.0,
                             .lambda = 0.1, .kappa_swelling = 0.021, .lambda_d = 1.0,
                             .kappa0 = 2.0e-4, .kbar = 1e-6};
constexpr std::array<std::string_view, 3> names{"bentheim", "berea", "tuffeau"};
}  // namespace

std::optional<Parameters> preset(std::string_view name) {
  if (name == "bentheim") return bentheim;
  if (name == "berea") return berea;
  if (name == "tuffeau") return tuffeau;
  return std::nullopt;
}

std::span<const std::string_view> preset_names() { return names; }

}  // namespace crushband::material
