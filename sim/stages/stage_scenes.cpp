#include "sim/stages/stage_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iterator>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/membrane/membrane_mesh.hpp"

namespace granbeam {

namespace {

toml::array vec(const Vec3& v) {
  return toml::array{v.x, v.y, v.z};
}

// One beam key and the value the scene was built from.
using BeamValue = std::pair<const char*, double>;

// [stage.sources] and [stage.beam] of a stage scene: for each scene key derived from the beam
// config, the beam keys and how (sources, "walls.cylinder.velocity" = "[0, 0, -bend.rod_speed *
// bend.speed_up]"; a key of an array of tables stands for every element), and the value each
// beam key had (beam, "bend.speed_up" = 100.0): the stored scene says where its values came
// from without the beam file. The scene readers skip [stage].
class Sources {
 public:
  void add(const std::string& scene_key, const std::string& how,
           std::initializer_list<BeamValue> values) {
    how_.insert_or_assign(scene_key, how);
    for (const auto& [key, v] : values) beam_.insert_or_assign(key, v);
  }
  // A scene key taken unchanged from one beam key.
  void same(const std::string& scene_key, const char* beam_key, double v) {
    add(scene_key, beam_key, {{beam_key, v}});
  }
  toml::table& sources() { return how_; }
  toml::table& beam() { return beam_; }

