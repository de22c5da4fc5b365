// Scene files: the shipped default scene reads as docs/model.md §8 describes it; bad scenes give
// errors naming file, key and range.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>
#include "../scratch_dir.hpp"

#include "crushband/scene/scene.hpp"

using namespace crushband::scene;
namespace fs = std::filesystem;

namespace {
fs::path write(const std::string& text) {
  const fs::path file = crushband::testing::scratch_dir() / "scene.toml";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

std::string error_of(const std::string& text) {
  try {
    load_scene(write(text));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

const std::string base =
    "[geometry]\nwidth = 0.01\nheight = 0.02\n[material]\npreset = \"tuffeau\"\n"
    "[loading]\nconfining = -1e6\nplaten_speed = 1e-4\nfinal_strain = 0.02\n";
}  // namespace

TEST(Scene, DefaultSceneReadsAsTheModelDescribesIt) {
  const Scene s = load_scene(fs::path(CRUSHBAND_SOURCE_DIR) / "cases" / "bentheim_notched.toml");
  EXPECT_EQ(s.name, "bentheim_notched");
  EXPECT_DOUBLE_EQ(s.geometry.width, 18.4e-3);
  EXPECT_DOUBLE_EQ(s.geometry.height, 38.1e-3);
  ASSERT_TRUE(s.geometry.notch);
  EXPECT_DOUBLE_EQ(s.geometry.notch->depth, 2e-3);
  EXPECT_EQ(s.model.parameters.pc0, -420e6);
  EXPECT_EQ(s.model.damage.model, NonlocalModel::integral);
  EXPECT_EQ(s.loading.confining, -250e6);
  ASSERT_TRUE(s.sph);
  EXPECT_EQ(s.sph->boundary_layers, 3);  // ⌈2 k_h⌉ at k_h = 1.5
  EXPECT_EQ(s.sph->dummy_velocity, DummyVelocity::platen);
  EXPECT_EQ(s.sph->plastic_driver, PlasticDriver::lagged);
  EXPECT_EQ(s.sph->output_crushed_interval, 0.0);  // no snapshot but the output interval's
  EXPECT_EQ(load_scene(fs::path(CRUSHBAND_SOURCE_DIR) / "cases" / "tuffeau_4p0.toml").sph->output_crushed_interval, 0.02);
  ASSERT_TRUE(s.fem);
  EXPECT_EQ(s.fem->degree_displacement, 2);
  EXPECT_EQ(s.fem->linear_solver, LinearSolver::mumps);
  EXPECT_EQ(s.fem->linear_tolerance, 1e-10);
  EXPECT_NE(s.text.find("[geometry]"), std::string::npos);
}

TEST(Scene, BadScenesAreRejectedWithTheKeyAndRange) {
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  has(error_of(base), "needs a [sph] or a [fem]");
  has(error_of(base + "[sph]\ndelta = 1e-3\nkh = 1.5\nboundary_layers = 2\n"), "sph.boundary_layers");
  has(error_of(base + "[sph]\ndelta = 1e-3\nCO = 0.1\n"), "unknown key 'sph.CO'");
  has(error_of(base + "[sph]\ndelta = 1e-3\ndummy_velocity = \"mirror\"\n"), "sph.dummy_velocity");
  has(error_of(base + "[sph]\ndelta = 1e-3\ndummy_velocity = \"mirror\"\n"), "\"platen\", \"mirrored\"");
  has(error_of(base + "[sph]\ndelta = 1e-3\nplastic_driver = \"explicit\"\n"),
      "'sph.plastic_driver' = \"explicit\"");
  has(error_of(base + "[sph]\ndelta = 1e-3\nplastic_driver = \"explicit\"\n"), "\"lagged\", \"implicit\"");
  has(error_of(base + "[sph]\ndelta = -1e-3\n"), "sph.delta");
  has(error_of(base + "[sph]\ndelta = 1e-3\noutput_crushed_interval = 1.5\n"),
      "'sph.output_crushed_interval' = 1.5: must be in [0, 1]");
  has(error_of(base + "[sph]\ndelta = 1e-3\n[geometry.notch]\nheight = 1e-3\ndepth = 6e-3\n"),
      "geometry.notch.depth' = 0.006: must be in (0, 0.005)");
  has(error_of(base + "[fem]\nelement_size = 1e-3\ndegree_displacement = 4\n"), "fem.degree_displacement");
  has(error_of(base + "[fem]\nelement_size = 1e-3\ninitial_step = 1e-3\nmin_step = 1e-2\n"), "fem.min_step");
  has(error_of(base + "[fem]\nelement_size = 1e-3\ndynamics = \"sideways\"\n"), "fem.dynamics");
  has(error_of(base + "[fem]\nelement_size = 1e-3\ndynamics = \"sideways\"\n"), "quasi_static");
  has(error_of(base + "[fem]\nelement_size = 1e-3\nplastic_driver = \"staggered\"\n"), "fem.plastic_driver");
  has(error_of(base + "[fem]\nelement_size = 1e-3\nlinear_solver = \"pardiso\"\n"),
      "'fem.linear_solver' = \"pardiso\"");
  has(error_of(base + "[fem]\nelement_size = 1e-3\nlinear_solver = \"pardiso\"\n"), "\"mumps\", \"umfpack\", \"gmres_amg\"");
  has(error_of(base + "[fem]\nelement_size = 1e-3\nlinear_tolerance = 0.0\n"),
      "'fem.linear_tolerance' = 0: must be in (0, 0.001]");
  has(error_of(base + "[fem]\nelement_size = 1e-3\ndynamics = \"implicit\"\nrho_infinity = -0.5\n"),
      "fem.rho_infinity' = -0.5: must be in [0, 1]");
  has(error_of(base + "[fem]\nelement_size = 1e-3\ndynamics = \"implicit\"\ncontrol = \"neck\"\n"), "fem.control");
  has(error_of(base + "[sph]\ndelta = 1e-3\n[heterogeneity]\nrelative_sd = 0.01\n"), "missing key 'heterogeneity.seed'");
  // Tuffeau p_c0 = −6.7 MPa at σ_c = −6 MPa: SD ≤ (1 − 6/6.7)/5 = 2.09 %, so that p_c0 ≤ σ_c within 5 SD.
  const std::string at_6MPa = "[geometry]\nwidth = 0.01\nheight = 0.02\n[material]\npreset = \"tuffeau\"\n"
                              "[loading]\nconfining = -6e6\nplaten_speed = 1e-4\nfinal_strain = 0.02\n[sph]\ndelta = 1e-3\n";
  has(error_of(at_6MPa + "[heterogeneity]\nrelative_sd = 0.03\nseed = 1\n"),
      "'heterogeneity.relative_sd' = 0.03: must be in [0, 0.0208955223881]");
  EXPECT_NO_THROW(load_scene(write(at_6MPa + "[heterogeneity]\nrelative_sd = 0.02\nseed = 1\n")));
  has(error_of(base + "[sph]\ndelta = 1e-3\n[loading]\nx = 1\n"), "scene.toml:");
  has(error_of(base + "[sph]\ndelta = 1e-3\n[output]\nfigures = 3\n"), "output.figures");
  has(error_of(base + "[sph]\ndelta = 1e-3\n[output]\nformat = \"vtk\"\n"), "unknown key 'output.format'");
}

TEST(Scene, OutputTable) {
  const Scene plain = load_scene(write(base + "[sph]\ndelta = 1e-3\n"));
  EXPECT_TRUE(plain.output.directory.empty());
  EXPECT_TRUE(plain.output.figures);
  const Scene s = load_scene(write(base + "[sph]\ndelta = 1e-3\n[output]\ndirectory = \"runs/a\"\nfigures = false\n"));
  EXPECT_EQ(s.output.directory, "runs/a");
  EXPECT_FALSE(s.output.figures);
}

// Overrides (the studies' variants and `--set`) are validated like the file, and the stored text
// reproduces the overridden scene when read again.
TEST(Scene, OverridesApplyBeforeValidationAndAreRecorded) {
  const fs::path file = fs::path(CRUSHBAND_SOURCE_DIR) / "cases" / "bentheim_notched.toml";
  const std::vector<std::string> set = {"sph.delta=0.4e-3", "sph.kh=1.875", "damage.model=\"gradient\"",
                                        "damage.l_over_delta=2.0"};
  const Scene s = load_scene(file, set);
  EXPECT_DOUBLE_EQ(s.sph->spacing, 0.4e-3);
  EXPECT_DOUBLE_EQ(s.sph->kh, 1.875);
  EXPECT_EQ(s.model.damage.model, NonlocalModel::gradient);
  EXPECT_NE(s.text.find("sph.delta=0.4e-3"), std::string::npos);
  const Scene again = load_scene(write(s.text));
  EXPECT_DOUBLE_EQ(again.sph->spacing, 0.4e-3);
  EXPECT_DOUBLE_EQ(*again.model.damage.length_over_spacing, 2.0);
  EXPECT_DOUBLE_EQ(again.geometry.notch->depth, 2.0e-3);

  auto error = [&](const std::string& o) {
    try {
      load_scene(file, std::vector<std::string>{o});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted " << o;
    return std::string();
  };
  EXPECT_NE(error("sph.delta=-1").find("sph.delta"), std::string::npos);
  EXPECT_NE(error("sph.deltaa=1e-3").find("sph.deltaa"), std::string::npos);
  EXPECT_NE(error("sph.delta").find("expected key=value"), std::string::npos);
  EXPECT_NE(error("damage.model=gradient").find("not TOML"), std::string::npos);
  EXPECT_NE(error("name.x=1").find("not a table"), std::string::npos);
}

// A run's stored scene matches the scene asked for when the documents agree: layout, comments and
// the override record do not count, and the SPH ignores [fem]; any other value does.
TEST(Scene, AStoredSceneIsTheSameRunWhenItsDocumentAgreesForThatSolver) {
  const fs::path file = fs::path(CRUSHBAND_SOURCE_DIR) / "cases" / "bentheim_notched.toml";
  const Scene shipped = load_scene(file);
  const Scene set = load_scene(file, std::vector<std::string>{"sph.delta=0.5e-3"});  // the shipped value
  EXPECT_NE(set.text, shipped.text);
  EXPECT_TRUE(same_run_scene(shipped.text, set, false));
  EXPECT_TRUE(same_run_scene(shipped.text, set, true));
  const Scene fem_mesh = load_scene(file, std::vector<std::string>{"fem.element_size=1e-3"});
  EXPECT_TRUE(same_run_scene(shipped.text, fem_mesh, false));
  EXPECT_FALSE(same_run_scene(shipped.text, fem_mesh, true));
  const Scene spacing = load_scene(file, std::vector<std::string>{"sph.delta=0.4e-3", "sph.kh=1.875"});
  EXPECT_FALSE(same_run_scene(shipped.text, spacing, false));
  EXPECT_FALSE(same_run_scene(shipped.text, spacing, true));
  const Scene crushing = load_scene(file, std::vector<std::string>{"sph.output_crushed_interval=0.02"});
  EXPECT_FALSE(same_run_scene(shipped.text, crushing, false));  // more SPH snapshots
  EXPECT_TRUE(same_run_scene(shipped.text, crushing, true));    // a key the FEM does not read
  EXPECT_FALSE(same_run_scene("[geometry\n", shipped, false));
  Scene built_in_code = shipped;
  built_in_code.text = "block of 18 x 38 particles";
  EXPECT_TRUE(same_run_scene(built_in_code.text, built_in_code, false));
  EXPECT_FALSE(same_run_scene(built_in_code.text + " changed", built_in_code, true));
}

// A scene too coarse to mean anything, or too large for the machine, is refused before any
// solver allocates; the estimate is in the message. The limits bite at the values below.
TEST(Scene, DiscretisationsBeyondTheLimitsAreRefusedWithTheirEstimate) {
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  EXPECT_NO_THROW(load_scene(write(base + "[sph]\ndelta = 1e-3\n")));  // 10 across: the smallest allowed
  has(error_of(base + "[sph]\ndelta = 1.1e-3\n"), "key 'sph.delta' = 0.0011 m: gives 9.09 particles across");
  has(error_of(base + "[sph]\ndelta = 1.0\n"), "at least 10 are needed");
  has(error_of(base + "[sph]\ndelta = 1e-7\n"), "gives about 2e+10 particles");
  // 1e300 m overflowed the particle count to a 72-particle specimen.
  has(error_of("[geometry]\nwidth = 1e300\nheight = 0.02\n" + base.substr(base.find("[material]")) +
               "[sph]\ndelta = 1e-3\n"),
      "e+304 particles");
  EXPECT_NO_THROW(load_scene(write(base + "[fem]\nelement_size = 2.5e-3\n")));  // 4 elements across
  has(error_of(base + "[fem]\nelement_size = 3e-3\n"), "fem.element_size' = 0.003 m: gives 3.33 elements across");
  has(error_of(base + "[fem]\nelement_size = 1e-6\n"), "dofs and");
}

TEST(Scene, TheNameIsAPlainFileName) {
  for (const char* bad : {"../../../x", "a/b", "", "..", "a\\\\b"})
    EXPECT_NE(error_of("name = \"" + std::string(bad) + "\"\n" + base + "[sph]\ndelta = 1e-3\n").find("plain file name"),
              std::string::npos)
        << bad;
  EXPECT_EQ(load_scene(write("name = \"run_1.b\"\n" + base + "[sph]\ndelta = 1e-3\n")).name, "run_1.b");
}

TEST(Scene, AnOverrideWithALineBreakIsRefused) {
  const fs::path file = write(base + "[sph]\ndelta = 1e-3\n");
  const std::vector<std::string> sets = {"sph.C0=0.1\n[x]"};
  try {
    load_scene(file, sets);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("may not contain a line break"), std::string::npos) << e.what();
  }
}

namespace {
const std::string plate =
    "[geometry]\nkind = \"clamped_plate\"\nlength = 0.2\nthickness = 0.02\n"
    "[material]\npreset = \"bentheim\"\nE = 2e6\nnu = 0.3975\nrho0 = 1000.0\n"
    "[damage]\nmodel = \"none\"\n[plasticity]\nmodel = \"none\"\n[loading]\ntip_speed = 0.5\nend_time = 0.3\n"
    "[sph]\ndelta = 2e-3\n";

// The plate scene with `line` put first in its [table] (a later value of a key replaces the first).
std::string plate_with(const std::string& table, const std::string& line) {
  std::string text = plate;
  const std::string header = "[" + table + "]\n";
  const std::string key = line.substr(0, line.find(' '));
  const std::size_t at = text.find(header) + header.size();
  const std::size_t old = text.find("\n" + key + " ", at - 1);
  if (old != std::string::npos && text.find('[', at) > old) text.erase(old + 1, text.find('\n', old + 1) - old);
  return text.insert(at, line + "\n");
}
}  // namespace

TEST(Scene, ClampedPlateReadsItsKeys) {
  const Scene s = load_scene(fs::path(CRUSHBAND_SOURCE_DIR) / "cases" / "oscillating_plate.toml");
  ASSERT_TRUE(s.geometry.plate);
  EXPECT_DOUBLE_EQ(s.geometry.plate->clamp_length, 0.05);
  EXPECT_DOUBLE_EQ(s.loading.end_time, 1.0);
  EXPECT_DOUBLE_EQ(s.sph->artificial_stress, 0.3);
  EXPECT_FALSE(s.model.options.plasticity || s.model.options.damage);
  const Scene d = load_scene(write(plate));
  EXPECT_DOUBLE_EQ(d.geometry.plate->clamp_length, 0.05);  // L/4 by default
  EXPECT_DOUBLE_EQ(d.sph->output_interval, 0.3 / 20.0);    // in seconds for the plate
  EXPECT_EQ(d.sph->artificial_stress, 0.0);                // off by default
}

TEST(Scene, BadClampedPlatesAreRejectedWithTheKeyAndRange) {
  auto has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  };
  has(error_of(plate_with("geometry", "kind = \"plate\"")), "geometry.kind");
  has(error_of(plate_with("geometry", "thickness = 0.3")), "geometry.thickness' = 0.3: must be in (0, 0.2)");
  has(error_of(plate_with("geometry", "clamp_length = 0.0")), "geometry.clamp_length");
  has(error_of(plate_with("geometry", "width = 0.01")), "unknown key 'geometry.width'");
  has(error_of(plate_with("loading", "tip_speed = -1.0")), "loading.tip_speed");
  has(error_of(plate_with("loading", "end_time = 0.0")), "loading.end_time' = 0: must be in (0, inf)");
  has(error_of(plate_with("loading", "confining = -1e6")), "unknown key 'loading.confining'");
  has(error_of(plate_with("sph", "artificial_stress = 1.5")), "sph.artificial_stress' = 1.5: must be in [0, 1]");
  has(error_of(base + "[sph]\ndelta = 1e-3\nartificial_stress = -0.1\n"), "sph.artificial_stress");
  has(error_of(plate_with("sph", "output_interval = 0.5")), "sph.output_interval");
  has(error_of(plate_with("sph", "delta = 6e-3")), "sph.delta");  // 3.3 particles across the thickness
  has(error_of(plate_with("plasticity", "model = \"cam_clay\"")), "plasticity.model");
  has(error_of(plate_with("damage", "model = \"integral\"")), "damage.model");
  has(error_of(plate + "[fem]\nelement_size = 1e-3\n"), "SPH-only");
}

// The p_c0 field: N(mean, (SD·mean)²) per point, the same for one seed, another for another seed.
// 2e5 points: the sample mean and SD are within 4 standard errors (SE of the mean SD/√n, of the SD
// SD/√(2n)), and the correlation of successive points within 4/√n of 0.
namespace {
void expect_normal_field(const std::vector<double>& field, double pc0, double relative_sd) {
  const auto n = double(field.size());
  double sum = 0.0, squares = 0.0, lagged = 0.0;
  for (double v : field) sum += v;
  const double mean = sum / n;
  for (std::size_t i = 0; i < field.size(); ++i) {
    squares += (field[i] - mean) * (field[i] - mean);
    if (i > 0) lagged += (field[i] - mean) * (field[i - 1] - mean);
  }
  const double sd = std::sqrt(squares / (n - 1.0)), expected_sd = relative_sd * std::abs(pc0);
  EXPECT_NEAR(mean, pc0, 4.0 * expected_sd / std::sqrt(n));
  EXPECT_NEAR(sd, expected_sd, 4.0 * expected_sd / std::sqrt(2.0 * n));
  EXPECT_NEAR(lagged / squares, 0.0, 4.0 / std::sqrt(n)) << "successive points correlated";
}
}  // namespace

TEST(Scene, ThePreconsolidationFieldIsNormalAndReproducibleFromItsSeed) {
  const std::string het = base + "[sph]\ndelta = 1e-3\n[heterogeneity]\nrelative_sd = 0.03\nseed = ";
  const Scene s = load_scene(write(het + "20263\n"));
  const std::size_t n = 200000;
  const std::vector<double> field = preconsolidation_field(s, n);
  ASSERT_EQ(field.size(), n);
  expect_normal_field(field, s.model.parameters.pc0, 0.03);
  const double pc0 = s.model.parameters.pc0;
  EXPECT_EQ(preconsolidation_field(s, n), field) << "one seed, two fields";
  EXPECT_NE(preconsolidation_field(load_scene(write(het + "20264\n")), n), field) << "another seed, the same field";
  const Scene homogeneous = load_scene(write(base + "[sph]\ndelta = 1e-3\n"));
  EXPECT_EQ(preconsolidation_field(homogeneous, 3), std::vector<double>(3, pc0));
}

// The FEM's draw keyed by the point (its cell's key and q, as the FEM makes them): the same field,
// each value a function of the seed and its key only, whatever the order of the calls.
TEST(Scene, ThePreconsolidationOfAKeyedPointIsNormalAndDependsOnTheKeyAlone) {
  const std::string het = base + "[sph]\ndelta = 1e-3\n[heterogeneity]\nrelative_sd = 0.03\nseed = ";
  const Scene s = load_scene(write(het + "20263\n"));
  std::vector<double> field;
  for (std::uint32_t cell = 0; cell < 50000; ++cell)
    for (std::uint32_t q = 0; q < 4; ++q) field.push_back(preconsolidation_at(s, {cell % 97, 3, cell, 0, q}));
  expect_normal_field(field, s.model.parameters.pc0, 0.03);
  EXPECT_EQ(preconsolidation_at(s, {49999 % 97, 3, 49999, 0, 3}), field.back()) << "not the key's alone";
  EXPECT_NE(preconsolidation_at(load_scene(write(het + "20264\n")), {49999 % 97, 3, 49999, 0, 3}), field.back())
      << "another seed, the same value";
  const Scene homogeneous = load_scene(write(base + "[sph]\ndelta = 1e-3\n"));
  EXPECT_EQ(preconsolidation_at(homogeneous, {1, 2, 3}), homogeneous.model.parameters.pc0);
}
