#include "crushband/scene/scene.hpp"

#include <cmath>
#include <fstream>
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
  f.control = t.enumeration<PathControl>("control", {{"neck", PathControl::neck},
                                                     {"dissipation", PathControl::dissipation},
                                                     {"displacement", PathControl::displacement}});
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

Scene load_scene(const std::filesystem::path& file) {
  const toml::table doc = parse_file(file);
  TableReader root(&doc, file, "");
  Scene s;
  s.file = file;
  {
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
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

}  // namespace crushband::scene
