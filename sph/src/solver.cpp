#include "crushband/sph/solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>

#include "crushband/material/damage.hpp"
#include "crushband/material/energy.hpp"
#include "crushband/scene/input.hpp"
#include "crushband/sph/artificial_stress.hpp"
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

// The pair terms of the step (docs/model.md §3), for x_ij = x_i − x_j, v_ij = v_i − v_j, g = ∇_iW_ij.

// Eq. 28, one pair of L_i = Σ_j V_j (v_j − v_i) ⊗ ∇_iW_ij, added to L (with x for v: the moment
// Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij of the kernel correction). Accumulated in place, as Eigen's outer
// product update, so the sum keeps its rounding.
inline void add_velocity_gradient_term(Eigen::Matrix2d& L, double Vj, const Eigen::Vector2d& vij,
                                       const Eigen::Vector2d& g) {
  L.noalias() -= (Vj * vij) * g.transpose();
}

// Eq. 29 with the sign of docs/model.md §3, one pair of ρ̇_i = Σ_j m_j v_ij·∇_iW_ij.
inline double continuity_term(double mj, const Eigen::Vector2d& vij, const Eigen::Vector2d& g) {
  return mj * vij.dot(g);
}

// (σ − σ_c·1)/ρ², in-plane: a particle's part of the confined stress pair (Eq. 30 with Eq. 41).
inline Eigen::Matrix2d confined_stress_over_rho2(const Tensor2& stress, double sigma_c, double rho) {
  return (in_plane(stress) - sigma_c * Eigen::Matrix2d::Identity()) / (rho * rho);
}

// Adami, Hu & Adams (2012), Eq. 23: the dummy velocity 2u_w − ṽ mirrors the specimen's Shepard
// velocity ṽ at the dummy about its platen's u_w, so that the velocity interpolated across the face
// is u_w. For a frictionless dummy u_w,x = ṽ_x, so only the normal component is mirrored.
inline Eigen::Vector2d mirrored_velocity(const Eigen::Vector2d& platen, const Eigen::Vector2d& shepard) {
  return 2.0 * platen - shepard;
}

struct Viscosity {
  double alpha, beta, c, h;  // α_π, β_π, the wave speed c_s, the smoothing length h
};

// Monaghan's Π_ij = (−α_π c_s μ + β_π μ²)/ρ̄_ij, μ = h v_ij·x_ij/(|x_ij|² + 0.01h²), only between
// approaching particles (v_ij·x_ij < 0), so it can only remove kinetic energy. Without a branch
// (half the pairs approach, unpredictably): a receding pair has μ = 0, so Π_ij = 0.
inline double artificial_viscosity(const Viscosity& m, const Eigen::Vector2d& vij, const Eigen::Vector2d& xij,
                                   double rho_i, double rho_j) {
  const double approach = std::min(vij.dot(xij), 0.0);
  const double mu = m.h * approach / (xij.squaredNorm() + 0.01 * m.h * m.h);
  return (-m.alpha * m.c * mu + m.beta * mu * mu) / (0.5 * (rho_i + rho_j));
}

// Eq. 30 with Eq. 41, one pair of a_i: m_j [(σ_i − σ_c1)/ρ_i² + (σ_j − σ_c1)/ρ_j² − Π_ij·1]·∇_iW_ij,
// with A = (σ − σ_c1)/ρ².
inline Eigen::Vector2d pair_acceleration(double mj, const Eigen::Matrix2d& Ai, const Eigen::Matrix2d& Aj,
                                         double pi_ij, const Eigen::Vector2d& g) {
  Eigen::Vector2d f = -pi_ij * g;
  f.noalias() += (Ai + Aj) * g;
  return f * mj;
}

}  // namespace

