#include "crushband/scene/scene.hpp"

#include <unistd.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace crushband::scene {

namespace {

Plate read_plate(TableReader& t) {
  Plate p;
  p.length = t.number("length", Range::positive());
  p.thickness = t.number("thickness", Range::open(0.0, p.length));
  p.clamp_length = t.number("clamp_length", Range::open(0.0, p.length), 0.25 * p.length);
  return p;
}

Geometry read_geometry(TableReader t) {
  Geometry g;
  if (t.choice("kind", {"specimen", "clamped_plate"}, "specimen") == "clamped_plate") {
    g.plate = read_plate(t);
    t.finish();
    return g;
  }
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

// The clamped plate has no platen and no confinement: an initial tip speed and an end time.
Loading read_plate_loading(TableReader t) {
  Loading l;
  l.tip_speed = t.number("tip_speed", Range::non_negative());
  l.end_time = t.number("end_time", Range::positive());
  t.finish();
  return l;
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

// Every drawn p_c0 must keep σ0 = σ_c·1 inside the yield surface (p_c0 ≤ σ_c): the field's 5-SD
// tail, 3e-7 of the points, stays at or below σ_c (Tuffeau: SD ≤ 12.5 % at −2.5 MPa, 2.1 % at −6).
Heterogeneity read_heterogeneity(TableReader t, const Loading& loading, double pc0) {
  Heterogeneity h;
  t.choice("field", {"pc0"}, "pc0");
  h.relative_sd = t.number("relative_sd", Range::closed(0.0, (1.0 - loading.confining / pc0) / 5.0));
  h.seed = std::uint64_t(t.integer("seed", 0, std::numeric_limits<long>::max()));
  t.finish();
  return h;
}

SphSettings read_sph(TableReader t, double run_extent) {
  SphSettings s;
  s.spacing = t.number("delta", Range::positive());
  s.kh = t.number("kh", Range::closed(1.0, 3.0), s.kh);
  s.courant = t.number("C0", {0.0, 1.0, true, false}, s.courant);
  const long needed = long(std::ceil(2.0 * s.kh - 1e-12));
  s.boundary_layers = t.integer("boundary_layers", needed, 10, needed);
  s.speed_scale = t.number("speed_scale", {1.0, INFINITY, false, true}, s.speed_scale);
  s.density_scale = t.number("density_scale", {1.0, INFINITY, false, true}, s.density_scale);
  s.output_interval = t.number("output_interval", {0.0, run_extent, true, false}, run_extent / 20.0);
  s.output_crushed_interval = t.number("output_crushed_interval", Range::closed(0.0, 1.0), 0.0);
  s.viscosity_alpha = t.number("viscosity_alpha", Range::non_negative(), s.viscosity_alpha);
  s.viscosity_beta = t.number("viscosity_beta", Range::non_negative(), s.viscosity_beta);
  s.kernel_correction = t.boolean("kernel_correction", false);
  s.dummy_velocity = t.enumeration<DummyVelocity>(
      "dummy_velocity", {{"platen", DummyVelocity::platen}, {"mirrored", DummyVelocity::mirrored}});
  s.artificial_stress = t.number("artificial_stress", Range::closed(0.0, 1.0), s.artificial_stress);
  s.plastic_driver = t.enumeration<PlasticDriver>(
      "plastic_driver", {{"lagged", PlasticDriver::lagged}, {"implicit", PlasticDriver::implicit}});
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
  f.dynamics = t.enumeration<FemDynamics>("dynamics", {{"quasi_static", FemDynamics::quasi_static},
                                                       {"implicit", FemDynamics::implicit}});
  f.spectral_radius = t.number("rho_infinity", Range::closed(0.0, 1.0), f.spectral_radius);
  f.plastic_driver = t.enumeration<PlasticDriver>(
      "plastic_driver", {{"implicit", PlasticDriver::implicit}, {"lagged", PlasticDriver::lagged}});
  f.linear_solver = t.enumeration<LinearSolver>("linear_solver", {{"mumps", LinearSolver::mumps},
                                                                   {"umfpack", LinearSolver::umfpack},
                                                                   {"gmres_amg", LinearSolver::gmres_amg}});
  f.linear_tolerance = t.number("linear_tolerance", {0.0, 1e-3, true, false}, f.linear_tolerance);
  if (f.dynamics == FemDynamics::implicit && f.control != PathControl::displacement)
    t.fail("control", f.control == PathControl::neck ? "\"neck\"" : "\"dissipation\"",
           "must be \"displacement\" with dynamics = \"implicit\" (the platen moves in time; the path controls are "
           "for quasi_static)");
  t.finish();
  return f;
}

OutputSettings read_output(TableReader t) {
  OutputSettings o;
  if (t.has("directory")) {
    o.directory = t.string("directory");
    if (o.directory.empty()) t.fail("directory", "\"\"", "must name a folder (leave the key out for out/<name>)");
  }
  o.figures = t.boolean("figures", true);
  t.finish();
  return o;
}

// The run name names the output folder, so it must be one plain file name.
std::string read_name(TableReader& root, const std::filesystem::path& file) {
  const std::string name = root.has("name") ? root.string("name") : file.stem().string();
  auto separator = [](unsigned char c) { return c == '/' || c == '\\' || c < 0x20; };
  const bool plain = !name.empty() && name != "." && name != ".." && std::none_of(name.begin(), name.end(), separator);
  if (!plain)
    root.fail("name", "\"" + name + "\"",
              "must be a plain file name (not empty, no '/', '\\' or control characters, not '.' or '..')");
  return name;
}

std::string with_unit(double x, const char* unit) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g %s", x, unit);
  return text;
}

double physical_memory_bytes() { return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE)); }

