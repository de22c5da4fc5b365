#include "crushband/scene/material_input.hpp"

#include "crushband/material/presets.hpp"

namespace crushband::scene {

namespace {

using material::Parameters;

material::Parameters read_parameters(TableReader t, std::string& preset_name) {
  Parameters p;
  bool have_preset = false;
  if (t.has("preset")) {
    std::string allowed;
    for (auto n : material::preset_names()) allowed += (allowed.empty() ? "\"" : ", \"") + std::string(n) + "\"";
    preset_name = t.string("preset");
    const auto found = material::preset(preset_name);
    if (!found) t.fail("preset", "\"" + preset_name + "\"", "must be one of " + allowed);
    p = *found;
    have_preset = true;
  }
  // Without a preset every constant must be given; with one, each key overrides it.
  auto read = [&](std::string_view key, double& value, const Range& range) {
    value = have_preset ? t.number(key, range, value) : t.number(key, range);
  };
  read("E", p.E, Range::positive());
  read("nu", p.nu, Range::open(-1.0, 0.5));
  read("rho0", p.rho0, Range::positive());
  read("M", p.M, Range::positive());
  read("void_ratio", p.void_ratio, Range::positive());
  read("pc0", p.pc0, Range::negative());
  read("theta", p.theta, Range::closed(0.0, 1.0));
  read("k", p.k, {1.0, INFINITY, false, true});
  read("a", p.a, Range::closed(0.0, 1.0));
  read("b", p.b, Range::non_negative());
  read("lambda", p.lambda, Range::positive());
  read("kappa_swelling", p.kappa_swelling, Range::positive());
  read("lambda_d", p.lambda_d, Range::positive());
  read("kappa0", p.kappa0, Range::positive());
  read("kbar", p.kbar, {0.0, 1.0, false, true});
  if (!(p.lambda > p.kappa_swelling))
    t.fail("lambda", std::to_string(p.lambda),
           "must exceed kappa_swelling = " + std::to_string(p.kappa_swelling) + " (ϑ = (1+e)/(λ−κ̃) > 0)");
  t.finish();
  return p;
}

}  // namespace

MaterialModel read_material_model(TableReader& root) {
  MaterialModel m;
  if (!root.has("material")) throw InputError(root.file().string() + ": missing table [material]");
  m.parameters = read_parameters(root.table("material"), m.preset);

  TableReader d = root.table("damage");
  m.damage.model = d.enumeration<NonlocalModel>("model", {{"integral", NonlocalModel::integral},
                                                           {"none", NonlocalModel::none},
                                                           {"local", NonlocalModel::local},
                                                           {"gradient", NonlocalModel::gradient}});
  m.damage.length = d.optional_number("l", Range::positive());
  m.damage.length_over_spacing = d.optional_number("l_over_delta", Range::positive());
  if (m.damage.length && m.damage.length_over_spacing)
    d.fail("l_over_delta", std::to_string(*m.damage.length_over_spacing), "give either l or l_over_delta, not both");
  m.damage.normalise = d.boolean("normalise", true);
  auto& o = m.options;
  o.damage = m.damage.model != NonlocalModel::none;
  using namespace material;
  o.driver = d.enumeration<DamageDriver>(
      "driver", {{"plastic", DamageDriver::plastic}, {"total", DamageDriver::total}, {"gated", DamageDriver::gated}});
  o.strain_reference = d.enumeration<StrainReference>(
      "strain_reference", {{"stress_free", StrainReference::stress_free}, {"initial", StrainReference::initial}});
  o.stress_form = d.enumeration<StressForm>(
      "stress_form", {{"secant", StressForm::secant}, {"incremental", StressForm::incremental}});
  o.degradation = d.enumeration<Degradation>(
      "degradation", {{"quadratic", Degradation::quadratic}, {"linear", Degradation::linear}});
  d.finish();

  TableReader pl = root.table("plasticity");
  o.plasticity = pl.choice("model", {"cam_clay", "none"}, "cam_clay") == "cam_clay";
  pl.finish();
  return m;
}

std::string_view to_string(NonlocalModel m) {
  switch (m) {
    case NonlocalModel::none: return "none";
    case NonlocalModel::local: return "local";
    case NonlocalModel::integral: return "integral";
    case NonlocalModel::gradient: return "gradient";
  }
  return "?";
}

}  // namespace crushband::scene
