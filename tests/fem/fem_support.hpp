#pragma once
// Scenes of the FEM tests, built in code.
#include <string>

#include "crushband/material/presets.hpp"
#include "crushband/scene/scene.hpp"

namespace crushband::fem_testing {

inline scene::Scene fem_scene(const std::string& rock, double width, double height, double element, double confining) {
  scene::Scene s;
  s.file = "fem_test.toml";
  s.name = "fem_test";
  s.text = "fem test";
  s.geometry.width = width;
  s.geometry.height = height;
  s.model.preset = rock;
  s.model.parameters = *material::preset(rock);
  s.loading = {confining, 1e-4, 0.01, scene::PlatenContact::bonded};
  scene::FemSettings f;
  f.element_size = element;
  f.initial_step = 1e-3;
  f.min_step = 1e-7;
  f.newton_tolerance = 1e-10;
  s.fem = f;
  return s;
}

inline void elastic(scene::Scene& s) {
  s.model.options.plasticity = false;
  s.model.options.damage = false;
  s.model.damage.model = scene::NonlocalModel::none;
}

}  // namespace crushband::fem_testing
