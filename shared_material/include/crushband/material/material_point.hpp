#pragma once
// The one material-point update that every solver calls (docs/model.md §2, last item):
// (state_n, ε_n+1, ε̄_eq,n+1) → (state_n+1, σ, tangent).
#include "crushband/material/parameters.hpp"
#include "crushband/material/tensor.hpp"

namespace crushband::material {

struct State {
  Tensor2 strain = Tensor2::Zero();          // ε, from the pre-stressed initial state
  Tensor2 elastic_strain = Tensor2::Zero();  // εᵉ, starts at εᵉ0 = Cᵉ⁻¹:σ0
  Tensor2 plastic_strain = Tensor2::Zero();  // εᵖ
  Tensor2 stress = Tensor2::Zero();          // σ
  Tensor2 initial_elastic_strain = Tensor2::Zero();  // εᵉ0, for strain_reference = stress_free
  double kappa = 0.0;                        // history variable of Eq. 4
  double damage = 0.0;                       // d
  double pc = 0.0;                           // p_c
  double plastic_volumetric_strain = 0.0;    // ε_v^p
  double accumulated_plastic_strain = 0.0;   // Σ √(2/3)‖Δεᵖ‖
  bool plastic = false;                      // the last update was plastic
  bool damage_growing = false;               // the last update raised κ
};

// σ0 = σ_c·1, εᵉ0 = Cᵉ⁻¹:σ0, ε = 0, κ = κ0 (docs/model.md §0); pc0 may differ per point.
State initial_state(const Parameters& p, double confining, double pc0);
inline State initial_state(const Parameters& p, double confining) {
  return initial_state(p, confining, p.pc0);
}


// invalid_input: a non-finite strain or ε̄ (an unstable solver upstream); nothing is computed.
enum class UpdateStatus { ok, return_mapping_failed, invalid_input };

struct Update {
  State state;
  UpdateStatus status = UpdateStatus::ok;
  int iterations = 0;                          // return-mapping iterations
  Tangent tangent = Tangent::Zero();           // ∂σ/∂ε_n+1 at fixed ε̄ (consistent)
  Mandel dstress_dnonlocal = Mandel::Zero();   // ∂σ/∂ε̄_eq,n+1
};

// Damage first (from ε̄ of this step), then plasticity with moduli frozen at f(d_n+1).
// The tangents are filled only when with_tangent is set (implicit solvers, bifurcation).
Update update(const Parameters& p, const ModelOptions& o, const State& state_n,
              const Tensor2& strain_new, double nonlocal_equivalent_strain, bool with_tangent);

// The damage driver (docs/model.md §1), the one rule every solver calls: which strain feeds ε_eq
// (Eq. 2), and ε_eq with its derivatives, ∂/∂ε_n+1 at fixed ε̄ and ∂/∂ε̄ at fixed ε_n+1.
struct DrivingStrain {
  double value = 0.0;                // ε_eq
  Mandel dstrain = Mandel::Zero();   // ∂ε_eq/∂ε_n+1
  double dnonlocal = 0.0;            // ∂ε_eq/∂ε̄_eq,n+1
};

// The strain tensor that feeds ε_eq before this step's update: εᵖ_n for `plastic` (lagged by one
// step), ε_n+1 from the chosen reference (ε or ε + εᵉ0) otherwise.
Tensor2 damage_driving_strain(const ModelOptions& o, const State& state_n, const Tensor2& strain_new);
// The local ε_eq an explicit solver averages into ε̄_eq for this step.
double local_equivalent_strain(const Parameters& p, const ModelOptions& o, const State& state_n,
                               const Tensor2& strain_new);
// The same with its derivatives (∂/∂ε̄ is zero: the driver's strain is known before the update).
DrivingStrain equivalent_strain_before_update(const Parameters& p, const ModelOptions& o, const State& state_n,
                                              const Tensor2& strain_new);
// After the update u (computed with tangents): `plastic` reads εᵖ_n+1 of u (fully implicit, as an
// implicit solver needs: docs/model.md §5), differentiated analytically through u's consistent
// tangents; the other drivers as before the update.
DrivingStrain equivalent_strain_after_update(const Parameters& p, const ModelOptions& o, const State& state_n,
                                             const Update& u);

// The predictor of an explicit solver's implicit plastic driver (docs/model.md §3): εᵖ_n+1 of this
// step's update (Eqs. 15–20) with damage frozen at d_n (κ held at κ_n, moduli f(d_n)), exact where
// κ does not grow in the step; εᵖ_n where that trial update fails (the update proper reports it).
Tensor2 predicted_plastic_strain(const Parameters& p, const ModelOptions& o, const State& state_n,
                                 const Tensor2& strain_new);
// The local ε_eq (Eq. 2) of an explicit solver's implicit driver: `plastic` reads the predicted
// εᵖ_n+1 rather than εᵖ_n; the other drivers as local_equivalent_strain (they lag nothing).
double predicted_equivalent_strain(const Parameters& p, const ModelOptions& o, const State& state_n,
                                   const Tensor2& strain_new);

}  // namespace crushband::material