 private:
  toml::table how_, beam_;
};

Vec3 box_lo(const BeamConfig& b) {
  return {0.0, -0.5 * b.depth, -0.5 * b.height};
}
Vec3 box_hi(const BeamConfig& b) {
  return {b.length, 0.5 * b.depth, 0.5 * b.height};
}

double auto_rate(double given, const BeamConfig& b) {
  return given > 0.0 ? given : 0.02 / grain_contact_time(b);
}

// [effects.background_damping] with the rate of beam key `key` (0: 0.02 / t_c).
toml::table damping(const BeamConfig& b, const char* key, double given, Sources& src) {
  src.add("effects.background_damping.rate", fmt::format("{} (0: 0.02 / t_c)", key),
          {{key, given}});
  return toml::table{{"rate", auto_rate(given, b)}};
}

// `start`: the stage's first time, `duration`: its time limit (run.duration is their sum).
toml::table run_table(const BeamConfig& b, double start, double duration, double output_interval,
                      Sources& src) {
  src.same("run.dt_factor", "run.dt_factor", b.dt_factor);
  src.add("run.dt_limit_factor", "max(0.1, run.dt_factor)", {{"run.dt_factor", b.dt_factor}});
  src.add("run.seed", "run.seed", {});  // an integer: the scene's own value is exact
  return toml::table{
      {"duration", start + duration},       {"dt", "auto"},
      {"dt_factor", b.dt_factor},           {"dt_limit_factor", std::max(0.1, b.dt_factor)},
      {"output_interval", output_interval}, {"seed", static_cast<std::int64_t>(b.seed)}};
}

// The scene's [stage] table: what the stage's resume logic reads back (read_stage_info).
toml::table stage_table(const BeamConfig& b, const std::string& name, std::int64_t start_step,
                        double duration, Sources& src) {
  toml::table t{{"name", name},
                {"start_step", start_step},
                {"duration", duration},
                {"beam_source", b.source},
                {"beam_config", b.text}};
  t.insert("sources", std::move(src.sources()));
  t.insert("beam", std::move(src.beam()));
  return t;
}

// Grains, membrane and tool materials, the interactions and the contact laws; mu is the grains'
// friction in this stage (from beam key mu_key), mu_m the grain-membrane friction.
void add_materials(toml::table& s, const BeamConfig& b, const char* mu_key, double mu, double mu_m,
                   Sources& src) {
  // One material table of the scene's [materials] (docs/scene-format.md), keys in its order.
  auto material = [](double density, double youngs_modulus, double poisson_ratio,
                     double dissipation_a, double friction, double tangential_damping) {
    return toml::table{{"density", density},
                       {"youngs_modulus", youngs_modulus},
                       {"poisson_ratio", poisson_ratio},
                       {"dissipation_A", dissipation_a},
                       {"friction", friction},
                       {"tangential_damping", tangential_damping}};
  };
  const toml::table grain = material(b.density, b.youngs_modulus, b.poisson_ratio, b.dissipation_A,
                                     mu, b.tangential_damping);
  const toml::table membrane =
      material(b.membrane_density, b.membrane_youngs_modulus, b.membrane_poisson_ratio,
               b.dissipation_A, mu_m, b.tangential_damping);
  const toml::table tool =
      material(7800.0, b.tool_youngs_modulus, b.tool_poisson_ratio, 0.0, 0.0, 0.0);
  s.insert("materials", toml::table{{"grain", grain}, {"membrane", membrane}, {"tool", tool}});
  s.insert("interactions", toml::array{toml::table{{"materials", toml::array{"grain", "membrane"}},
                                                   {"friction", mu_m},
                                                   {"dissipation_A", b.dissipation_A}},
                                       toml::table{{"materials", toml::array{"membrane", "tool"}},
                                                   {"friction", 0.0}}});
  s.insert("effects", toml::table{{"contacts", toml::table{{"normal", "hertz_brilliantov"},
                                                           {"tangential", "kruggel_emden"},
                                                           {"tangential_stiffness_factor",
                                                            b.tangential_stiffness_factor}}}});
  src.same("materials.grain.density", "grains.density", b.density);
  src.same("materials.grain.youngs_modulus", "grains.youngs_modulus", b.youngs_modulus);
  src.same("materials.grain.poisson_ratio", "grains.poisson_ratio", b.poisson_ratio);
  src.same("materials.grain.dissipation_A", "grains.dissipation_A", b.dissipation_A);
  if (mu_key)
    src.same("materials.grain.friction", mu_key, mu);
  else
    src.add("materials.grain.friction", "0 (frictionless)", {});
  src.same("materials.grain.tangential_damping", "grains.tangential_damping", b.tangential_damping);
  src.same("materials.membrane.density", "membrane.density", b.membrane_density);
  src.same("materials.membrane.youngs_modulus", "membrane.youngs_modulus",
           b.membrane_youngs_modulus);
  src.same("materials.membrane.poisson_ratio", "membrane.poisson_ratio", b.membrane_poisson_ratio);
  src.same("materials.membrane.dissipation_A", "grains.dissipation_A", b.dissipation_A);
  src.same("materials.membrane.tangential_damping", "grains.tangential_damping",
           b.tangential_damping);
  src.same("materials.tool.youngs_modulus", "tools.youngs_modulus", b.tool_youngs_modulus);
  src.same("materials.tool.poisson_ratio", "tools.poisson_ratio", b.tool_poisson_ratio);
  for (const char* k : {"materials.membrane.friction", "interactions.0.friction"})
    if (mu_m > 0.0)
      src.same(k, "membrane.friction", mu_m);
    else
      src.add(k, "0 (frictionless)", {});
  src.same("interactions.0.dissipation_A", "grains.dissipation_A", b.dissipation_A);
  src.same("effects.contacts.tangential_stiffness_factor", "grains.tangential_stiffness_factor",
           b.tangential_stiffness_factor);
}

// [membrane] with its [membrane.pressure] table.
toml::table membrane_table(const BeamConfig& b, toml::table pressure, Sources& src) {
  src.add("membrane.lo", "[0, -beam.depth / 2, -beam.height / 2]",
          {{"beam.depth", b.depth}, {"beam.height", b.height}});
  src.add("membrane.hi", "[beam.length, beam.depth / 2, beam.height / 2]",
          {{"beam.length", b.length}, {"beam.depth", b.depth}, {"beam.height", b.height}});
  src.add("membrane.edge_length", "membrane.edge_length (0: the final mean grain radius)",
          {{"membrane.edge_length", b.edge_length}});
  src.same("membrane.thickness", "membrane.thickness", b.membrane_thickness);
  src.same("membrane.youngs_modulus", "membrane.youngs_modulus", b.membrane_youngs_modulus);
  src.same("membrane.density", "membrane.density", b.membrane_density);
  src.same("membrane.damping", "membrane.damping", b.membrane_damping);
  src.same("membrane.vertex_radius", "membrane.vertex_radius", b.vertex_radius);
  return toml::table{{"lo", vec(box_lo(b))},
                     {"hi", vec(box_hi(b))},
                     {"edge_length", b.membrane_edge()},
                     {"thickness", b.membrane_thickness},
                     {"youngs_modulus", b.membrane_youngs_modulus},
                     {"density", b.membrane_density},
                     {"damping", b.membrane_damping},
                     {"material", "membrane"},
                     {"vertex_radius", b.vertex_radius},
                     {"pressure", std::move(pressure)}};
}

// A constant pressure difference dp (from the beam key `key`, negated for an overpressure).
toml::table constant_pressure(double dp, const char* how, const char* key, double v, Sources& src) {
  src.add("membrane.pressure.dp_target", how, {{key, v}});
  src.add("membrane.pressure.dp_initial", how, {{key, v}});
  return toml::table{{"dp_target", dp}, {"dp_initial", dp}};
}

// A slight overpressure inside holds the membrane flat on the mold while the grains grow, so the
// enclosed volume stays the mold's (the membrane has no bending stiffness of its own).
toml::table inflation(const BeamConfig& b, Sources& src) {
  return constant_pressure(-b.prepare_inflation, "-prepare.inflation_pressure",
                           "prepare.inflation_pressure", b.prepare_inflation, src);
}

constexpr const char* kMoldLabels[6] = {"mold_x_lo", "mold_x_hi", "mold_y_lo",
                                        "mold_y_hi", "mold_z_lo", "mold_z_hi"};

// One mold plane; `servo` is empty for a fixed plane.
toml::table mold_plane(std::size_t k, const PlaneState& p, toml::table servo) {
  toml::table t{{"label", kMoldLabels[k]},
                {"point", vec(p.point)},
                {"normal", vec(p.normal)},
                {"material", "tool"},
                {"acts_on", "membrane"}};
  if (!servo.empty()) t.insert("servo", std::move(servo));
  return t;
}

// The six fixed mold planes, in the order -x, +x, -y, +y, -z, +z.
toml::table fixed_mold(const std::vector<PlaneState>& planes) {
  toml::array a;
  for (std::size_t k = 0; k < planes.size(); ++k) a.push_back(mold_plane(k, planes[k], {}));
  return toml::table{{"plane", std::move(a)}};
}

// The mold planes touching the membrane box from outside (membrane.vertex_radius away).
std::vector<PlaneState> initial_mold(const BeamConfig& b, Sources& src) {
  src.add("walls.plane.point", "the membrane box's faces, membrane.vertex_radius outside",
          {{"membrane.vertex_radius", b.vertex_radius}});
  const Vec3 lo = box_lo(b), hi = box_hi(b);
  const double g = b.vertex_radius;
  std::vector<PlaneState> p(6);
  p[0].point = {lo.x - g, 0.0, 0.0}, p[0].normal = {1.0, 0.0, 0.0};
  p[1].point = {hi.x + g, 0.0, 0.0}, p[1].normal = {-1.0, 0.0, 0.0};
  p[2].point = {0.0, lo.y - g, 0.0}, p[2].normal = {0.0, 1.0, 0.0};
  p[3].point = {0.0, hi.y + g, 0.0}, p[3].normal = {0.0, -1.0, 0.0};
  p[4].point = {0.0, 0.0, lo.z - g}, p[4].normal = {0.0, 0.0, 1.0};
  p[5].point = {0.0, 0.0, hi.z + g}, p[5].normal = {0.0, 0.0, -1.0};
  return p;
}

toml::table monitor_table(double pressure, double growth_rate) {
  return toml::table{{"material", "grain"}, {"pressure", pressure}, {"growth_rate", growth_rate}};
}

// Frames: run.output_interval of the beam (0: a hundredth of the stage's duration).
double output_interval(const BeamConfig& b, double duration, Sources& src) {
  src.add("run.output_interval", "run.output_interval (0: the stage's time limit / 100)",
          {{"run.output_interval", b.output_interval_time}});
  return b.output_interval_time > 0.0 ? b.output_interval_time : duration / 100.0;
}

// effects.<name> = t (the [effects] table holds [effects.contacts] already).
void add_effect(toml::table& s, const char* name, toml::table t) {
  s["effects"].as_table()->insert(name, std::move(t));
}

}  // namespace

std::int64_t StageInfo::end_step(double dt) const {
  return start_step + static_cast<std::int64_t>(std::ceil(duration / dt - 1e-9));
}

StageInfo read_stage_info(const toml::table& scene, const std::string& source) {
  const auto* st = scene["stage"].as_table();
  if (!st)
    throw InputError(
        fmt::format("{}: not written by a stage executable (no [stage] table in its "
                    "scene)",
                    source));
  StageInfo info;
  info.name = (*st)["name"].value_or(std::string{});
  info.beam_config = (*st)["beam_config"].value_or(std::string{});
  info.beam_source = (*st)["beam_source"].value_or(std::string{});
  info.start_step = (*st)["start_step"].value_or(std::int64_t{0});
  info.duration = (*st)["duration"].value_or(0.0);
  if (info.name.empty() || info.beam_config.empty() || !(info.duration > 0.0))
    throw InputError(fmt::format("{}: incomplete [stage] table in its scene", source));
  constexpr std::pair<StagePhase, const char*> kPhases[] = {
      {StagePhase::PrepareGrow, "prepare.grow"},
      {StagePhase::Prepare, "prepare"},
      {StagePhase::Jam, "jam"},
      {StagePhase::BendRelax, "bend.relax"},
      {StagePhase::Bend, "bend"}};
  const auto* known = std::find_if(std::begin(kPhases), std::end(kPhases),
                                   [&](const auto& p) { return info.name == p.second; });
  if (known == std::end(kPhases))
    throw InputError(fmt::format(
        "{}: [stage] name '{}' is no stage phase (prepare.grow, prepare, jam, bend.relax, bend)",
        source, info.name));
  info.phase = known->first;
  return info;
}

StageInfo read_stage_info(const std::string& scene_text, const std::string& source) {
  toml::table t;
  try {
    t = toml::parse(scene_text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: stored scene does not parse: {}", source, e.description()));
  }
  return read_stage_info(t, source);
}

double grain_contact_time(const BeamConfig& b) {
  const double r = b.radius_min;
  const double m = b.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double e_star = b.youngs_modulus / (2.0 * (1.0 - b.poisson_ratio * b.poisson_ratio));
  return 2.868 * std::pow((0.5 * m) * (0.5 * m) / (0.5 * r * e_star * e_star * 1.0), 0.2);
}

double prepare_growth_rate(const BeamConfig& b) {
  return b.growth_factor / grain_contact_time(b);
}

toml::table prepare_grow_scene(const BeamConfig& b) {
  const double g = prepare_growth_rate(b);
  // Radii must grow by the factor that takes the placed packing to phi_init; allow 50% more.
  const double v_box = b.length * b.height * b.depth;
  const double n = static_cast<double>(b.particle_count());
  const double r0 = b.initial_mean_radius();
  const double phi0 = n * 4.0 / 3.0 * std::numbers::pi * r0 * r0 * r0 / v_box;
  const double duration = 1.5 * std::log(std::max(1.0001, b.phi_init / phi0)) / (3.0 * g) + 1.0e-3;
  const double margin = 1.0e-6;
  const Vec3 lo = box_lo(b) + Vec3{margin, margin, margin};
  const Vec3 hi = box_hi(b) - Vec3{margin, margin, margin};
  Sources src;
  src.add("run.duration", "1.5 ln(grains.phi_init / phi_placed) / (3 g) + 1 ms",
          {{"grains.phi_init", b.phi_init}});
  src.add("effects.radius_growth.rate", "g = prepare.growth_factor / t_c",
          {{"prepare.growth_factor", b.growth_factor}});
  src.add("particles.random.count", "grains.count (0: from grains.mean_radius and grains.phi_init)",
          {{"grains.count", static_cast<double>(b.count)},
           {"grains.mean_radius", b.mean_radius},
           {"grains.phi_init", b.phi_init}});
  src.add("particles.random.radius", "[grains.radius_min, grains.radius_max]",
          {{"grains.radius_min", b.radius_min}, {"grains.radius_max", b.radius_max}});
  toml::table s{{"run", run_table(b, 0.0, duration, output_interval(b, duration, src), src)}};
  add_materials(s, b, nullptr, 0.0, 0.0, src);
  add_effect(s, "radius_growth", toml::table{{"rate", g}});
  add_effect(s, "background_damping",
             damping(b, "prepare.damping_rate", b.prepare_damping_rate, src));
  add_effect(s, "beam_monitor", monitor_table(0.0, g));
  s.insert("membrane", membrane_table(b, inflation(b, src), src));
  s.insert("walls", fixed_mold(initial_mold(b, src)));
  s.insert("particles",
           toml::table{{"random", toml::table{{"count", b.particle_count()},
                                              {"box_min", vec(lo)},
                                              {"box_max", vec(hi)},
                                              {"radius", toml::array{b.radius_min, b.radius_max}},
                                              {"material", "grain"}}}});
  s.insert("stage", stage_table(b, "prepare.grow", 0, duration, src));
  return s;
}

toml::table prepare_relax_scene(const BeamConfig& b, State& state, std::int64_t start_step) {
  // One common factor brings the volume fraction to phi_init exactly (sizes keep their ratios).
  ParticleArrays& p = state.particles;
  double v = 0.0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double phi = v / enclosed_volume(state.membrane.position, state.membrane.triangles);
  const double f = std::cbrt(b.phi_init / phi);
  for (std::size_t i = 0; i < p.size(); ++i) p.set_radius(i, p.radius[i] * f, b.density);
  const double duration = b.prepare_max_relax_time;
  Sources src;
  src.add("run.duration", "the grown packing's time + prepare.max_relax_time",
          {{"prepare.max_relax_time", duration}});
  toml::table s{
      {"run", run_table(b, state.time, duration, output_interval(b, duration, src), src)}};
  add_materials(s, b, nullptr, 0.0, 0.0, src);
  add_effect(s, "background_damping",
             damping(b, "prepare.damping_rate", b.prepare_damping_rate, src));
  add_effect(s, "beam_monitor", monitor_table(0.0, 0.0));
  s.insert("membrane", membrane_table(b, inflation(b, src), src));
  s.insert("walls", fixed_mold(state.planes));
  s.insert("stage", stage_table(b, "prepare", start_step, duration, src));
  return s;
}

namespace {

// Mold servo: a small contact load keeps each plane on its face (the beam stays cuboid); the
// gain gives full speed when contact is lost; the speed limit lets a face travel a tenth of the
// beam's size within the servo time.
toml::table servo_mold(const BeamConfig& b, const std::vector<PlaneState>& planes, Sources& src) {
  const double p_mold =
      b.mold_contact_pressure > 0.0 ? b.mold_contact_pressure : 0.01 * b.dp_target;
  const double t_servo = b.mold_servo_time > 0.0
                             ? b.mold_servo_time
                             : std::max(20.0 * grain_contact_time(b), b.ramp_time / 20.0);
  src.add("walls.plane.servo.target_force",
          "jam.mold_contact_pressure (0: jam.dp_target / 100) x the face's area",
          {{"jam.mold_contact_pressure", b.mold_contact_pressure}, {"jam.dp_target", b.dp_target}});
  src.add("walls.plane.servo.max_speed",
          "0.1 x the beam's extent / jam.mold_servo_time (0: max(20 t_c, jam.ramp_time / 20))",
          {{"jam.mold_servo_time", b.mold_servo_time}, {"jam.ramp_time", b.ramp_time}});
  src.add("walls.plane.servo.gain", "max_speed / target_force", {});
  const double area[3] = {b.depth * b.height, b.length * b.height, b.length * b.depth};
  const double extent[3] = {b.length, b.depth, b.height};
  toml::array a;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const double target = p_mold * area[k / 2];
    const double max_speed = 0.1 * extent[k / 2] / t_servo;
    a.push_back(mold_plane(
        k, planes[k],
        toml::table{
            {"target_force", target}, {"gain", max_speed / target}, {"max_speed", max_speed}}));
  }
  return toml::table{{"plane", std::move(a)}};
}

}  // namespace

toml::table jam_scene(const BeamConfig& b, const State& packing) {
  const double duration = b.ramp_time + b.jam_max_hold_time;
  Sources src;
  src.add("run.duration", "the packing's time + jam.ramp_time + jam.max_hold_time",
          {{"jam.ramp_time", b.ramp_time}, {"jam.max_hold_time", b.jam_max_hold_time}});
  toml::table s{
      {"run", run_table(b, packing.time, duration, output_interval(b, duration, src), src)}};
  add_materials(s, b, "grains.mu_init", b.mu_init, b.membrane_friction, src);
  add_effect(s, "background_damping", damping(b, "jam.damping_rate", b.jam_damping_rate, src));
  add_effect(s, "beam_monitor", monitor_table(b.dp_target, 0.0));
  src.same("effects.beam_monitor.pressure", "jam.dp_target", b.dp_target);
  src.same("membrane.pressure.dp_target", "jam.dp_target", b.dp_target);
  src.add("membrane.pressure.start_time", "the packing's time", {});
  src.same("membrane.pressure.ramp_time", "jam.ramp_time", b.ramp_time);
  s.insert("membrane", membrane_table(b,
                                      toml::table{{"dp_target", b.dp_target},
                                                  {"dp_initial", 0.0},
                                                  {"start_time", packing.time},
                                                  {"ramp_time", b.ramp_time}},
                                      src));
  s.insert("walls", servo_mold(b, packing.planes, src));
  s.insert("stage", stage_table(b, "jam", packing.step, duration, src));
  return s;
}

std::vector<std::uint32_t> bottom_vertices(const BeamConfig& b, double x_from, double x_to) {
  const TriangleMesh mesh = cuboid_mesh(box_lo(b), box_hi(b), b.membrane_edge());
  const double z0 = box_lo(b).z, tol = 1.0e-9 * b.length;
  std::vector<std::uint32_t> out;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3& x = mesh.vertices[v];
    if (std::abs(x.z - z0) <= tol && x.x >= x_from - tol && x.x <= x_to + tol)
      out.push_back(static_cast<std::uint32_t>(v));
  }
  return out;
}

