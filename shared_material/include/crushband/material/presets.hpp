#pragma once
// The paper's three rocks (docs/model.md §8).
#include <optional>
#include <span>
#include <string_view>

#include "crushband/material/parameters.hpp"

namespace crushband::material {

std::optional<Parameters> preset(std::string_view name);
std::span<const std::string_view> preset_names();

}  // namespace crushband::material