// Refuses a discretisation too coarse to mean anything or too large for this machine, before any
// solver allocates.
struct Extent {
  double across, min_across;  // points (particles or elements) across the specimen
  double count, bytes;        // particles or dofs in all, and their memory
  const char *across_unit, *count_unit;
};

void check_size(TableReader& t, std::string_view key, double value, const Extent& e) {
  const std::string v = with_unit(value, "m");
  if (!(e.across >= e.min_across))
    t.fail(key, v, "gives " + with_unit(e.across, e.across_unit) + " across the specimen; at least " +
                       with_unit(e.min_across, "") + "are needed");
  const double ram = max_memory_fraction * physical_memory_bytes();
  if (!(e.count <= max_discretisation_size) || !(e.bytes <= ram))
    t.fail(key, v, "gives about " + with_unit(e.count, e.count_unit) + " and " + with_unit(e.bytes * 1e-9, "GB") +
                       " of memory; the limits are " + with_unit(max_discretisation_size, e.count_unit) + " and " +
                       with_unit(ram * 1e-9, "GB") + " (90 % of this machine's memory)");
}

// The clamped plate: the particles across its thickness, and all of them (plate and clamp).
Extent plate_extent(const Plate& p, const SphSettings& sph) {
  const double layers = double(sph.boundary_layers), rows = std::ceil(p.thickness / sph.spacing);
  const double columns = std::ceil((p.length + p.clamp_length) / sph.spacing);
  const double particles = columns * rows + std::ceil(p.clamp_length / sph.spacing) * 2.0 * layers +
                           layers * (rows + 2.0 * layers);
  return {p.thickness / sph.spacing, min_particles_across_plate, particles,
          particles * 2.5e3 * (sph.kh / 1.5) * (sph.kh / 1.5), "particles", "particles"};
}

void check_sph_size(TableReader root, const Scene& s) {
  const SphSettings& sph = *s.sph;
  if (s.geometry.plate) {
    TableReader t = root.table("sph");
    check_size(t, "delta", sph.spacing, plate_extent(*s.geometry.plate, sph));
    return;
  }
  const double across = std::min(s.geometry.width, s.geometry.height) / sph.spacing;
  const double columns = std::ceil(s.geometry.width / sph.spacing);
  const double particles = columns * (std::ceil(s.geometry.height / sph.spacing) + 2.0 * double(sph.boundary_layers));
  // Measured: 2.3 kB per particle at k_h = 1.5 (the neighbour lists grow as k_h²).
  const double bytes = particles * 2.5e3 * (sph.kh / 1.5) * (sph.kh / 1.5);
  TableReader t = root.table("sph");
  check_size(t, "delta", sph.spacing, {across, min_particles_across, particles, bytes, "particles", "particles"});
}

