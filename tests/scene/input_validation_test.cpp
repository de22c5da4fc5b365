// Every kind of bad input gives an InputError naming the file, the key, the value and the
// allowed range (foundation issue, "Validation").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include "../scratch_dir.hpp"

#include "crushband/scene/point_case.hpp"

using namespace crushband::scene;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = crushband::testing::scratch_dir();
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

const std::string good_path = "[path]\ntype = \"isotropic\"\nconfining = -1e6\nstrain = -0.01\nsteps = 10\n";

// Loads text expected to fail and returns the message.
std::string error_of(const std::string& text) {
  const fs::path file = write("bad.toml", text);
  try {
    load_point_case(file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

void expect_mentions(const std::string& message, std::initializer_list<std::string> parts) {
  for (const auto& part : parts) EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

}  // namespace

TEST(Input, PresetWithOverridesIsRead) {
  const auto c = load_point_case(write("ok.toml", "[material]\npreset = \"tuffeau\"\ntheta = 0.5\nE = 2000000000\n" + good_path));
  EXPECT_EQ(c.model.preset, "tuffeau");
  EXPECT_EQ(c.model.parameters.theta, 0.5);
  EXPECT_EQ(c.model.parameters.E, 2e9);  // an integer is a number too
  EXPECT_EQ(c.model.parameters.M, 1.65);  // untouched preset value
  EXPECT_EQ(c.model.options.driver, crushband::material::DamageDriver::plastic);
  EXPECT_EQ(c.model.options.strain_reference, crushband::material::StrainReference::stress_free);
  EXPECT_EQ(c.path.steps, 10);
}

TEST(Input, OutOfRangeValuesNameFileKeyValueAndRange) {
  const std::string head = "[material]\npreset = \"bentheim\"\n";
  expect_mentions(error_of(head + "nu = 0.5\n" + good_path), {"bad.toml", "material.nu", "0.5", "(-1, 0.5)"});
  expect_mentions(error_of(head + "theta = 1.2\n" + good_path), {"material.theta", "1.2", "[0, 1]"});
  expect_mentions(error_of(head + "pc0 = 3e6\n" + good_path), {"material.pc0", "3000000", "(-inf, 0)"});
  expect_mentions(error_of(head + "E = -1\n" + good_path), {"material.E", "(0, inf)"});
  expect_mentions(error_of(head + "kbar = 1\n" + good_path), {"material.kbar", "[0, 1)"});
  expect_mentions(error_of(head + "kappa_swelling = 0.2\n" + good_path), {"material.lambda", "kappa_swelling"});
  expect_mentions(error_of(head + "[path]\ntype = \"isotropic\"\nconfining = -500e6\nstrain = -0.01\nsteps = 10\n"),
                  {"path.confining", "[-420000000, 0]"});
  expect_mentions(error_of(head + "[path]\ntype = \"isotropic\"\nstrain = -0.01\nsteps = 0\n"),
                  {"path.steps", "[1, 10000000]"});
}

TEST(Input, WrongTypesAreErrors) {
  const std::string head = "[material]\npreset = \"bentheim\"\n";
  expect_mentions(error_of(head + "nu = \"0.3\"\n" + good_path), {"material.nu", "must be a number"});
  expect_mentions(error_of(head + "[damage]\nnormalise = 1\n" + good_path), {"damage.normalise", "true or false"});
  expect_mentions(error_of(head + "[path]\ntype = \"isotropic\"\nstrain = -0.01\nsteps = 2.5\n"),
                  {"path.steps", "an integer"});
  expect_mentions(error_of("material = 3\n" + good_path), {"material", "must be a table"});
}

TEST(Input, UnknownKeysAndChoicesAreErrors) {
  const std::string head = "[material]\npreset = \"bentheim\"\n";
  expect_mentions(error_of(head + "thetta = 0.9\n" + good_path), {"unknown key", "material.thetta"});
  expect_mentions(error_of(head + good_path + "[extra]\nx = 1\n"), {"unknown key", "extra"});
  expect_mentions(error_of(head + "[damage]\ndriver = \"plasticc\"\n" + good_path),
                  {"damage.driver", "\"plastic\", \"total\", \"gated\""});
  expect_mentions(error_of("[material]\npreset = \"granite\"\n" + good_path), {"material.preset", "bentheim"});
  expect_mentions(error_of(head + "[damage]\nl = 1e-3\nl_over_delta = 2\n" + good_path), {"either l or l_over_delta"});
}

TEST(Input, MissingKeysAndTablesAreErrors) {
  expect_mentions(error_of(good_path), {"missing table [material]"});
  expect_mentions(error_of("[material]\npreset = \"bentheim\"\n"), {"missing table [path]"});
  // Without a preset every constant must be present.
  expect_mentions(error_of("[material]\nE = 1e9\n" + good_path), {"missing key", "material.nu"});
  expect_mentions(error_of("[material]\npreset = \"bentheim\"\n[path]\ntype = \"isotropic\"\nsteps = 3\n"),
                  {"missing key", "path.strain"});
}

TEST(Input, SyntaxErrorsGiveLineAndColumn) {
  expect_mentions(error_of("[material\npreset = 1\n"), {"bad.toml:1:"});
}

TEST(Input, StrainTableIsReadAndChecked) {
  write("table.csv", "eps_xx,eps_yy,eps_zz,eps_xy\n0,-1e-3,0,1e-4\n1e-4,-2e-3,0,2e-4\n");
  const auto c = load_point_case(write("table.toml", "[material]\npreset = \"tuffeau\"\n[path]\ntype = \"strain_table\"\n"
                                                     "confining = -1e6\nfile = \"table.csv\"\n"));
  ASSERT_EQ(c.path.table.size(), 2u);
  EXPECT_EQ(c.path.table[1](1, 1), -2e-3);
  EXPECT_EQ(c.path.table[1](1, 0), 2e-4);
  write("bad.csv", "eps_xx,eps_yy,eps_zz,eps_xy\n0,-1e-3,zero,1e-4\n");
  expect_mentions(error_of("[material]\npreset = \"tuffeau\"\n[path]\ntype = \"strain_table\"\nfile = \"bad.csv\"\n"),
                  {"bad.csv:2", "'zero' is not a number"});
  write("bad2.csv", "eps_xx,eps_yy,eps_zz\n0,-1e-3,0\n");
  expect_mentions(error_of("[material]\npreset = \"tuffeau\"\n[path]\ntype = \"strain_table\"\nfile = \"bad2.csv\"\n"),
                  {"missing column 'eps_xy'"});
}
