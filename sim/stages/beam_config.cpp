#include "sim/stages/beam_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "sim/core/config.hpp"
#include "sim/core/error.hpp"
#include "sim/core/key_rules.hpp"
#include "sim/membrane/membrane_scene.hpp"

namespace granbeam {

namespace {

// Mean of r^3 for r uniform in [a, b].
double mean_cube(double a, double b) {
  if (b - a < 1e-15) return a * a * a;
  return (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
}

// [grains]: count or mean radius, the size distribution, phi_init, the material and friction.
void read_grains(const ConfigTable& g, BeamConfig& b) {
  b.count = g.integer("count", 0, 0, 100000000);
  b.mean_radius = g.number("mean_radius", b.mean_radius, rules::kGrainRadius);
  b.radius_min = g.number("radius_min", b.radius_min, rules::kGrainRadius);
  b.radius_max = g.number("radius_max", b.radius_max, rules::kGrainRadius);
  if (b.radius_max < b.radius_min)
    g.problem("radius_max",
              fmt::format("{} m is below grains.radius_min = {} m", b.radius_max, b.radius_min),
              {"grains.radius_min"});
  // Random close packing (~0.64) bounds what a frictionless growth can reach.
  b.phi_init = g.number("phi_init", b.phi_init, 0.01, 0.64, "-");
  b.youngs_modulus = g.number("youngs_modulus", b.youngs_modulus, rules::kYoungsModulus);
  b.poisson_ratio = g.number("poisson_ratio", b.poisson_ratio, rules::kPoissonRatio);
  b.dissipation_A = g.number("dissipation_A", b.dissipation_A, rules::kDissipationA);
  b.density = g.number("density", b.density, rules::kDensity);
  b.mu_init = g.number("mu_init", b.mu_init, rules::kFriction);
  b.mu_p = g.number("mu_p", b.mu_p, rules::kFriction);
  b.tangential_damping =
      g.number("tangential_damping", b.tangential_damping, rules::kTangentialDamping);
  b.tangential_stiffness_factor =
      g.number("tangential_stiffness_factor", b.tangential_stiffness_factor,
               rules::kTangentialStiffnessFactor);
}

// [membrane]: its material, damping, friction and mesh.
void read_membrane_keys(const ConfigTable& m, BeamConfig& b) {
  b.membrane_youngs_modulus =
      m.number("youngs_modulus", b.membrane_youngs_modulus, rules::kYoungsModulus);
  b.membrane_thickness = m.number("thickness", b.membrane_thickness, rules::kMembraneThickness);
  b.membrane_poisson_ratio =
      m.number("poisson_ratio", b.membrane_poisson_ratio, rules::kPoissonRatio);
  b.membrane_density = m.number("density", b.membrane_density, rules::kDensity);
  b.membrane_damping = m.number("damping", b.membrane_damping, rules::kMembraneDamping);
  b.membrane_friction = m.number("friction", b.membrane_friction, rules::kFriction);
  // 0 (the default) asks for the final mean grain radius; any other value is the scene's
  // membrane.edge_length itself and gets the scene's rule (and its message).
  constexpr double kAny = std::numeric_limits<double>::max();
  b.edge_length = m.number("edge_length", 0.0, -kAny, kAny, "m");
  if (b.edge_length != 0.0)
    b.edge_length = m.number("edge_length", 0.0, rules::kMembraneEdgeLength);
  b.vertex_radius = m.number("vertex_radius", b.vertex_radius, rules::kVertexRadius);
}

// [tools], [prepare] and [jam], each optional.
void read_tools_prepare_jam(const ConfigTable& root, BeamConfig& b) {
  if (auto t = root.table("tools")) {
    b.tool_youngs_modulus =
        t->number("youngs_modulus", b.tool_youngs_modulus, rules::kYoungsModulus);
    b.tool_poisson_ratio = t->number("poisson_ratio", b.tool_poisson_ratio, rules::kPoissonRatio);
  }

  if (auto p = root.table("prepare")) {
    b.growth_factor = p->number("growth_factor", b.growth_factor, 1.0e-7, 1.0e-2, "-");
    b.prepare_damping_rate = p->number("damping_rate", 0.0, rules::kDampingRate);
    b.prepare_speed = p->number("quasi_static_speed", b.prepare_speed, 1.0e-9, 10.0, "m/s");
    b.prepare_max_relax_time =
        p->number("max_relax_time", b.prepare_max_relax_time, 0.0, 1.0e3, "s");
    b.prepare_inflation = p->number("inflation_pressure", b.prepare_inflation, 0.0, 1.0e6, "Pa");
  }
  if (auto j = root.table("jam")) {
    b.dp_target = j->number("dp_target", b.dp_target, 1.0, 1.0e8, "Pa");
    b.ramp_time = j->number("ramp_time", b.ramp_time, rules::kRampTime);
    b.mold_contact_pressure = j->number("mold_contact_pressure", 0.0, 0.0, 1.0e8, "Pa");
    b.mold_servo_time = j->number("mold_servo_time", 0.0, 0.0, 1.0e3, "s");
    b.jam_damping_rate = j->number("damping_rate", 0.0, rules::kDampingRate);
    b.jam_speed = j->number("quasi_static_speed", b.jam_speed, 1.0e-9, 10.0, "m/s");
    b.jam_force_balance = j->number("force_balance", b.jam_force_balance, 1.0e-9, 1.0, "-");
    b.jam_max_hold_time = j->number("max_hold_time", b.jam_max_hold_time, 0.0, 1.0e3, "s");
  }
}

// [bend] (optional): the rods, the loading, outputs, the cyclic protocol, the relaxation on the
// supports; and the checks that the rods and bands fit the beam.
void read_bend(const ConfigTable& root, BeamConfig& b) {
  if (auto bt = root.table("bend")) {
    b.rod_radius = bt->number("rod_radius", b.rod_radius, rules::kCylinderRadius);
    b.rod_speed = bt->number("rod_speed", b.rod_speed, 1.0e-9, 10.0, "m/s");
    b.speed_up = bt->number("speed_up", b.speed_up, 1.0, 1.0e6, "-");
    b.loading_ramp_time = bt->number("loading_ramp_time", b.loading_ramp_time, rules::kRampTime);
    const auto pos = bt->has("rod_positions")
                         ? bt->numbers("rod_positions", 2)
                         : std::vector<double>{b.rod_position_1, b.rod_position_2};
    b.rod_position_1 = pos[0];
    b.rod_position_2 = pos[1];
    b.support_band = bt->number("support_band", 0.0, 0.0, 10.0, "m");
    b.deflection_band = bt->number("deflection_band", 0.0, 0.0, 10.0, "m");
    b.epsilon_max = bt->number("epsilon_max", b.epsilon_max, 1.0e-6, 0.5, "-");
    b.output_strain = bt->number("output_strain", b.output_strain, 1.0e-7, 0.1, "-");
    b.snapshot_strain = bt->number("snapshot_strain", b.snapshot_strain, 1.0e-7, 0.5, "-");
    const double ratio = b.snapshot_strain / b.output_strain;
    if (std::abs(ratio - std::round(ratio)) > 1.0e-9 * ratio || std::round(ratio) < 1.0)
      bt->problem("snapshot_strain",
                  fmt::format("{} is not a positive multiple of bend.output_strain = {}",
                              b.snapshot_strain, b.output_strain),
                  {"bend.output_strain"});
    b.cyclic = bt->boolean("cyclic", b.cyclic);
    b.cyclic_epsilon = bt->number("cyclic_epsilon", b.cyclic_epsilon, 1.0e-7, 0.5, "-");
    if (bt->has("reversal_time"))
      b.reversal_time = bt->number("reversal_time", 0.0, 0.0, 1.0e3, "s");
    b.cyclic_reload_force = bt->number("cyclic_reload_force", b.cyclic_reload_force, 0.0, 0.9, "-");
    b.bend_damping_rate = bt->number("damping_rate", 0.0, rules::kDampingRate);
    b.inertial_number_warning =
        bt->number("inertial_number_warning", b.inertial_number_warning, 1.0e-9, 1.0, "-");
    b.bend_relax_speed = bt->number("relax_speed", 0.0, 0.0, 10.0, "m/s");
    b.bend_relax_force_balance = bt->number("relax_force_balance", 0.0, 0.0, 1.0, "-");
    b.bend_max_relax_time = bt->number("max_relax_time", b.bend_max_relax_time, 1.0e-6, 1.0e3, "s");
    if (b.cyclic && b.cyclic_epsilon >= b.epsilon_max)
      bt->problem(
          "cyclic_epsilon",
          fmt::format("{} is not below bend.epsilon_max = {}", b.cyclic_epsilon, b.epsilon_max),
          {"bend.epsilon_max", "bend.cyclic"});
    const double sb = b.support_width(), db = b.deflection_width();
    if (!(b.rod_position_1 > 0.0 && b.rod_position_1 < b.rod_position_2 && b.rod_position_2 < 1.0))
      bt->problem("rod_positions",
                  fmt::format("[{}, {}] must satisfy 0 < x1 < x2 < 1 (fractions of "
                              "beam.length): the rods must lie on the beam",
                              b.rod_position_1, b.rod_position_2));
    else if (b.rod_position_1 * b.length <= sb + b.rod_radius ||
             (1.0 - b.rod_position_2) * b.length <= sb + b.rod_radius)
      bt->problem("rod_positions", "a rod overlaps a support band (support_band + rod_radius)",
                  {"beam.length", "bend.rod_radius", "bend.support_band"});
    if (sb >= b.length / 4.0)
      bt->problem("support_band", fmt::format("{} m is not below L/4", sb), {"beam.length"});
    if (db >= (b.rod_position_2 - b.rod_position_1) * b.length)
      bt->problem("deflection_band",
                  fmt::format("{} m is wider than the span between the rods", db),
                  {"beam.length", "bend.rod_positions"});
  }
  if (b.rod_radius > b.length / 6.0) {  // also the default rod on a short beam
    const auto bt = root.table("bend");
    (bt ? *bt : root)
        .problem(bt ? "rod_radius" : "bend.rod_radius",
                 fmt::format("{} m is larger than L/6", b.rod_radius), {"beam.length"});
  }
}

// [run] (optional): dt_factor, seed, output interval.
void read_run_keys(const ConfigTable& root, BeamConfig& b) {
  if (auto r = root.table("run")) {
    b.dt_factor = r->number("dt_factor", b.dt_factor, rules::kDtFactor);
    b.seed = static_cast<std::uint64_t>(
        r->integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
    b.output_interval_time = r->number("output_interval", 0.0, rules::kOutputInterval);
  }
}

// Cross-checks of the grains and the membrane against the beam's size.
void check_against_beam_size(const ConfigTable& g, const ConfigTable& m, const BeamConfig& b) {
  const double smallest = std::min({b.length, b.height, b.depth});
  const std::initializer_list<std::string> sizes{
      "beam.length",        "beam.height",       "beam.depth",        "grains.count",
      "grains.mean_radius", "grains.radius_min", "grains.radius_max", "grains.phi_init"};
  if (2.0 * b.radius_max * (b.final_mean_radius() / b.initial_mean_radius()) > smallest)
    g.problem("count",
              fmt::format("{} grains give a final radius {:.3g} m that does not fit the "
                          "beam's smallest side {} m",
                          b.particle_count(), b.final_mean_radius(), smallest),
              sizes);
  check_edge_length(m, b.membrane_edge(), {b.length, b.depth, b.height}, sizes);
}

BeamConfig read(Config& c) {
  BeamConfig b;
  b.source = c.source();
  ConfigTable root = c.root();
  auto table = [&](const char* name) {
    auto t = root.table(name);
    if (!t) throw InputError(fmt::format("{}: missing table [{}]", c.source(), name));
    return *t;
  };
  const ConfigTable beam = table("beam");
  b.length = beam.number("length", b.length, 1.0e-3, 10.0, "m");
  b.height = beam.number("height", b.height, 1.0e-3, 10.0, "m");
  b.depth = beam.number("depth", b.depth, 1.0e-3, 10.0, "m");
  const ConfigTable g = table("grains");
  read_grains(g, b);
  const ConfigTable m = table("membrane");
  read_membrane_keys(m, b);
  read_tools_prepare_jam(root, b);
  read_bend(root, b);
  read_run_keys(root, b);
  check_against_beam_size(g, m, b);
  c.check();
  return b;
}

}  // namespace

std::int64_t BeamConfig::particle_count() const {
  if (count > 0) return count;
  const double s = mean_radius / initial_mean_radius();
  const double v_grain =
      4.0 / 3.0 * std::numbers::pi * s * s * s * mean_cube(radius_min, radius_max);
  return std::max<std::int64_t>(1, std::llround(phi_init * length * height * depth / v_grain));
}

double BeamConfig::final_mean_radius() const {
  const double n = static_cast<double>(particle_count());
  const double s3 = phi_init * length * height * depth /
                    (n * 4.0 / 3.0 * std::numbers::pi * mean_cube(radius_min, radius_max));
  return std::cbrt(s3) * initial_mean_radius();
}

// read(), with a typo named before the check it made fail (Config::rethrow_with_typos).
static BeamConfig read_checked(Config& c) {
  try {
    return read(c);
  } catch (const ConfigProblemsError&) {
    throw;
  } catch (const InputError& e) {
    c.rethrow_with_typos(e);
  }
}

BeamConfig read_beam_config_file(const std::string& path) {
  Config c = Config::from_file(path);
  BeamConfig b = read_checked(c);
  b.text = c.text();
  return b;
}

BeamConfig read_beam_config_text(const std::string& text, const std::string& source) {
  Config c = Config::from_string(text, source);
  BeamConfig b = read_checked(c);
  b.text = text;
  return b;
}

}  // namespace granbeam