Solver::Solver(const scene::Scene& s)
    : Solver(s, generate_particles(s.geometry, sph_settings(s).spacing, sph_settings(s).boundary_layers)) {}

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
  p_.dummy_velocity = Positions<2>::Zero(2, n - domain);
  p_.velocity_gradient.assign(std::size_t(domain), Eigen::Matrix2d::Zero());
  p_.equivalent_strain.assign(std::size_t(domain), 0.0);
  p_.nonlocal_strain.assign(std::size_t(domain), 0.0);
  p_.state.reserve(std::size_t(domain));
  for (const double pc0 : scene::preconsolidation_field(s, std::size_t(domain)))
    p_.state.push_back(material::initial_state(parameters_, sigma_c, pc0));
  wave_speed_ = std::sqrt(parameters_.E / rho);
  dt_ = sph.courant * kernel_.h() / wave_speed_;
  implicit_driver_ = options_.damage && options_.driver == material::DamageDriver::plastic &&
                     sph.plastic_driver == scene::PlasticDriver::implicit;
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
  if (s.geometry.plate) {
    for (int i = 0; i < domain; ++i)
      p_.v(1, i) = first_bending_mode_velocity(p_.x(0, i), s.geometry.plate->length, s.loading.tip_speed);
  }
  if (sph.artificial_stress > 0.0) artificial_stress_.assign(std::size_t(n), Eigen::Matrix2d::Zero());
  cache_kernel();
}

bool Solver::finished() const {
  if (scene_.geometry.plate) return time_ >= scene_.loading.end_time * (1.0 - 1e-12);
  return axial_strain_ >= scene_.loading.final_strain * (1.0 - 1e-12);
}

long Solver::steps_to_finish() const {
  if (scene_.geometry.plate) return std::max(0L, long(std::ceil((scene_.loading.end_time - time_) / dt_ - 1e-9)));
  if (platen_velocity_ == 0.0) return 0;
  const double remaining = (scene_.loading.final_strain - axial_strain_) * specimen_.height;
  return std::max(0L, long(std::ceil(remaining / (-platen_velocity_ * dt_))));
}

// The timers' names, in the order of Solver::Phase.
constexpr std::array<const char*, 13> phase_names = {
    "neighbour list",   "kernel cache",     "dummy particles", "velocity gradient", "strain increment",
    "plastic predictor", "nonlocal average", "material update", "momentum",          "integration",
    "platens",          "stability check",  "energies and clock"};

template <class Work>
void Solver::timed(Phase phase, Work work) {
  std::invoke(work, *this);
  const auto now = std::chrono::steady_clock::now();
  phase_seconds_[std::size_t(phase)] += std::chrono::duration<double>(now - phase_end_).count();
  phase_end_ = now;
}

// One step of docs/model.md §3, phase by phase. Each phase is timed from the end of the previous
// one, so the timers tile the step.
void Solver::step() {
  phase_end_ = std::chrono::steady_clock::now();
  timed(Phase::neighbour_list, &Solver::update_neighbour_list);
  timed(Phase::kernel_cache, &Solver::cache_kernel);
  timed(Phase::dummy_particles, &Solver::extrapolate_to_dummies);
  timed(Phase::velocity_gradient, &Solver::velocity_gradient_and_continuity);
  timed(Phase::strain_increment, &Solver::increment_strain);
  timed(Phase::plastic_predictor, &Solver::predict_equivalent_strain);
  timed(Phase::nonlocal_average, &Solver::nonlocal_average);
  timed(Phase::material_update, &Solver::update_material);
  timed(Phase::momentum, &Solver::momentum);
  timed(Phase::integration, &Solver::integrate);
  timed(Phase::platens, &Solver::move_platens);
  timed(Phase::stability_check, &Solver::check_stability);
  timed(Phase::energies_and_clock, &Solver::add_up_energies_and_advance);
}

std::vector<PhaseTime> Solver::phase_times() const {
  static_assert(phase_names.size() == std::size_t(Phase::count));
  std::vector<PhaseTime> times;
  for (std::size_t k = 0; k < phase_seconds_.size(); ++k) times.push_back({phase_names[k], phase_seconds_[k]});
  return times;
}

