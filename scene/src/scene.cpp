#include "crushband/scene/scene.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace crushband::scene {

namespace {

Geometry read_geometry(TableReader t) {
  Geometry g;
  g.width = t.number("width", Range::positive());
  g.height = t.number("height", Range::positive());
  if (t.has("notch")) {
    TableReader n = t.table("notch");
    g.notch = Notch{n.number("height", Range::open(0.0, g.height)), n.number("depth", Range::open(0.0, 0.5 * g.width))};
    n.finish();
  }
  t.finish();
  return g;
}

Loading read_loading(TableReader t, double pc0) {
  Loading l;
  // σ0 = σ_c·1 must lie inside the initial yield surface.
  l.confining = t.number("confining", Range::closed(pc0, 0.0));
  l.platen_speed = t.number("platen_speed", Range::positive());
  l.final_strain = t.number("final_strain", {0.0, 0.5, true, false});
  l.contact = t.enumeration<PlatenContact>(
      "contact", {{"bonded", PlatenContact::bonded}, {"frictionless", PlatenContact::frictionless}});
  t.finish();
  return l;
}

Heterogeneity read_heterogeneity(TableReader t) {
  Heterogeneity h;
  t.choice("field", {"pc0"}, "pc0");
  h.relative_sd = t.number("relative_sd", {0.0, 0.5, false, true});
  h.seed = std::uint64_t(t.integer("seed", 0, std::numeric_limits<long>::max()));
  t.finish();
  return h;
}

SphSettings read_sph(TableReader t, const Loading& loading) {
  SphSettings s;
  s.spacing = t.number("delta", Range::positive());
  s.kh = t.number("kh", Range::closed(1.0, 3.0), s.kh);
  s.courant = t.number("C0", {0.0, 1.0, true, false}, s.courant);
  const long needed = long(std::ceil(2.0 * s.kh - 1e-12));
  s.boundary_layers = t.integer("boundary_layers", needed, 10, needed);
  s.speed_scale = t.number("speed_scale", {1.0, INFINITY, false, true}, s.speed_scale);
  s.density_scale = t.number("density_scale", {1.0, INFINITY, false, true}, s.density_scale);
  s.output_interval = t.number("output_interval", {0.0, loading.final_strain, true, false}, loading.final_strain / 20.0);
  s.viscosity_alpha = t.number("viscosity_alpha", Range::non_negative(), s.viscosity_alpha);
  s.viscosity_beta = t.number("viscosity_beta", Range::non_negative(), s.viscosity_beta);
  s.kernel_correction = t.boolean("kernel_correction", false);
  t.finish();
  return s;
}

FemSettings read_fem(TableReader t, const Loading& loading) {
  FemSettings f;
  f.element_size = t.number("element_size", Range::positive());
  f.degree_displacement = t.integer("degree_displacement", 1, 3, f.degree_displacement);
  f.degree_nonlocal = t.integer("degree_nonlocal", 1, 3, f.degree_nonlocal);
  f.neck_element_size = t.optional_number("neck_element_size", {0.0, f.element_size, true, false});
  f.initial_step = t.number("initial_step", {0.0, loading.final_strain, true, false}, loading.final_strain / 100.0);
  f.min_step = t.number("min_step", {0.0, f.initial_step, true, false}, f.initial_step * 1e-4);
  f.newton_tolerance = t.number("newton_tolerance", Range::open(0.0, 1.0), f.newton_tolerance);
  f.max_iterations = t.integer("max_iterations", 1, 1000, f.max_iterations);
  f.viscous_time = t.number("viscous_time", Range::non_negative(), 0.0);
  f.control = t.enumeration<PathControl>("control", {{"displacement", PathControl::displacement},
                                                     {"dissipation", PathControl::dissipation},
                                                     {"neck", PathControl::neck}});
  t.finish();
  return f;
}

OutputSettings read_output(TableReader t) {
  OutputSettings o;
  if (t.has("directory")) o.directory = t.string("directory");
  o.figures = t.boolean("figures", true);
  t.finish();
  return o;
}

}  // namespace

namespace {

// Sets one dotted key of `doc` to a TOML value, creating the tables on its way.
void apply_override(toml::table& doc, const std::filesystem::path& file, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? "" : assignment.substr(0, eq);
  if (key.empty() || key.front() == '.' || key.back() == '.')
    throw InputError(file.string() + ": override '" + assignment + "': expected key=value with a dotted key, e.g. sph.delta=0.4e-3");
  toml::table value;
  try {
    value = toml::parse("v = " + assignment.substr(eq + 1));
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ": override '" + assignment + "': the value is not TOML (" +
                     std::string(e.description()) + "; strings need quotes)");
  }
  toml::table* t = &doc;
  std::size_t begin = 0;
  for (std::size_t dot; (dot = key.find('.', begin)) != std::string::npos; begin = dot + 1) {
    const std::string part = key.substr(begin, dot - begin);
    if (!t->contains(part)) t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (!t) throw InputError(file.string() + ": override '" + assignment + "': " + part + " is not a table");
  }
  t->insert_or_assign(key.substr(begin), std::move(*value.get("v")));
}

}  // namespace

Scene load_scene(const std::filesystem::path& file, std::span<const std::string> overrides) {
  toml::table doc = parse_file(file);
  for (const std::string& o : overrides) apply_override(doc, file, o);
  TableReader root(&doc, file, "");
  Scene s;
  s.file = file;
  {
    std::ostringstream text;
    if (overrides.empty()) text << std::ifstream(file).rdbuf();
    else {
      text << "# " << file.string() << " with";
      for (const std::string& o : overrides) text << " " << o;
      text << "\n" << doc << "\n";
    }
    s.text = text.str();
  }
  s.name = root.has("name") ? root.string("name") : file.stem().string();
  for (const char* required : {"geometry", "loading"})
    if (!root.has(required)) throw InputError(file.string() + ": missing table [" + std::string(required) + "]");
  s.geometry = read_geometry(root.table("geometry"));
  s.model = read_material_model(root);
  s.loading = read_loading(root.table("loading"), s.model.parameters.pc0);
  if (root.has("heterogeneity")) s.heterogeneity = read_heterogeneity(root.table("heterogeneity"));
  if (root.has("sph")) s.sph = read_sph(root.table("sph"), s.loading);
  if (root.has("fem")) s.fem = read_fem(root.table("fem"), s.loading);
  if (root.has("output")) s.output = read_output(root.table("output"));
  if (!s.sph && !s.fem) throw InputError(file.string() + ": a scene needs a [sph] or a [fem] section (or both)");
  root.finish();
  return s;
}

bool in_notch(const Notch& n, double inward, double y, double mid) {
  return inward < n.depth * (1.0 - std::abs(y - mid) / (0.5 * n.height));
}

std::vector<double> preconsolidation_field(const Scene& scene, std::size_t n) {
  const double mean = scene.model.parameters.pc0;
  std::vector<double> pc0(n, mean);
  if (!scene.heterogeneity) return pc0;
  std::mt19937_64 random(scene.heterogeneity->seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double& v : pc0) v = mean * (1.0 + scene.heterogeneity->relative_sd * normal(random));
  return pc0;
}

double gradient_length_squared(const DamageSettings& d, double spacing, double h) {
  if (d.length) return *d.length * *d.length;
  if (d.length_over_spacing) return std::pow(*d.length_over_spacing * spacing, 2);
  return 5.0 * h * h / 36.0;
}

}  // namespace crushband::scene