namespace {

std::vector<std::uint32_t> deflection_vertices(const BeamConfig& b) {
  const double db = b.deflection_width();
  std::vector<std::uint32_t> defl =
      bottom_vertices(b, 0.5 * b.length - 0.5 * db, 0.5 * b.length + 0.5 * db);
  if (defl.empty())
    throw InputError(
        fmt::format("{}: key 'bend.deflection_band': {} m holds no membrane vertex", b.source, db));
  return defl;
}

// Bending's constant confining pressure dp (no ramp).
toml::table held_pressure(const BeamConfig& b, Sources& src) {
  return constant_pressure(b.dp_target, "jam.dp_target", "jam.dp_target", b.dp_target, src);
}

}  // namespace

toml::table bend_relax_scene(const BeamConfig& b, State& state) {
  if (state.planes.size() != 6)
    throw InputError(fmt::format("{}: the jammed beam has {} mold planes, expected 6", b.source,
                                 state.planes.size()));
  const double vr = b.vertex_radius;
  if (!(state.planes[1].point.x - state.planes[0].point.x > 2.0 * vr &&
        state.planes[3].point.y - state.planes[2].point.y > 2.0 * vr &&
        state.planes[5].point.z - state.planes[4].point.z > 2.0 * vr))
    throw InputError(fmt::format("{}: the jammed beam's mold has collapsed", b.source));

  // Remove the mold; fix the supports (bottom-face bands at both ends of the original mesh).
  state.planes.clear();
  state.plane_history.clear();
  state.cylinders.clear();
  state.cylinder_history.clear();
  MembraneState& m = state.membrane;
  const double band = b.support_width();
  std::vector<std::uint32_t> fixed = bottom_vertices(b, 0.0, band);
  for (std::uint32_t v : bottom_vertices(b, b.length - band, b.length)) fixed.push_back(v);
  if (fixed.empty())
    throw InputError(
        fmt::format("{}: key 'bend.support_band': {} m holds no membrane vertex", b.source, band));
  for (std::uint32_t v : fixed) {
    m.fixed[v] = 1;
    m.inv_mass[v] = 0.0;
    m.velocity[v] = Vec3{};
  }
  (void)deflection_vertices(b);  // refuse an empty deflection band before relaxing

  // No rods yet: the beam relaxes on its supports under dp with the jam's background damping.
  const double duration = b.bend_max_relax_time;
  Sources src;
  src.add("run.duration", "the jammed beam's time + bend.max_relax_time",
          {{"bend.max_relax_time", duration}});
  toml::table s{
      {"run", run_table(b, state.time, duration, output_interval(b, duration, src), src)}};
  add_materials(s, b, "grains.mu_p", b.mu_p, b.membrane_friction, src);
  add_effect(s, "background_damping", damping(b, "jam.damping_rate", b.jam_damping_rate, src));
  add_effect(s, "beam_monitor", monitor_table(b.dp_target, 0.0));
  src.same("effects.beam_monitor.pressure", "jam.dp_target", b.dp_target);
  s.insert("membrane", membrane_table(b, held_pressure(b, src), src));
  s.insert("stage", stage_table(b, "bend.relax", state.step, duration, src));
  return s;
}

