#include "sim/contact/contact_scene.hpp"

#include <vector>

#include <fmt/format.h>

#include "sim/contact/contact_laws.hpp"
#include "sim/core/error.hpp"
#include "sim/core/key_rules.hpp"

namespace granbeam {

namespace {

Material read_material(const ConfigTable& t, const std::string& name) {
  Material m;
  m.name = name;
  // Defaults are the paper's grain (docs/physics.md, "Particles"); see Material.
  m.density = t.number("density", m.density, rules::kDensity);
  m.youngs_modulus = t.number("youngs_modulus", m.youngs_modulus, rules::kYoungsModulus);
  m.poisson_ratio = t.number("poisson_ratio", m.poisson_ratio, rules::kPoissonRatio);
  m.dissipation_A = t.number("dissipation_A", m.dissipation_A, rules::kDissipationA);
  m.friction = t.number("friction", m.friction, rules::kFriction);
  m.tangential_damping =
      t.number("tangential_damping", m.tangential_damping, rules::kTangentialDamping);
  return m;
}

}  // namespace

MaterialTable read_materials(const ConfigTable& root, const std::string& source) {
  std::vector<Material> materials;
  if (auto mt = root.table("materials"))
    for (const std::string& name : mt->keys())
      materials.push_back(read_material(*mt->table(name), name));
  if (materials.empty()) throw InputError(fmt::format("{}: no [materials.NAME] defined", source));

  auto contacts = root.table("effects") ? root.table("effects")->table("contacts") : std::nullopt;
  const double kt_prefactor = contacts ? contacts->number("tangential_stiffness_factor", 2.0,
                                                          rules::kTangentialStiffnessFactor)
                                       : 2.0;
  std::vector<InteractionOverride> overrides;
  const MaterialTable names(materials, kt_prefactor);
  for (const ConfigTable& it : root.table_array("interactions")) {
    const auto pair = it.strings("materials");
    if (pair.size() != 2) it.fail("materials", "expected two material names");
    InteractionOverride o;
    o.a = names.index_of(pair[0]);
    o.b = names.index_of(pair[1]);
    if (o.a < 0 || o.b < 0) it.fail("materials", "unknown material name");
    o.friction = it.number("friction", -1.0, rules::kFriction);
    o.dissipation_A = it.number("dissipation_A", -1.0, rules::kDissipationA);
    o.tangential_damping = it.number("tangential_damping", -1.0, rules::kTangentialDamping);
    overrides.push_back(o);
  }
  return MaterialTable(materials, kt_prefactor, overrides);
}

int material_index(const MaterialTable& table, const ConfigTable& t, const std::string& key) {
  const std::string name = t.string(key);
  const int i = table.index_of(name);
  if (i < 0) t.fail(key, fmt::format("unknown material '{}' (define [materials.{}])", name, name));
  return i;
}

ContactSettings read_contact_settings(const ConfigTable& contacts, const ConfigTable& effects,
                                      const MaterialTable& mats, ContactTimeStepPolicy policy) {
  ContactSettings s;
  using Default = std::tuple_element_t<0, NormalLaws>;
  s.normal = contacts.string("normal", Default::kName);
  if (!has_law<NormalLaws>(s.normal)) {
    contacts.problem("normal", fmt::format("unknown normal law '{}' (available: {})", s.normal,
                                           law_names<NormalLaws>()));
    s.normal = Default::kName;  // reading goes on; the problem stops the scene at its end
  }
  s.tangential = contacts.string("tangential", KruggelEmdenTangential::kName);
  policy.reference_speed = contacts.number("reference_speed", 1.0, 1.0e-6, 1.0e3, "m/s");
  const std::string kernel = contacts.string("kernel", "vectorized");
  if (kernel != "vectorized" && kernel != "scalar")
    contacts.problem("kernel", "expected \"vectorized\" or \"scalar\" (the reference path)");
  policy.kernel = kernel == "scalar" ? ContactKernel::Scalar : ContactKernel::Vectorized;
  policy.radii_fixed = !effects.has("radius_growth");
  s.between_particles = contacts.boolean("between_particles", true);
  s.policy = policy;
  if (!has_law<TangentialLaws>(s.tangential))
    contacts.fail("tangential", fmt::format("unknown tangential law '{}' (available: {})",
                                            s.tangential, law_names<TangentialLaws>()));
  // Every tangential law is Coulomb-limited: mu = 0 for every pair means no tangential force at
  // all, so the frictionless loop runs and no spring history is allocated (docs/physics.md,
  // "Tangential force").
  bool any_friction = false;
  for (int a = 0; a < mats.size(); ++a)
    for (int b = 0; b < mats.size(); ++b) any_friction |= mats.pair(a, b).friction > 0.0;
  if (!any_friction) s.tangential = NoTangential::kName;
  return s;
}

}  // namespace granbeam
