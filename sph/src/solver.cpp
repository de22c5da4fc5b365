#include "crushband/sph/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "crushband/io/errors.hpp"
#include "crushband/io/hdf5.hpp"
#include "crushband/material/damage.hpp"
#include "crushband/material/energy.hpp"
#include "crushband/scene/input.hpp"
#include "crushband/sph/nonlocal.hpp"

namespace crushband::sph {

using material::Tensor2;

namespace {

const scene::SphSettings& sph_settings(const scene::Scene& s) {
  if (!s.sph) throw scene::InputError(s.file.string() + ": the SPH solver needs a [sph] section");
  return *s.sph;
}

// The in-plane block of a 3×3 tensor, and a 2×2 one embedded with zero out-of-plane parts.
Eigen::Matrix2d in_plane(const Tensor2& t) { return t.topLeftCorner<2, 2>(); }
Tensor2 embed(const Eigen::Matrix2d& m) {
  Tensor2 t = Tensor2::Zero();
  t.topLeftCorner<2, 2>() = m;
  return t;
}

// The rotation of one step with the Jaumann spin W = skew(L)Δt, integrated by Hughes & Winget
// (1980): Q = (1 − W/2)⁻¹(1 + W/2) is exactly orthogonal, so T ← Q·T·Qᵀ keeps T's invariants to
// round-off (T + W·T − T·W grows ‖T‖ by O(|W|²) every step). docs/model.md §3. In the plane,
// with w = W_yx, Q = [[1 − w²/4, −w], [w, 1 − w²/4]]/(1 + w²/4).
Tensor2 step_rotation(const Eigen::Matrix2d& L, double dt) {
  const double w = 0.5 * (L(1, 0) - L(0, 1)) * dt, scale = 1.0 / (1.0 + 0.25 * w * w);
  Tensor2 q = Tensor2::Identity();
  q(0, 0) = q(1, 1) = (1.0 - 0.25 * w * w) * scale;
  q(1, 0) = w * scale;
  q(0, 1) = -w * scale;
  return q;
}
void rotate(Tensor2& t, const Tensor2& rotation) { t = rotation * t * rotation.transpose(); }

std::string where(long step, int i, const Eigen::Vector2d& x) {
  std::ostringstream s;
  s << "step " << step << ", particle " << i << " at (" << x.x() << ", " << x.y() << ") m: ";
  return s.str();
}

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

Solver::Solver(const scene::Scene& s)
    : Solver(s, generate_specimen(s.geometry, sph_settings(s).spacing, sph_settings(s).boundary_layers)) {}

Solver::Solver(const scene::Scene& s, Specimen specimen)
    : scene_(s),
      parameters_(s.model.parameters),
      options_(s.model.options),
      specimen_(std::move(specimen)),
      kernel_(sph_settings(s).kh * specimen_.spacing) {
  const scene::SphSettings& sph = *s.sph;
  const int n = int(specimen_.positions.cols());
  const int domain = int(specimen_.domain_count);
  const double rho = parameters_.rho0 * sph.density_scale;
  const double sigma_c = s.loading.confining;
  p_.x = specimen_.positions;
  p_.v = Positions<2>::Zero(2, n);
  p_.a = Positions<2>::Zero(2, n);
  p_.mass.assign(std::size_t(n), rho * specimen_.spacing * specimen_.spacing);
  p_.rho.assign(std::size_t(n), rho);
  p_.drho.assign(std::size_t(n), 0.0);
  p_.kind = specimen_.kind;
  p_.domain = domain;
  p_.stress.assign(std::size_t(n), sigma_c * Tensor2::Identity());
  p_.velocity_gradient.assign(std::size_t(domain), Eigen::Matrix2d::Zero());
  p_.equivalent_strain.assign(std::size_t(domain), 0.0);
  p_.nonlocal_strain.assign(std::size_t(domain), 0.0);
  p_.state.reserve(std::size_t(domain));
  for (const double pc0 : scene::preconsolidation_field(s, std::size_t(domain)))
    p_.state.push_back(material::initial_state(parameters_, sigma_c, pc0));
  wave_speed_ = std::sqrt(parameters_.E / rho);
  dt_ = sph.courant * kernel_.h() / wave_speed_;
  platen_velocity_ = -s.loading.platen_speed * sph.speed_scale;
  gradient_length2_ = scene::gradient_length_squared(s.model.damage, specimen_.spacing, kernel_.h());
  skin_ = 0.25 * kernel_.h();
  neighbours_.build(p_.x, kernel_.support() + skin_);
  strain_new_.assign(std::size_t(domain), Tensor2::Zero());
  volume_.assign(std::size_t(n), 0.0);
  excess_.assign(std::size_t(n), Eigen::Matrix2d::Zero());
  for (auto* v : {&top_force_, &bottom_force_, &internal_power_, &viscous_power_, &plastic_dissipated_,
                  &damage_dissipated_, &confinement_plastic_})
    v->assign(std::size_t(domain), 0.0);
  update_neighbours();
}

long Solver::steps_to_finish() const {
  if (platen_velocity_ == 0.0) return 0;
  const double remaining = (scene_.loading.final_strain - axial_strain_) * specimen_.height;
  return std::max(0L, long(std::ceil(remaining / (-platen_velocity_ * dt_))));
}

void Solver::step() {
  update_neighbours();
  extrapolate_to_dummies();
  velocity_gradient_and_continuity();
  update_material();
  momentum();
  integrate();
}

void Solver::update_neighbours() {
  if (neighbours_.max_displacement(p_.x) > 0.5 * skin_) neighbours_.build(p_.x, kernel_.support() + skin_);
  neighbours_.evaluate_kernel(p_.x, kernel_);
  for (std::size_t i = 0; i < volume_.size(); ++i) volume_[i] = p_.mass[i] / p_.rho[i];
}

// Dummy stress: Shepard average of the domain neighbours (Yang et al. 2020), σ_c·1 without any.
// Bonded dummies move with their platen; frictionless ones also take the domain's lateral velocity.
void Solver::extrapolate_to_dummies() {
  const int n = int(p_.x.cols()), domain = int(p_.domain);
  const bool frictionless = scene_.loading.contact == scene::PlatenContact::frictionless;
  const Tensor2 confinement = scene_.loading.confining * Tensor2::Identity();
#pragma omp parallel for schedule(static)
  for (int i = domain; i < n; ++i) {
    double weight = 0.0, vx = 0.0;
    Tensor2 stress = Tensor2::Zero();
    neighbours_.for_each_pair(i, [&](int j, double wij, const auto&) {
      if (j >= domain) return;
      const double w = wij * volume_[j];
      weight += w;
      stress += w * p_.stress[j];
      vx += w * p_.v(0, j);
    });
    p_.stress[i] = weight > 0.0 ? Tensor2(stress / weight) : confinement;
    p_.v(0, i) = frictionless && weight > 0.0 ? vx / weight : 0.0;
    p_.v(1, i) = p_.kind[i] == ParticleKind::top_platen ? platen_velocity_ : 0.0;
  }
}

// L_i = Σ_j V_j (v_j − v_i) ⊗ ∇_iW_ij (Eq. 28), optionally times the inverse of
// Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij; ρ̇_i = Σ_j m_j (v_i − v_j)·∇_iW_ij (Eq. 29, sign of docs/model.md §3).
void Solver::velocity_gradient_and_continuity() {
  const int domain = int(p_.domain);
  const bool correct = scene_.sph->kernel_correction;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    Eigen::Matrix2d L = Eigen::Matrix2d::Zero(), moment = Eigen::Matrix2d::Zero();
    double drho = 0.0;
    neighbours_.for_each_pair(i, [&](int j, double, const auto& g) {
      const Eigen::Vector2d vij = p_.v.col(i) - p_.v.col(j);
      L.noalias() -= (volume_[j] * vij) * g.transpose();
      if (correct) moment.noalias() -= (volume_[j] * (p_.x.col(i) - p_.x.col(j))) * g.transpose();
      drho += p_.mass[j] * vij.dot(g);
    });
    p_.velocity_gradient[i] = correct ? Eigen::Matrix2d(L * moment.inverse()) : L;
    p_.drho[i] = drho;
  }
}

void Solver::update_material() {
  const int domain = int(p_.domain);
  const double sigma_c = scene_.loading.confining;
  const Tensor2 confinement = sigma_c * Tensor2::Identity();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    const Eigen::Matrix2d& L = p_.velocity_gradient[i];
    const Tensor2 rotation = step_rotation(L, dt_);
    material::State& s = p_.state[i];
    for (Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress}) rotate(*t, rotation);
    strain_new_[i] = s.strain + embed(0.5 * (L + L.transpose()) * dt_);
    if (options_.damage) p_.equivalent_strain[i] = material::local_equivalent_strain(parameters_, options_, s, strain_new_[i]);
  }
  if (options_.damage) nonlocal_equivalent_strain();

  int failed = domain;
  material::UpdateStatus failure = material::UpdateStatus::ok;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    material::State& s = p_.state[i];
    const Tensor2 dstrain = strain_new_[i] - s.strain;
    const material::Update u =
        material::update(parameters_, options_, s, strain_new_[i], p_.nonlocal_strain[i], false);
    if (u.status != material::UpdateStatus::ok) {
#pragma omp critical
      if (i < failed) {
        failed = i;
        failure = u.status;
      }
      continue;
    }
    internal_power_[i] = volume_[i] * (0.5 * (s.stress + u.state.stress) - confinement).cwiseProduct(dstrain).sum();
    const material::StepEnergy e = material::step_energy(parameters_, options_.degradation, s, u.state, sigma_c);
    plastic_dissipated_[i] = volume_[i] * e.plastic;
    damage_dissipated_[i] = volume_[i] * e.damage;
    confinement_plastic_[i] = volume_[i] * e.confinement;
    s = u.state;
    p_.stress[i] = s.stress;
  }
  if (failed < domain)
    throw Instability(where(step_, failed, p_.x.col(failed)) +
                      (failure == material::UpdateStatus::invalid_input
                           ? "non-finite strain increment or nonlocal equivalent strain"
                           : "return mapping did not converge"));
}