// Rebuilt only when a particle has moved more than half the skin since the last build.
void Solver::update_neighbour_list() {
  if (neighbours_.max_displacement(p_.x) > 0.5 * skin_) neighbours_.build(p_.x, kernel_.support() + skin_);
}

// W_ij and ∇_iW_ij of every pair, and the volumes V_i = m_i/ρ_i, shared by the phases of the step.
void Solver::cache_kernel() {
  neighbours_.evaluate_kernel(p_.x, kernel_);
  for (std::size_t i = 0; i < volume_.size(); ++i) volume_[i] = p_.mass[i] / p_.rho[i];
}

// Dummy stress: Shepard average of the domain neighbours (Yang et al. 2020), σ_c·1 without any.
// Bonded dummies move with their platen; frictionless ones also take the domain's lateral velocity.
// L and Π_ij see that velocity, or with sph.dummy_velocity = "mirrored" its mirror image of the
// domain's Shepard velocity (the platen's velocity again for a dummy without domain neighbours).
void Solver::extrapolate_to_dummies() {
  const int n = int(p_.x.cols()), domain = int(p_.domain);
  const bool frictionless = scene_.loading.contact == scene::PlatenContact::frictionless;
  const bool mirrored = scene_.sph->dummy_velocity == scene::DummyVelocity::mirrored;
  const Tensor2 confinement = scene_.loading.confining * Tensor2::Identity();
#pragma omp parallel for schedule(static)
  for (int i = domain; i < n; ++i) {
    double weight = 0.0, vx = 0.0, vy = 0.0;
    Tensor2 stress = Tensor2::Zero();
    neighbours_.for_each_pair(i, [&](int j, double wij, const auto&) {
      if (j >= domain) return;
      const double w = wij * volume_[j];  // the Shepard weight W_ij V_j
      weight += w;
      stress += w * p_.stress[j];
      vx += w * p_.v(0, j);
      vy += w * p_.v(1, j);
    });
    p_.stress[i] = weight > 0.0 ? Tensor2(stress / weight) : confinement;
    p_.v(0, i) = frictionless && weight > 0.0 ? vx / weight : 0.0;
    p_.v(1, i) = p_.kind[i] == ParticleKind::top_platen ? platen_velocity_ : 0.0;
    p_.dummy_velocity.col(i - domain) = mirrored && weight > 0.0
                                            ? mirrored_velocity(p_.v.col(i), Eigen::Vector2d(vx, vy) / weight)
                                            : Eigen::Vector2d(p_.v.col(i));
  }
}

// L_i (Eq. 28), optionally times the inverse of Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij, and ρ̇_i (Eq. 29),
// in one pass over the pairs. ρ̇ sees the dummies' own velocity, as Adami et al.'s continuity sees
// the wall's.
void Solver::velocity_gradient_and_continuity() {
  const int domain = int(p_.domain);
  const bool correct = scene_.sph->kernel_correction;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    Eigen::Matrix2d L = Eigen::Matrix2d::Zero(), moment = Eigen::Matrix2d::Zero();
    double drho = 0.0;
    neighbours_.for_each_pair(i, [&](int j, double, const auto& g) {
      const Eigen::Vector2d vij = p_.v.col(i) - p_.v.col(j);
      add_velocity_gradient_term(L, volume_[j], p_.v.col(i) - seen_velocity(j), g);
      if (correct) add_velocity_gradient_term(moment, volume_[j], p_.x.col(i) - p_.x.col(j), g);
      drho += continuity_term(p_.mass[j], vij, g);
    });
    p_.velocity_gradient[i] = correct ? Eigen::Matrix2d(L * moment.inverse()) : L;
    p_.drho[i] = drho;
  }
}