void check_fem_size(TableReader root, const Scene& s) {
  const FemSettings& f = *s.fem;
  const Geometry& g = s.geometry;
  double cells = g.width * g.height / (f.element_size * f.element_size);
  if (f.neck_element_size && g.notch) cells += g.width * 2.0 * g.notch->height / std::pow(*f.neck_element_size, 2);
  const double per_cell = 2.0 * double(f.degree_displacement * f.degree_displacement) +
                          double(f.degree_nonlocal * f.degree_nonlocal);
  // Measured: 5.4 kB per dof with UMFPACK at 1e5 dofs (Q2/Q1); the factor grows with the mesh.
  const double dofs = cells * per_cell, bytes = dofs * 8e3;
  TableReader t = root.table("fem");
  const double across = std::min(g.width, g.height) / f.element_size;
  check_size(t, "element_size", f.element_size, {across, min_elements_across, dofs, bytes, "elements", "dofs"});
}

// The clamped plate is Gray et al.'s elastic benchmark, for the SPH only.
void check_plate_is_elastic_and_sph_only(TableReader& root, const Scene& s) {
  const std::string elastic = "must be \"none\" for the clamped plate (an elastic benchmark)";
  if (s.model.options.plasticity) root.table("plasticity").fail("model", "\"cam_clay\"", elastic);
  if (s.model.options.damage)
    root.table("damage").fail("model", "\"" + std::string(to_string(s.model.damage.model)) + "\"", elastic);
  if (root.has("fem"))
    throw InputError(s.file.string() + ": [fem]: the clamped plate is an SPH-only benchmark (run it with crushband run)");
}

}  // namespace

namespace {

// Sets one dotted key of `doc` to a TOML value, creating the tables on its way.
void apply_override(toml::table& doc, const std::filesystem::path& file, const std::string& assignment) {
  if (assignment.find_first_of("\n\r") != std::string::npos)
    throw InputError(file.string() + ": override '" + assignment.substr(0, assignment.find_first_of("\n\r")) +
                     "...': a value may not contain a line break");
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
  s.name = read_name(root, file);
  for (const char* required : {"geometry", "loading"})
    if (!root.has(required)) throw InputError(file.string() + ": missing table [" + std::string(required) + "]");
  s.geometry = read_geometry(root.table("geometry"));
  s.model = read_material_model(root);
  s.loading = s.geometry.plate ? read_plate_loading(root.table("loading"))
                               : read_loading(root.table("loading"), s.model.parameters.pc0);
  if (s.geometry.plate) check_plate_is_elastic_and_sph_only(root, s);
  if (root.has("heterogeneity"))
    s.heterogeneity = read_heterogeneity(root.table("heterogeneity"), s.loading, s.model.parameters.pc0);
  if (root.has("sph")) s.sph = read_sph(root.table("sph"), run_extent(s));
  if (root.has("fem")) s.fem = read_fem(root.table("fem"), s.loading);
  if (root.has("output")) s.output = read_output(root.table("output"));
  if (!s.sph && !s.fem) throw InputError(file.string() + ": a scene needs a [sph] or a [fem] section (or both)");
  root.finish();
  if (s.sph) check_sph_size(root, s);
  if (s.fem) check_fem_size(root, s);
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

double preconsolidation_at(const Scene& scene, const std::vector<std::uint32_t>& point) {
  const double mean = scene.model.parameters.pc0;
  if (!scene.heterogeneity) return mean;
  const std::uint64_t seed = scene.heterogeneity->seed;
  std::vector<std::uint32_t> words{std::uint32_t(seed), std::uint32_t(seed >> 32)};
  words.insert(words.end(), point.begin(), point.end());
  std::seed_seq sequence(words.begin(), words.end());
  std::mt19937_64 random(sequence);
  std::normal_distribution<double> normal(0.0, 1.0);
  return mean * (1.0 + scene.heterogeneity->relative_sd * normal(random));
}

double gradient_length_squared(const DamageSettings& d, double spacing, double h) {
  if (d.length) return *d.length * *d.length;
  if (d.length_over_spacing) return std::pow(*d.length_over_spacing * spacing, 2);
  return 5.0 * h * h / 36.0;
}

// Both texts as TOML documents, less what the solver never reads (an SPH run: [fem]; an FEM run:
// [sph] output_crushed_interval); a text that is not TOML (a scene built in code) is compared as text.
bool same_run_scene(const std::string& stored, const Scene& s, bool fem) {
  try {
    toml::table run = toml::parse(stored), asked = toml::parse(s.text);
    for (toml::table* doc : {&run, &asked})
      if (!fem) doc->erase("fem");
      else if (toml::table* sph = (*doc)["sph"].as_table()) sph->erase("output_crushed_interval");  // SPH snapshots only
    return run == asked;
  } catch (const toml::parse_error&) {
    return stored == s.text;
  }
}

}  // namespace crushband::scene