// Eq. 31 (integral, normalised or raw), Eq. 33 (gradient, l²·Morris Laplacian), or local.
void Solver::nonlocal_equivalent_strain() {
  const int domain = int(p_.domain);
  const std::span<const double> eq(p_.equivalent_strain);
  switch (scene_.model.damage.model) {
    case scene::NonlocalModel::integral:
      integral_average<2>(kernel_, neighbours_, domain, volume_, eq, scene_.model.damage.normalise,
                          p_.nonlocal_strain);
      break;
    case scene::NonlocalModel::gradient:
      morris_laplacian<2>(neighbours_, p_.x, domain, volume_, eq, p_.nonlocal_strain);
      for (int i = 0; i < domain; ++i) p_.nonlocal_strain[i] = eq[i] + gradient_length2_ * p_.nonlocal_strain[i];
      break;
    case scene::NonlocalModel::local:
    case scene::NonlocalModel::none:
      std::copy(eq.begin(), eq.end(), p_.nonlocal_strain.begin());
      break;
  }
}

// Eq. 30 with flexible confinement in the form that keeps σ = σ_c·1 at rest (docs/model.md §3):
// a_i = Σ_j m_j [(σ_i − σ_c1)/ρ_i² + (σ_j − σ_c1)/ρ_j² − Π_ij 1]·∇_iW_ij, over domain and dummies.
void Solver::momentum() {
  const int domain = int(p_.domain);
  const double sigma_c = scene_.loading.confining, h = kernel_.h(), c = wave_speed_;
  const double alpha = scene_.sph->viscosity_alpha, beta = scene_.sph->viscosity_beta;
  const int n = int(p_.x.cols());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k)
    excess_[k] = (in_plane(p_.stress[k]) - sigma_c * Eigen::Matrix2d::Identity()) / (p_.rho[k] * p_.rho[k]);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    const Eigen::Matrix2d& Ai = excess_[i];
    Eigen::Vector2d a = Eigen::Vector2d::Zero(), a_viscous = Eigen::Vector2d::Zero();
    double top = 0.0, bottom = 0.0;
    neighbours_.for_each_pair(i, [&](int j, double, const auto& g) {
      const Eigen::Vector2d xij = p_.x.col(i) - p_.x.col(j);
      const double approach = (p_.v.col(i) - p_.v.col(j)).dot(xij);
      // Monaghan: only between approaching particles, so it can only remove kinetic energy.
      double viscosity = 0.0;
      if (approach < 0.0) {
        const double mu = h * approach / (xij.squaredNorm() + 0.01 * h * h);
        viscosity = (-alpha * c * mu + beta * mu * mu) / (0.5 * (p_.rho[i] + p_.rho[j]));
      }
      Eigen::Vector2d f = -viscosity * g;
      f.noalias() += (Ai + excess_[j]) * g;
      f *= p_.mass[j];
      a += f;
      a_viscous -= p_.mass[j] * viscosity * g;
      if (p_.kind[j] == ParticleKind::top_platen) top += p_.mass[i] * f.y();
      if (p_.kind[j] == ParticleKind::bottom_platen) bottom += p_.mass[i] * f.y();
    });
    p_.a.col(i) = a;
    top_force_[i] = top;
    bottom_force_[i] = bottom;
    viscous_power_[i] = p_.mass[i] * p_.v.col(i).dot(a_viscous);
  }
}