// The stored strains and the stress rotated objectively, the strain of the step's end sym(L)Δt
// beyond them, and with damage the local ε_eq it gives (one pass: the loop is memory-bound), unless
// the implicit plastic driver predicts it.
void Solver::increment_strain() {
  const int domain = int(p_.domain);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    const Eigen::Matrix2d& L = p_.velocity_gradient[i];
    const Tensor2 rotation = step_rotation(L, dt_);
    material::State& s = p_.state[i];
    for (Tensor2* t : {&s.strain, &s.elastic_strain, &s.plastic_strain, &s.stress}) rotate(*t, rotation);
    strain_new_[i] = s.strain + embed(0.5 * (L + L.transpose()) * dt_);
    if (options_.damage && !implicit_driver_)
      p_.equivalent_strain[i] = material::local_equivalent_strain(parameters_, options_, s, strain_new_[i]);
  }
}

// The implicit plastic driver (sph.plastic_driver): local ε_eq of εᵖ_n+1 from a trial update at
// frozen d_n, so that damage follows the plasticity of this step (docs/model.md §3).
void Solver::predict_equivalent_strain() {
  if (!implicit_driver_) return;
  const int domain = int(p_.domain);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i)
    p_.equivalent_strain[i] = material::predicted_equivalent_strain(parameters_, options_, p_.state[i], strain_new_[i]);
}

// ε̄_eq by Eq. 31 (integral, normalised or raw), Eq. 33 (gradient, l²·Morris Laplacian), or
// local; only with damage (without, ε̄_eq stays 0).
void Solver::nonlocal_average() {
  if (!options_.damage) return;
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

// docs/model.md §2 at every specimen particle, with the step's stress power and dissipations.
void Solver::update_material() {
  const int domain = int(p_.domain);
  const double sigma_c = scene_.loading.confining;
  const Tensor2 confinement = sigma_c * Tensor2::Identity();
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

// a_i = Σ_j (stress pair − viscosity) over domain and dummies (docs/model.md §3), the platens'
// forces on the specimen and the power of the viscosity.
void Solver::momentum() {
  const int domain = int(p_.domain), n = int(p_.x.cols());
  const double sigma_c = scene_.loading.confining;
  const Viscosity viscosity{scene_.sph->viscosity_alpha, scene_.sph->viscosity_beta, wave_speed_, kernel_.h()};
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k) excess_[k] = confined_stress_over_rho2(p_.stress[k], sigma_c, p_.rho[k]);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    Eigen::Vector2d a = Eigen::Vector2d::Zero(), a_viscous = Eigen::Vector2d::Zero();
    double top = 0.0, bottom = 0.0;
    neighbours_.for_each_pair(i, [&](int j, double, const auto& g) {
      const double pi_ij = artificial_viscosity(viscosity, p_.v.col(i) - seen_velocity(j),
                                                p_.x.col(i) - p_.x.col(j), p_.rho[i], p_.rho[j]);
      const Eigen::Vector2d f = pair_acceleration(p_.mass[j], excess_[i], excess_[j], pi_ij, g);
      a += f;
      a_viscous -= p_.mass[j] * pi_ij * g;
      if (p_.kind[j] == ParticleKind::top_platen) top += p_.mass[i] * f.y();
      if (p_.kind[j] == ParticleKind::bottom_platen) bottom += p_.mass[i] * f.y();
    });
    p_.a.col(i) = a;
    top_force_[i] = top;
    bottom_force_[i] = bottom;
    viscous_power_[i] = p_.mass[i] * p_.v.col(i).dot(a_viscous);
  }
  if (scene_.sph->artificial_stress > 0.0) add_artificial_stress();
}

// The artificial stress pairs added to a_i and to the platens' forces, in a pass of their own so
// that momentum() costs nothing more without them (sph.artificial_stress = 0, the default).
void Solver::add_artificial_stress() {
  const int domain = int(p_.domain), n = int(p_.x.cols());
  const double epsilon = scene_.sph->artificial_stress, w_spacing = kernel_.value(specimen_.spacing);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k) artificial_stress_[k] = artificial_stress(excess_[k], epsilon);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    Eigen::Vector2d a = Eigen::Vector2d::Zero();
    neighbours_.for_each_pair(i, [&](int j, double wij, const auto& g) {
      const Eigen::Vector2d f =
          artificial_stress_pair(p_.mass[j], artificial_stress_[i], artificial_stress_[j], wij / w_spacing, g);
      a += f;
      if (p_.kind[j] == ParticleKind::top_platen) top_force_[i] += p_.mass[i] * f.y();
      if (p_.kind[j] == ParticleKind::bottom_platen) bottom_force_[i] += p_.mass[i] * f.y();
    });
    p_.a.col(i) += a;
  }
}

