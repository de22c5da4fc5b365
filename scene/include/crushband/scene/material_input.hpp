#pragma once
// [material], [damage] and [plasticity] tables, shared by point files and scenes
// (schema: cases/README.md).
#include <optional>
#include <string>

#include "crushband/material/parameters.hpp"
#include "crushband/scene/input.hpp"

namespace crushband::scene {

enum class NonlocalModel { none, local, integral, gradient };

struct DamageSettings {
  NonlocalModel model = NonlocalModel::integral;
  std::optional<double> length;               // l [m]
  std::optional<double> length_over_spacing;  // l/Δ
  bool normalise = true;                      // Eq. 31 divided by Σ W V (docs/model.md §3)
};

struct MaterialModel {
  std::string preset;  // empty when every constant is given
  material::Parameters parameters;
  material::ModelOptions options;
  DamageSettings damage;
};

// Reads the three tables from the file's root; the caller finishes the root reader.
MaterialModel read_material_model(TableReader& root);

std::string_view to_string(NonlocalModel m);

}  // namespace crushband::scene
