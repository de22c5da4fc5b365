#pragma once
// A material-point file: [material], [damage], [plasticity] and a [path] (cases/README.md).
#include <filesystem>
#include <string>
#include <vector>

#include "crushband/material/tensor.hpp"
#include "crushband/scene/material_input.hpp"

namespace crushband::scene {

enum class PathType { isotropic, plane_strain_compression, strain_table };

struct LoadPath {
  PathType type = PathType::isotropic;
  double strain = 0.0;     // final volumetric (isotropic) or axial ε_yy (plane strain)
  long steps = 0;
  double confining = 0.0;  // σ_c: initial stress σ_c·1, held as σ_xx in plane strain [Pa]
  std::vector<material::Tensor2> table;  // strain_table: total strain per step
};

struct PointCase {
  std::filesystem::path file;
  MaterialModel model;
  LoadPath path;
};

PointCase load_point_case(const std::filesystem::path& file);

// Reads a strain table: header naming eps_xx, eps_yy, eps_zz, eps_xy and optionally eps_yz,
// eps_xz (any order), one row of strain per step.
std::vector<material::Tensor2> read_strain_table(const std::filesystem::path& file);

}  // namespace crushband::scene