// Symplectic Euler (docs/model.md §3): v, then x, then ρ, of the specimen.
void Solver::integrate() {
  const int domain = int(p_.domain);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    p_.v.col(i) += dt_ * p_.a.col(i);
    p_.x.col(i) += dt_ * p_.v.col(i);
    p_.rho[i] += dt_ * p_.drho[i];
  }
}

// The dummies move with their platen's velocity (set by extrapolate_to_dummies).
void Solver::move_platens() {
  for (int i = int(p_.domain); i < int(p_.x.cols()); ++i) p_.x.col(i) += dt_ * p_.v.col(i);
}

// The first specimen particle with a non-finite velocity, position or density, or outside the
// specimen's region (a specimen's width beyond each side and half its height beyond each platen; the
// plate's length all round), stops the run.
void Solver::check_stability() const {
  for (int i = 0; i < int(p_.domain); ++i) {
    const Eigen::Vector2d x = p_.x.col(i);
    if (!p_.v.col(i).allFinite() || !x.allFinite() || !std::isfinite(p_.rho[i]))
      throw Instability(where(step_, i, x) + "non-finite velocity, position or density");
    if (!specimen_.region.contains(x))
      throw Instability(where(step_, i, x) + "left the domain");
  }
}

// The step's works and dissipations summed in particle order (deterministic with threads), then
// the platen's strain, the time and the step count advance.
void Solver::add_up_energies_and_advance() {
  double top = 0.0, internal = 0.0, viscous = 0.0, plastic = 0.0, damage = 0.0, confinement = 0.0;
  for (int i = 0; i < int(p_.domain); ++i) {
    top += top_force_[i];
    internal += internal_power_[i];
    viscous += viscous_power_[i];
    plastic += plastic_dissipated_[i];
    damage += damage_dissipated_[i];
    confinement += confinement_plastic_[i];
  }
  external_work_ += top * platen_velocity_ * dt_;
  internal_work_ += internal;
  viscous_work_ -= viscous * dt_;
  plastic_dissipation_ += plastic;
  damage_dissipation_ += damage;
  confinement_plastic_work_ += confinement;
  axial_strain_ -= platen_velocity_ * dt_ / specimen_.height;
  time_ += dt_;
  ++step_;
}

double Solver::crushed_fraction() const {
  long crushed = 0;
  for (long i = 0; i < long(p_.domain); ++i) crushed += p_.state[i].damage >= 0.5;
  return p_.domain ? double(crushed) / double(p_.domain) : 0.0;
}

Measures Solver::measures() const {
  Measures m;
  const int domain = int(p_.domain);
  const double width = specimen_.width, sigma_c = scene_.loading.confining;
  double top = 0.0, bottom = 0.0, kinetic = 0.0, q = 0.0, elastic = 0.0;
  for (int i = 0; i < domain; ++i) {
    top += top_force_[i];
    bottom += bottom_force_[i];
    kinetic += 0.5 * p_.mass[i] * p_.v.col(i).squaredNorm();
    elastic += p_.mass[i] / p_.rho[i] * stored_energy(p_.state[i]);
    q += material::von_mises(p_.stress[i]);
    m.max_damage = std::max(m.max_damage, p_.state[i].damage);
  }
  m.crushed_fraction = crushed_fraction();
  for (const int i : specimen_.tip) m.tip_deflection += p_.x(1, i) / double(specimen_.tip.size());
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
  m.quasi_static = material::kinetic_over_work(kinetic, external_work_);
  m.ekin_over_work = material::kinetic_over_work(kinetic, external_work_ + confinement_plastic_work_);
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

}  // namespace crushband::sph
