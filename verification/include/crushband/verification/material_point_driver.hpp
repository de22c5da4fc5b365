#pragma once
// The material-point driver: one shared_material point taken along a load path
// (isotropic, plane-strain compression at constant lateral stress, or a strain table).
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "crushband/material/material_point.hpp"
#include "crushband/scene/point_case.hpp"

namespace crushband::verification {

struct PointRecord {
  long step = 0;
  material::State state;
  double min_ratio = 0.0;  // min over β of det A/det Aᵉ (with bifurcation)
  double min_beta = 0.0;   // its β [rad]
};

// Raised when the path cannot be followed (return mapping or lateral-stress Newton failure);
// the records already passed to the callback stay written.
class PathFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Calls on_record for the initial state and after every step; returns the final state.
material::State run_point_path(const scene::PointCase& c, bool bifurcation,
                               const std::function<void(const PointRecord&)>& on_record);

// The CSV of `crushband point` (columns in cases/README.md).
void write_point_history(const scene::PointCase& c, const std::filesystem::path& out, bool bifurcation);
// q, p and p_c against ε_yy (or the step), with d and ε_acc^p, from the CSV of write_point_history.
void plot_point_history(const std::filesystem::path& csv, const std::filesystem::path& png, bool bifurcation);
// β [deg] against det A/det Aᵉ at the end of the path (`crushband bifurcation`).
void write_end_state_bifurcation(const scene::PointCase& c, const std::filesystem::path& out);

}  // namespace crushband::verification
