#include "crushband/scene/point_case.hpp"

#include <fstream>
#include <map>
#include <sstream>

namespace crushband::scene {

// Every strain of a path, as a table row or as the [path] strain: beyond it small strain means nothing.
const Range strain_range = Range::closed(-0.5, 0.5);

std::vector<material::Tensor2> read_strain_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open strain table");
  std::string line;
  std::getline(in, line);
  const std::map<std::string, std::pair<int, int>> component{
      {"eps_xx", {0, 0}}, {"eps_yy", {1, 1}}, {"eps_zz", {2, 2}},
      {"eps_xy", {0, 1}}, {"eps_yz", {1, 2}}, {"eps_xz", {0, 2}}};
  std::vector<std::pair<int, int>> columns;
  {
    std::stringstream header(line);
    std::string name;
    while (std::getline(header, name, ',')) {
      name.erase(0, name.find_first_not_of(" \t\r"));
      name.erase(name.find_last_not_of(" \t\r") + 1);
      const auto it = component.find(name);
      if (it == component.end())
        throw InputError(file.string() + ":1: unknown column '" + name +
                         "' (allowed: eps_xx, eps_yy, eps_zz, eps_xy, eps_yz, eps_xz)");
      columns.push_back(it->second);
    }
  }
  for (const char* required : {"eps_xx", "eps_yy", "eps_zz", "eps_xy"}) {
    const auto rc = component.at(required);
    if (std::find(columns.begin(), columns.end(), rc) == columns.end())
      throw InputError(file.string() + ":1: missing column '" + required + "'");
  }
  std::vector<material::Tensor2> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream row(line);
    std::string cell;
    material::Tensor2 e = material::Tensor2::Zero();
    std::size_t c = 0;
    for (; std::getline(row, cell, ','); ++c) {
      if (c >= columns.size()) break;
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || !std::isfinite(v))
        throw InputError(file.string() + ":" + std::to_string(line_no) + ": '" + cell + "' is not a number");
      if (!strain_range.contains(v))
        throw InputError(file.string() + ":" + std::to_string(line_no) + ": strain " + cell + " must be in " +
                         strain_range.str());
      const auto [i, j] = columns[c];
      e(i, j) = e(j, i) = v;
    }
    if (c != columns.size())
      throw InputError(file.string() + ":" + std::to_string(line_no) + ": expected " +
                       std::to_string(columns.size()) + " values");
    rows.push_back(e);
  }
  if (rows.empty()) throw InputError(file.string() + ": the strain table has no rows");
  return rows;
}

PointCase load_point_case(const std::filesystem::path& file) {
  const toml::table doc = parse_file(file);
  TableReader root(&doc, file, "");
  PointCase c;
  c.file = file;
  c.model = read_material_model(root);
  if (!root.has("path")) throw InputError(file.string() + ": missing table [path]");
  TableReader t = root.table("path");
  const std::string type = t.choice("type", {"isotropic", "plane_strain_compression", "strain_table"});
  LoadPath& path = c.path;
  const double pc0 = c.model.parameters.pc0;
  // σ0 = σ_c·1 must lie inside the initial yield surface: p_c0 ≤ σ_c ≤ 0.
  path.confining = t.number("confining", Range::closed(pc0, 0.0), 0.0);
  if (type == "strain_table") {
    path.type = PathType::strain_table;
    const std::filesystem::path table = file.parent_path() / t.string("file");
    path.table = read_strain_table(table);
    path.steps = long(path.table.size());
  } else {
    path.type = type == "isotropic" ? PathType::isotropic : PathType::plane_strain_compression;
    path.strain = t.number("strain", strain_range);
    if (path.strain == 0.0) t.fail("strain", "0", "must be non-zero, in [-0.5, 0.5] (compression negative)");
    path.steps = t.integer("steps", 1, 10'000'000);
  }
  t.finish();
  root.finish();
  return c;
}

}  // namespace crushband::scene