// Symplectic Euler (docs/model.md §3): v, then x, then ρ; the dummies move with their platen.
void Solver::integrate() {
  const int n = int(p_.x.cols()), domain = int(p_.domain);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    p_.v.col(i) += dt_ * p_.a.col(i);
    p_.x.col(i) += dt_ * p_.v.col(i);
    p_.rho[i] += dt_ * p_.drho[i];
  }
  for (int i = domain; i < n; ++i) p_.x.col(i) += dt_ * p_.v.col(i);
  double top = 0.0, internal = 0.0, viscous = 0.0, plastic = 0.0, damage = 0.0, confinement = 0.0;
  const double height = specimen_.height;
  for (int i = 0; i < domain; ++i) {
    top += top_force_[i];
    internal += internal_power_[i];
    viscous += viscous_power_[i];
    plastic += plastic_dissipated_[i];
    damage += damage_dissipated_[i];
    confinement += confinement_plastic_[i];
    const Eigen::Vector2d x = p_.x.col(i);
    if (!p_.v.col(i).allFinite() || !x.allFinite() || !std::isfinite(p_.rho[i]))
      throw Instability(where(step_, i, x) + "non-finite velocity, position or density");
    // The domain: the specimen's width beyond each side, half its height beyond each platen.
    if (std::abs(x.x()) > specimen_.width || x.y() < -0.5 * height || x.y() > 1.5 * height)
      throw Instability(where(step_, i, x) + "left the domain");
  }
  external_work_ += top * platen_velocity_ * dt_;
  internal_work_ += internal;
  viscous_work_ -= viscous * dt_;
  plastic_dissipation_ += plastic;
  damage_dissipation_ += damage;
  confinement_plastic_work_ += confinement;
  axial_strain_ -= platen_velocity_ * dt_ / height;
  time_ += dt_;
  ++step_;
}

