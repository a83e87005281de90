#include "sim/effects/effects_scene.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "sim/contact/contact_scene.hpp"
#include "sim/core/key_rules.hpp"
#include "sim/effects/background_damping.hpp"
#include "sim/effects/beam_monitor.hpp"
#include "sim/effects/gravity.hpp"
#include "sim/effects/radius_growth.hpp"

namespace granbeam {

namespace {

std::unique_ptr<Effect> read_gravity(const ConfigTable& t, const EffectContext&) {
  return std::make_unique<Gravity>(t.vec3("acceleration", {0.0, 0.0, -9.81}));
}

std::unique_ptr<Effect> read_background_damping(const ConfigTable& t, const EffectContext&) {
  return std::make_unique<BackgroundDamping>(
      t.number("rate", rules::kDampingRate.lo, rules::kDampingRate.hi, rules::kDampingRate.unit));
}

std::unique_ptr<Effect> read_radius_growth(const ConfigTable& t, const EffectContext& c) {
  std::vector<double> dens;
  for (const Material& m : c.materials.materials()) dens.push_back(m.density);
  return std::make_unique<RadiusGrowth>(t.number("rate", 0.0, 1.0e6, "1/s"), dens);
}

// Measurements of the beam stages (docs/stages.md); adds no force.
std::unique_ptr<Effect> read_beam_monitor(const ConfigTable& b, const EffectContext& c) {
  BeamMonitorSettings bm;
  bm.length = b.number("length", 0.0, 0.0, 10.0, "m");
  bm.height = b.number("height", 0.0, 0.0, 10.0, "m");
  bm.depth = b.number("depth", 0.0, 0.0, 10.0, "m");
  bm.reference_z = b.number("reference_z", 0.0, -10.0, 10.0, "m");
  bm.pressure = b.number("pressure", 0.0, 0.0, 1.0e9, "Pa");
  bm.growth_rate = b.number("growth_rate", 0.0, 0.0, 1.0e6, "1/s");
  const auto count =
      static_cast<std::size_t>(b.integer("deflection_vertex_count", 0, 0, 100000000));
  const std::size_t vertices = c.state.membrane.size();
  if (count > 0)
    for (double v : b.numbers("deflection_vertices", count)) {
      if (!(v >= 0.0 && v < static_cast<double>(vertices)) || v != std::floor(v))
        b.fail("deflection_vertices",
               fmt::format("{} is not a membrane vertex index (an integer below {})", v, vertices));
      bm.deflection_vertices.push_back(static_cast<std::uint32_t>(v));
    }
  const int m = material_index(c.materials, b, "material");
  bm.grain_rho_factor = c.materials.pair(m, m).hertz_factor;
  return std::make_unique<BeamMonitor>(std::move(bm));
}

constexpr EffectReader kReaders[] = {
    {"gravity", read_gravity},
    {"background_damping", read_background_damping},
    {"radius_growth", read_radius_growth},
    {"beam_monitor", read_beam_monitor},
};

}  // namespace

std::span<const EffectReader> effect_readers() {
  return kReaders;
}

void add_listed_effects(const ConfigTable& effects, const EffectContext& context, EffectList& out) {
  for (const EffectReader& r : effect_readers())
    if (auto t = effects.table(r.table)) out.push_back(r.read(*t, context));
}

}  // namespace granbeam
