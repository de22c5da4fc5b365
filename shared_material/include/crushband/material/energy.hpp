#pragma once
// The energy bookkeeping of a material update, per unit volume (docs/model.md §3 "Energy"): what
// every solver's energy balance W_ext = E_kin + Ψ + D_p + D_d (+ viscous) is made of.
#include "crushband/material/damage.hpp"
#include "crushband/material/material_point.hpp"

namespace crushband::material {

// εᵉ:Cᵉ:εᵉ with the intact moduli, K0 (tr εᵉ)² + 2μ0 ‖dev εᵉ‖²; Ψ = ½ f(d) times this.
double elastic_norm(const Parameters& p, const Tensor2& elastic_strain);

// Ψ(εᵉ, d) − Ψ(εᵉ0, 0) − σ_c tr(εᵉ − εᵉ0): the elastic energy stored beyond the confinement.
double stored_energy(const Parameters& p, Degradation form, const State& s, double confining);

// One update n → n+1. With σ = f(d)Cᵉ:εᵉ = ∂Ψ/∂εᵉ, Ψ = ½f Q, Q = εᵉ:Cᵉ:εᵉ, exactly
// ΔΨ = ½(f_n+1 − f_n)·½(Q_n + Q_n+1) + ½(σ_n + σ_n+1):Δεᵉ + ¼(f_n − f_n+1)Cᵉ:Δεᵉ:Δεᵉ. So the
// trapezoidal stress power ½(σ_n + σ_n+1):Δε splits into ΔΨ, the damage dissipation
// ¼(f_n − f_n+1)(Q_n + Q_n+1) (≥ 0: f never rises) and the plastic one, σ_n+1:Δεᵖ = Δφ p p_c ≥ 0
// on the yield surface; what is left is of second order in the step. With the confinement shift,
// (σ − σ_c1):Δε = Δ[Ψ − σ_c tr εᵉ] + D_d + D_p − σ_c tr Δεᵖ (the last term is `confinement`).
struct StepEnergy {
  double plastic = 0.0, damage = 0.0, confinement = 0.0;
};
StepEnergy step_energy(const Parameters& p, Degradation form, const State& n, const State& next, double confining);

// A dynamic run's distance from quasi-static, E_kin/W, W the work put in so far; 0 while W ≤ 0
// (docs/model.md §4). With W = W_ext + W_cp it stays a fraction where the confinement, not the
// platen, drives a collapse (Tuffeau −6 MPa: W_ext falls below 0 while E_kin is 130 J/m).
inline double kinetic_over_work(double kinetic, double work) { return work > 0.0 ? kinetic / work : 0.0; }

}  // namespace crushband::material
