#include "crushband/fem/checkpoint.hpp"

#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/crc.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "crushband/scene/input.hpp"

namespace boost::serialization {
template <class Archive>
void serialize(Archive& a, crushband::fem::LoadPathState& s, const unsigned /*version*/) {
  a & s.strain & s.step_size & s.dt & s.mode & s.increment & s.first_increment & s.easy_steps & s.steps &
      s.newton_iterations & s.cuts;
}
template <class Archive>
void serialize(Archive& a, crushband::fem::RunProgress& p, const unsigned /*version*/) {
  a & p.path & p.next_output & p.outputs & p.peak_differential_stress & p.strain_at_peak & p.max_ekin_over_wext &
      p.max_ekin_over_work & p.wall_seconds;
}
}  // namespace boost::serialization

namespace crushband::fem {

bool RunProgress::output_due(double strain, double interval) {
  auto reached = [&] { return strain >= next_output * (1.0 - 1e-9); };  // round-off of Σ Δγ_a
  if (!reached()) return false;
  while (reached()) next_output += interval;
  return true;
}

namespace {

const std::string magic = "crushband FEM checkpoint 5";  // 5: the cells by key (any mesh partition)

std::uint32_t crc32_of(const std::string& bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

scene::InputError corrupted(const std::filesystem::path& file, const std::string& why) {
  return scene::InputError(file.string() + ": corrupted checkpoint (" + why + "); remove it to start the run afresh");
}

// The archive after the header "magic\ncrc32 length\n", refused unless both match.
std::string verified_archive(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw scene::InputError(file.string() + ": no checkpoint to resume from");
  std::string header, digest;
  if (!std::getline(in, header)) throw corrupted(file, "not a crushband FEM checkpoint");
  if (header != magic && header.rfind(magic.substr(0, magic.rfind(' ') + 1), 0) == 0)
    throw scene::InputError(file.string() + ": a checkpoint of format '" + header + "', which this build (format '" +
                            magic + "') does not read; resume it with the build that wrote it, or start afresh");
  if (header != magic) throw corrupted(file, "not a crushband FEM checkpoint");
  std::uint32_t crc = 0;
  std::size_t length = 0;
  if (!std::getline(in, digest) || std::sscanf(digest.c_str(), "%x %zu", &crc, &length) != 2)
    throw corrupted(file, "no checksum");
  std::ostringstream rest;
  rest << in.rdbuf();
  const std::string archive = rest.str();
  if (archive.size() != length)
    throw corrupted(file, std::to_string(archive.size()) + " bytes where " + std::to_string(length) + " were written");
  if (crc32_of(archive) != crc) throw corrupted(file, "CRC-32 mismatch");
  return archive;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const scene::Scene& scene, const GradientDamageSolver& solver,
                      const RunProgress& progress) {
  const std::string state = solver.committed_state();  // gathered from every process
  if (!solver.first_process()) return;
  std::ostringstream bytes;
  {
    boost::archive::binary_oarchive archive(bytes);
    archive << scene.text << progress << state;
  }
  const std::string archive = bytes.str();
  auto temporary = file;
  temporary += ".partial";
  {
    std::ofstream out(temporary, std::ios::binary);
    char digest[64];
    std::snprintf(digest, sizeof digest, "%08x %zu\n", unsigned(crc32_of(archive)), archive.size());
    out << magic << '\n' << digest << archive;
    out.close();
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write the checkpoint");
  }
  std::filesystem::rename(temporary, file);
}

RunProgress read_checkpoint(const std::filesystem::path& file, const scene::Scene& scene, GradientDamageSolver& solver) {
  std::istringstream bytes(verified_archive(file));
  std::string text, state;
  RunProgress progress;
  try {
    boost::archive::binary_iarchive archive(bytes);
    archive >> text;
    if (!scene::same_run_scene(text, scene, true))
      throw scene::InputError(file.string() + ": checkpoint written for another scene than " + scene.file.string());
    archive >> progress >> state;
    solver.restore_committed_state(state);
  } catch (const boost::archive::archive_exception& e) {
    throw corrupted(file, e.what());
  } catch (const std::invalid_argument& e) {
    throw scene::InputError(file.string() + ": checkpoint written for another mesh: " + e.what());
  }
  return progress;
}

}  // namespace crushband::fem
