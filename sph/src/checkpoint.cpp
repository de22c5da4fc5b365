// The solver's checkpoint (docs/outputs.md): everything that determines the continuation, in one
// HDF5 file written atomically, read back only when every dataset is present, finite and sized.
#include <algorithm>
#include <cmath>

#include "crushband/io/errors.hpp"
#include "crushband/io/hdf5.hpp"
#include "crushband/sph/solver.hpp"

namespace crushband::sph {

using material::Tensor2;

namespace {

constexpr int state_size = 5 * 9 + 7;

void pack(const material::State& s, double* out) {
  for (const Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress, &s.initial_elastic_strain}) {
    std::copy(t->data(), t->data() + 9, out);
    out += 9;
  }
  const double scalars[7] = {s.kappa, s.damage, s.pc, s.plastic_volumetric_strain, s.accumulated_plastic_strain,
                             double(s.plastic), double(s.damage_growing)};
  std::copy(scalars, scalars + 7, out);
}

void unpack(const double* in, material::State& s) {
  for (Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress, &s.initial_elastic_strain}) {
    std::copy(in, in + 9, t->data());
    in += 9;
  }
  s.kappa = in[0];
  s.damage = in[1];
  s.pc = in[2];
  s.plastic_volumetric_strain = in[3];
  s.accumulated_plastic_strain = in[4];
  s.plastic = in[5] != 0.0;
  s.damage_growing = in[6] != 0.0;
}

}  // namespace

void Solver::write_checkpoint(const std::filesystem::path& file) const {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    io::Hdf5File h5(tmp, io::Hdf5File::Mode::create);
    const std::size_t n = std::size_t(p_.x.cols()), domain = std::size_t(p_.domain);
    h5.write_attribute("/", "scene", scene_.text);
    h5.write("/position", {p_.x.data(), 2 * n}, {n, 2});
    h5.write("/velocity", {p_.v.data(), 2 * n}, {n, 2});
    h5.write("/density", p_.rho, {n});
    h5.write("/neighbours_built_at", {neighbours_.built_at().data(), 2 * n}, {n, 2});
    std::vector<double> states(domain * state_size);
    for (std::size_t i = 0; i < domain; ++i) pack(p_.state[i], &states[i * state_size]);
    h5.write("/material_state", states, {domain, std::size_t(state_size)});
    h5.write("/top_force", top_force_, {domain});
    h5.write("/bottom_force", bottom_force_, {domain});
    const double scalars[] = {double(step_),        time_,          axial_strain_,        platen_velocity_,
                              external_work_,       internal_work_, viscous_work_,        plastic_dissipation_,
                              damage_dissipation_, confinement_plastic_work_};
    h5.write("/scalars", scalars, {std::size(scalars)});
    h5.close();  // a write refused here must not become the checkpoint
  }
  std::filesystem::rename(tmp, file);
}

void Solver::read_checkpoint(const std::filesystem::path& file) {
  try {
    restore_checkpoint(file);
  } catch (const io::FormatError& e) {
    throw io::FormatError(std::string("corrupted checkpoint: ") + e.what() + "; the run cannot be continued from it");
  }
}

void Solver::restore_checkpoint(const std::filesystem::path& file) {
  io::Hdf5File h5(file, io::Hdf5File::Mode::read);
  if (!scene::same_run_scene(h5.read_attribute("/", "scene"), scene_, false))
    throw io::FormatError(file.string() + ": was written for another scene");
  const std::size_t n = std::size_t(p_.x.cols()), domain = std::size_t(p_.domain);
  auto read = [&](const std::string& name, std::size_t size) {
    std::vector<double> v = h5.read(name);
    if (v.size() != size) throw io::FormatError(file.string() + ": " + name + " has the wrong size");
    if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
      throw io::FormatError(file.string() + ": " + name + " holds a value that is not finite");
    return v;
  };
  const auto x = read("/position", 2 * n), v = read("/velocity", 2 * n), built = read("/neighbours_built_at", 2 * n);
  const auto states = read("/material_state", domain * state_size);
  const auto top = read("/top_force", domain), bottom = read("/bottom_force", domain);
  const auto density = read("/density", n), s = read("/scalars", 10);
  // Everything is read and checked before the solver changes, so a bad file leaves it as it was.
  std::copy(x.begin(), x.end(), p_.x.data());
  std::copy(v.begin(), v.end(), p_.v.data());
  p_.rho = density;
  Positions<2> at(2, Eigen::Index(n));
  std::copy(built.begin(), built.end(), at.data());
  neighbours_.build(at, kernel_.support() + skin_);
  update_neighbour_list();
  cache_kernel();
  for (std::size_t i = 0; i < domain; ++i) {
    unpack(&states[i * state_size], p_.state[i]);
    p_.stress[i] = p_.state[i].stress;
  }
  top_force_ = top;
  bottom_force_ = bottom;
  step_ = long(s[0]);
  time_ = s[1];
  axial_strain_ = s[2];
  platen_velocity_ = s[3];
  external_work_ = s[4];
  internal_work_ = s[5];
  viscous_work_ = s[6];
  plastic_dissipation_ = s[7];
  damage_dissipation_ = s[8];
  confinement_plastic_work_ = s[9];
}

}  // namespace crushband::sph