namespace {

// The relaxed beam: extents of the membrane vertex centres.
struct RelaxedBeam {
  Vec3 lo, hi;
  double length() const { return hi.x - lo.x; }
  double depth() const { return hi.y - lo.y; }
  double height() const { return hi.z - lo.z; }
};

RelaxedBeam relaxed_beam(const BeamConfig& b, const MembraneState& m) {
  if (m.size() == 0)
    throw InputError(fmt::format("{}: the relaxed beam has no membrane", b.source));
  RelaxedBeam r{m.position[0], m.position[0]};
  for (const Vec3& x : m.position) {
    r.lo = {std::min(r.lo.x, x.x), std::min(r.lo.y, x.y), std::min(r.lo.z, x.z)};
    r.hi = {std::max(r.hi.x, x.x), std::max(r.hi.y, x.y), std::max(r.hi.z, x.z)};
  }
  if (!(r.length() > 0.0 && r.depth() > 0.0 && r.height() > 0.0))
    throw InputError(fmt::format("{}: the relaxed beam has collapsed", b.source));
  return r;
}

// Rods along y at x_lo + x_k L', each as low as it can be without overlapping a vertex sphere:
// axis z = max over vertices with |dx| < R + r_v of z_v + sqrt((R + r_v)^2 - dx^2). With a
// loading ramp they start at rest (the ramp sets their velocity, docs/stages.md).
void place_rods(const BeamConfig& b, const RelaxedBeam& r, double speed, State& state) {
  const MembraneState& m = state.membrane;
  const double reach = b.rod_radius + b.vertex_radius;
  state.cylinders.assign(2, CylinderState{});
  state.cylinder_history.clear();
  const double fr[2] = {b.rod_position_1, b.rod_position_2};
  for (int k = 0; k < 2; ++k) {
    const double x = r.lo.x + fr[k] * r.length();
    double z = r.hi.z + reach;  // no vertex within reach in x: cannot happen on a closed membrane
    bool any = false;
    for (const Vec3& p : m.position) {
      const double dx = p.x - x;
      if (std::abs(dx) >= reach) continue;
      const double zt = p.z + std::sqrt(reach * reach - dx * dx);
      z = any ? std::max(z, zt) : zt;
      any = true;
    }
    state.cylinders[k].point = {x, 0.0, z};
    state.cylinders[k].axis = {0.0, 1.0, 0.0};
    state.cylinders[k].velocity = {0.0, 0.0, b.loading_ramp_time > 0.0 ? 0.0 : -speed};
  }
}

// The two rods' [[walls.cylinder]], moving down at `speed`.
toml::table rod_walls(const BeamConfig& b, const State& state, double speed, Sources& src) {
  src.add("walls.cylinder.velocity", "[0, 0, -bend.rod_speed * bend.speed_up]",
          {{"bend.rod_speed", b.rod_speed}, {"bend.speed_up", b.speed_up}});
  src.same("walls.cylinder.radius", "bend.rod_radius", b.rod_radius);
  src.add("walls.cylinder.point",
          "x = x_lo + bend.rod_positions L' of the relaxed beam, z touching its top",
          {{"bend.rod_positions.0", b.rod_position_1}, {"bend.rod_positions.1", b.rod_position_2}});
  toml::array a;
  for (int k = 0; k < 2; ++k) {
    toml::table t{{"label", fmt::format("rod_{}", k + 1)},
                  {"point", vec(state.cylinders[k].point)},
                  {"axis", toml::array{0.0, 1.0, 0.0}},
                  {"radius", b.rod_radius},
                  {"velocity", vec(Vec3{0.0, 0.0, -speed})},
                  {"material", "tool"},
                  {"acts_on", "membrane"}};
    if (b.loading_ramp_time > 0.0) {
      t.insert("velocity_ramp_start", state.time);
      t.insert("velocity_ramp_time", b.loading_ramp_time);
    }
    a.push_back(std::move(t));
  }
  if (b.loading_ramp_time > 0.0)
    src.same("walls.cylinder.velocity_ramp_time", "bend.loading_ramp_time", b.loading_ramp_time);
  return toml::table{{"cylinder", std::move(a)}};
}

}  // namespace