Measures Solver::measures() const {
  Measures m;
  const int domain = int(p_.domain);
  const double width = specimen_.width, sigma_c = scene_.loading.confining;
  double top = 0.0, bottom = 0.0, kinetic = 0.0, q = 0.0, elastic = 0.0;
  long crushed = 0;
  for (int i = 0; i < domain; ++i) {
    top += top_force_[i];
    bottom += bottom_force_[i];
    kinetic += 0.5 * p_.mass[i] * p_.v.col(i).squaredNorm();
    elastic += p_.mass[i] / p_.rho[i] * stored_energy(p_.state[i]);
    q += material::von_mises(p_.stress[i]);
    m.max_damage = std::max(m.max_damage, p_.state[i].damage);
    crushed += p_.state[i].damage >= 0.5;
  }
  m.crushed_fraction = domain ? double(crushed) / domain : 0.0;
  m.axial_strain = axial_strain_;
  m.axial_force = top + sigma_c * width;
  m.bottom_force = -bottom + sigma_c * width;
  m.axial_stress = m.axial_force / width;
  m.differential_stress = sigma_c - m.axial_stress;
  m.von_mises = domain ? q / domain : 0.0;
  m.kinetic_energy = kinetic;
  m.external_work = external_work_;
  m.internal_work = internal_work_;
  m.viscous_work = viscous_work_;
  m.elastic_energy = elastic;
  m.plastic_dissipation = plastic_dissipation_;
  m.damage_dissipation = damage_dissipation_;
  m.confinement_plastic_work = confinement_plastic_work_;
  m.quasi_static = external_work_ > 0.0 ? kinetic / external_work_ : 0.0;
  return m;
}

double Solver::stored_energy(const material::State& s) const {
  return material::stored_energy(parameters_, options_.degradation, s, scene_.loading.confining);
}

double Solver::gradient_checkerboard_factor() const {
  if (scene_.model.damage.model != scene::NonlocalModel::gradient) return 1.0;
  const double delta = scene_.sph->spacing;
  double smallest = 1.0;
  for (int i = 0; i < int(p_.domain); ++i) {
    double lambda = 0.0;  // Morris operator on (−1)^(i₁+i₂) at i: 2Σ_j V_j (1 − (−1)^…) x_ij·∇W_ij/|x_ij|²
    neighbours_.for_each_pair(i, [&](int j, double, const auto& g) {
      if (j >= p_.domain) return;
      const Eigen::Vector2d xij = p_.x.col(i) - p_.x.col(j);
      const long offset = std::lround(xij.x() / delta) + std::lround(xij.y() / delta);
      if (offset % 2 != 0) lambda += 4.0 * volume_[j] * xij.dot(g) / xij.squaredNorm();
    });
    smallest = std::min(smallest, 1.0 + gradient_length2_ * lambda);
  }
  return smallest;
}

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
  if (h5.read_attribute("/", "scene") != scene_.text)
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
  update_neighbours();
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