toml::table bend_scene(const BeamConfig& b, State& state) {
  const RelaxedBeam r = relaxed_beam(b, state.membrane);
  const double len = r.length(), hei = r.height();
  const std::vector<std::uint32_t> defl = deflection_vertices(b);
  double z_ref = 0.0;
  for (std::uint32_t v : defl) z_ref += state.membrane.position[v].z;
  z_ref /= static_cast<double>(defl.size());
  const double speed = b.rod_speed * b.speed_up;
  place_rods(b, r, speed, state);
  const double eps_rate = speed * 108.0 * hei / (23.0 * len * len);
  // Rod travel needed for epsilon_max if the beam followed the rods (cyclic: plus down to
  // cyclic_epsilon and back); allow three times that, plus the half ramp the rods lag behind.
  const double path = b.epsilon_max + (b.cyclic ? 2.0 * b.cyclic_epsilon : 0.0);
  const double duration = 3.0 * path / eps_rate + 0.5 * b.loading_ramp_time;
  const double frame = b.output_strain / eps_rate;

  Sources src;
  src.add("run.duration",
          "the relaxed beam's time + 3 (bend.epsilon_max + 2 bend.cyclic_epsilon if bend.cyclic) / "
          "strain rate + bend.loading_ramp_time / 2, strain rate = bend.rod_speed * bend.speed_up "
          "108 h' / (23 L'^2)",
          {{"bend.epsilon_max", b.epsilon_max},
           {"bend.cyclic_epsilon", b.cyclic_epsilon},
           {"bend.loading_ramp_time", b.loading_ramp_time},
           {"bend.rod_speed", b.rod_speed},
           {"bend.speed_up", b.speed_up}});
  src.add("run.output_interval", "bend.output_strain / strain rate",
          {{"bend.output_strain", b.output_strain},
           {"bend.rod_speed", b.rod_speed},
           {"bend.speed_up", b.speed_up}});
  toml::table s{{"run", run_table(b, state.time, duration, frame, src)}};
  add_materials(s, b, "grains.mu_p", b.mu_p, b.membrane_friction, src);
  if (b.bend_damping_rate > 0.0) {
    add_effect(s, "background_damping", toml::table{{"rate", b.bend_damping_rate}});
    src.same("effects.background_damping.rate", "bend.damping_rate", b.bend_damping_rate);
  }
  toml::array ids;
  for (std::uint32_t v : defl) ids.push_back(static_cast<std::int64_t>(v));
  add_effect(s, "beam_monitor",
             toml::table{{"material", "grain"},
                         {"pressure", b.dp_target},
                         {"length", len},
                         {"height", hei},
                         {"depth", r.depth()},
                         {"reference_z", z_ref},
                         {"deflection_vertex_count", static_cast<std::int64_t>(defl.size())},
                         {"deflection_vertices", std::move(ids)}});
  src.same("effects.beam_monitor.pressure", "jam.dp_target", b.dp_target);
  src.add("effects.beam_monitor.deflection_vertices",
          "bottom-face vertices within bend.deflection_band (0: beam.length / 40) of L/2",
          {{"bend.deflection_band", b.deflection_band}});
  s.insert("membrane", membrane_table(b, held_pressure(b, src), src));
  s.insert("walls", rod_walls(b, state, speed, src));
  s.insert("stage", stage_table(b, "bend", state.step, duration, src));
  return s;
}

}  // namespace granbeam
