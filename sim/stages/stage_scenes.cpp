#include "sim/stages/stage_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "sim/core/error.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/membrane/membrane_mesh.hpp"

namespace granbeam {

namespace {

// Full precision, so a scene reproduces the doubles it was written from.
std::string num(double x) {
  return fmt::format("{:.17g}", x);
}
std::string vec(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", num(v.x), num(v.y), num(v.z));
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\u{:04x}", c);
        else
          out += c;
    }
  }
  return out + "\"";
}

Vec3 box_lo(const BeamConfig& b) {
  return {0.0, -0.5 * b.depth, -0.5 * b.height};
}
Vec3 box_hi(const BeamConfig& b) {
  return {b.length, 0.5 * b.depth, 0.5 * b.height};
}

double auto_rate(double given, const BeamConfig& b) {
  return given > 0.0 ? given : 0.02 / grain_contact_time(b);
}

std::string run_table(const BeamConfig& b, double duration, double output_interval) {
  return fmt::format(
      "[run]\nduration = {}\ndt = \"auto\"\ndt_factor = {}\ndt_limit_factor = {}\n"
      "output_interval = {}\nseed = {}\n\n",
      num(duration), num(b.dt_factor), num(std::max(0.1, b.dt_factor)), num(output_interval),
      b.seed);
}

std::string stage_table(const BeamConfig& b, const std::string& name, std::int64_t start_step,
                        double duration) {
  return fmt::format(
      "[stage]\nname = \"{}\"\nstart_step = {}\nduration = {}\nbeam_source = {}\n"
      "beam_config = {}\n\n",
      name, start_step, num(duration), toml_string(b.source), toml_string(b.text));
}

// Grains, membrane and tool materials; mu is the grains' friction in this stage, mu_m the
// grain-membrane friction.
std::string materials(const BeamConfig& b, double mu, double mu_m) {
  return fmt::format(
      "[materials.grain]\ndensity = {}\nyoungs_modulus = {}\npoisson_ratio = {}\n"
      "dissipation_A = {}\nfriction = {}\ntangential_damping = {}\n\n"
      "[materials.membrane]\ndensity = {}\nyoungs_modulus = {}\npoisson_ratio = {}\n"
      "dissipation_A = {}\nfriction = {}\ntangential_damping = {}\n\n"
      "[materials.tool]\ndensity = 7800.0\nyoungs_modulus = {}\npoisson_ratio = {}\n"
      "dissipation_A = 0.0\nfriction = 0.0\ntangential_damping = 0.0\n\n"
      "[[interactions]]\nmaterials = [\"grain\", \"membrane\"]\nfriction = {}\n"
      "dissipation_A = {}\n\n"
      "[[interactions]]\nmaterials = [\"membrane\", \"tool\"]\nfriction = 0.0\n\n"
      "[effects.contacts]\nnormal = \"hertz_brilliantov\"\ntangential = \"kruggel_emden\"\n"
      "tangential_stiffness_factor = {}\n\n",
      num(b.density), num(b.youngs_modulus), num(b.poisson_ratio), num(b.dissipation_A), num(mu),
      num(b.tangential_damping), num(b.membrane_density), num(b.membrane_youngs_modulus),
      num(b.membrane_poisson_ratio), num(b.dissipation_A), num(mu_m), num(b.tangential_damping),
      num(b.tool_youngs_modulus), num(b.tool_poisson_ratio), num(mu_m), num(b.dissipation_A),
      num(b.tangential_stiffness_factor));
}

std::string membrane_table(const BeamConfig& b) {
  return fmt::format(
      "[membrane]\nlo = {}\nhi = {}\nedge_length = {}\nthickness = {}\nyoungs_modulus = {}\n"
      "density = {}\ndamping = {}\nmaterial = \"membrane\"\nvertex_radius = {}\n\n",
      vec(box_lo(b)), vec(box_hi(b)), num(b.membrane_edge()), num(b.membrane_thickness),
      num(b.membrane_youngs_modulus), num(b.membrane_density), num(b.membrane_damping),
      num(b.vertex_radius));
}

// The six mold planes, in the order -x, +x, -y, +y, -z, +z, `gap` outside the box.
std::string mold_planes(const std::vector<PlaneState>& planes, const std::string& servo) {
  static const char* labels[6] = {"mold_x_lo", "mold_x_hi", "mold_y_lo",
                                  "mold_y_hi", "mold_z_lo", "mold_z_hi"};
  std::string s;
  for (std::size_t k = 0; k < planes.size(); ++k)
    s += fmt::format(
        "[[walls.plane]]\nlabel = \"{}\"\npoint = {}\nnormal = {}\nmaterial = \"tool\"\n"
        "acts_on = \"membrane\"\n{}\n",
        labels[k], vec(planes[k].point), vec(planes[k].normal), servo);
  return s;
}

std::vector<PlaneState> initial_mold(const BeamConfig& b) {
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

std::string monitor_table(double pressure, double growth_rate) {
  return fmt::format(
      "[effects.beam_monitor]\nmaterial = \"grain\"\npressure = {}\ngrowth_rate = {}\n\n",
      num(pressure), num(growth_rate));
}

// A slight overpressure inside holds the membrane flat on the mold while the grains grow, so the
// enclosed volume stays the mold's (the membrane has no bending stiffness of its own).
std::string inflation(const BeamConfig& b) {
  return fmt::format("[membrane.pressure]\ndp_target = {}\ndp_initial = {}\n\n",
                     num(-b.prepare_inflation), num(-b.prepare_inflation));
}

double output_interval(const BeamConfig& b, double duration) {
  return b.output_interval_time > 0.0 ? b.output_interval_time : duration / 100.0;
}

}  // namespace

std::int64_t StageInfo::end_step(double dt) const {
  return start_step + static_cast<std::int64_t>(std::ceil(duration / dt - 1e-9));
}

StageInfo read_stage_info(const std::string& scene_text, const std::string& source) {
  toml::table t;
  try {
    t = toml::parse(scene_text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: stored scene does not parse: {}", source, e.description()));
  }
  const auto* st = t["stage"].as_table();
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
  return info;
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

std::string prepare_grow_scene(const BeamConfig& b) {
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
  std::string s = run_table(b, duration, output_interval(b, duration));
  s += stage_table(b, "prepare.grow", 0, duration);
  s += materials(b, 0.0, 0.0);
  s += fmt::format("[effects.radius_growth]\nrate = {}\n\n", num(g));
  s += fmt::format("[effects.background_damping]\nrate = {}\n\n",
                   num(auto_rate(b.prepare_damping_rate, b)));
  s += monitor_table(0.0, g);
  s += membrane_table(b);
  s += inflation(b);
  s += mold_planes(initial_mold(b), "");
  s += fmt::format(
      "[particles.random]\ncount = {}\nbox_min = {}\nbox_max = {}\nradius = [{}, {}]\n"
      "material = \"grain\"\n",
      b.particle_count(), vec(lo), vec(hi), num(b.radius_min), num(b.radius_max));
  return s;
}

std::string prepare_relax_scene(const BeamConfig& b, State& state, std::int64_t start_step) {
  // One common factor brings the volume fraction to phi_init exactly (sizes keep their ratios).
  ParticleArrays& p = state.particles;
  double v = 0.0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double phi = v / enclosed_volume(state.membrane.position, state.membrane.triangles);
  const double f = std::cbrt(b.phi_init / phi);
  for (std::size_t i = 0; i < p.size(); ++i) p.set_radius(i, p.radius[i] * f, b.density);
  const double duration = b.prepare_max_relax_time;
  std::string s = run_table(b, state.time + duration, output_interval(b, duration));
  s += stage_table(b, "prepare", start_step, duration);
  s += materials(b, 0.0, 0.0);
  s += fmt::format("[effects.background_damping]\nrate = {}\n\n",
                   num(auto_rate(b.prepare_damping_rate, b)));
  s += monitor_table(0.0, 0.0);
  s += membrane_table(b);
  s += inflation(b);
  s += mold_planes(state.planes, "");
  return s;
}

std::string jam_scene(const BeamConfig& b, const State& packing) {
  const double duration = b.ramp_time + b.jam_max_hold_time;
  std::string s = run_table(b, packing.time + duration, output_interval(b, duration));
  s += stage_table(b, "jam", packing.step, duration);
  s += materials(b, b.mu_init, b.membrane_friction);
  s += fmt::format("[effects.background_damping]\nrate = {}\n\n",
                   num(auto_rate(b.jam_damping_rate, b)));
  s += monitor_table(b.dp_target, 0.0);
  s += membrane_table(b);
  s += fmt::format(
      "[membrane.pressure]\ndp_target = {}\ndp_initial = 0.0\nstart_time = {}\n"
      "ramp_time = {}\n\n",
      num(b.dp_target), num(packing.time), num(b.ramp_time));
  // Mold servo: a small contact load keeps each plane on its face (the beam stays cuboid); the
  // gain gives full speed when contact is lost; the speed limit lets a face travel a tenth of
  // the beam's size within the servo time.
  const double p_mold =
      b.mold_contact_pressure > 0.0 ? b.mold_contact_pressure : 0.01 * b.dp_target;
  const double t_servo = b.mold_servo_time > 0.0
                             ? b.mold_servo_time
                             : std::max(20.0 * grain_contact_time(b), b.ramp_time / 20.0);
  std::string walls;
  const double area[3] = {b.depth * b.height, b.length * b.height, b.length * b.depth};
  const double extent[3] = {b.length, b.depth, b.height};
  static const char* labels[6] = {"mold_x_lo", "mold_x_hi", "mold_y_lo",
                                  "mold_y_hi", "mold_z_lo", "mold_z_hi"};
  for (std::size_t k = 0; k < packing.planes.size(); ++k) {
    const double target = p_mold * area[k / 2];
    const double max_speed = 0.1 * extent[k / 2] / t_servo;
    walls += fmt::format(
        "[[walls.plane]]\nlabel = \"{}\"\npoint = {}\nnormal = {}\nmaterial = \"tool\"\n"
        "acts_on = \"membrane\"\n[walls.plane.servo]\ntarget_force = {}\ngain = {}\n"
        "max_speed = {}\n\n",
        labels[k], vec(packing.planes[k].point), vec(packing.planes[k].normal), num(target),
        num(max_speed / target), num(max_speed));
  }
  return s + walls;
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

}  // namespace

std::string bend_relax_scene(const BeamConfig& b, State& state) {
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
  std::string s = run_table(b, state.time + duration, output_interval(b, duration));
  s += stage_table(b, "bend.relax", state.step, duration);
  s += materials(b, b.mu_p, b.membrane_friction);
  s += fmt::format("[effects.background_damping]\nrate = {}\n\n",
                   num(auto_rate(b.jam_damping_rate, b)));
  s += monitor_table(b.dp_target, 0.0);
  s += membrane_table(b);
  s += fmt::format("[membrane.pressure]\ndp_target = {}\ndp_initial = {}\n\n", num(b.dp_target),
                   num(b.dp_target));
  return s;
}

std::string bend_scene(const BeamConfig& b, State& state) {
  // The relaxed beam: extents of the membrane vertex centres.
  const MembraneState& m = state.membrane;
  if (m.size() == 0)
    throw InputError(fmt::format("{}: the relaxed beam has no membrane", b.source));
  Vec3 lo = m.position[0], hi = m.position[0];
  for (const Vec3& x : m.position) {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const double len = hi.x - lo.x, dep = hi.y - lo.y, hei = hi.z - lo.z;
  if (!(len > 0.0 && dep > 0.0 && hei > 0.0))
    throw InputError(fmt::format("{}: the relaxed beam has collapsed", b.source));
  const std::vector<std::uint32_t> defl = deflection_vertices(b);
  double z_ref = 0.0;
  for (std::uint32_t v : defl) z_ref += m.position[v].z;
  z_ref /= static_cast<double>(defl.size());

  // Rods along y at x_lo + x_k L', each as low as it can be without overlapping a vertex sphere:
  // axis z = max over vertices with |dx| < R + r_v of z_v + sqrt((R + r_v)^2 - dx^2).
  const double speed = b.rod_speed * b.speed_up;
  const double reach = b.rod_radius + b.vertex_radius;
  state.cylinders.assign(2, CylinderState{});
  state.cylinder_history.clear();
  const double fr[2] = {b.rod_position_1, b.rod_position_2};
  for (int k = 0; k < 2; ++k) {
    const double x = lo.x + fr[k] * len;
    double z = hi.z + reach;  // no vertex within reach in x: cannot happen on a closed membrane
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
    // With a loading ramp the rods start at rest (the ramp sets their velocity, docs/stages.md).
    state.cylinders[k].velocity = {0.0, 0.0, b.loading_ramp_time > 0.0 ? 0.0 : -speed};
  }
  const double eps_rate = speed * 108.0 * hei / (23.0 * len * len);
  // Rod travel needed for epsilon_max if the beam followed the rods (cyclic: plus down to
  // cyclic_epsilon and back); allow three times that, plus the half ramp the rods lag behind.
  const double path = b.epsilon_max + (b.cyclic ? 2.0 * b.cyclic_epsilon : 0.0);
  const double duration = 3.0 * path / eps_rate + 0.5 * b.loading_ramp_time;
  const double frame = b.output_strain / eps_rate;

  std::string s = run_table(b, state.time + duration, frame);
  s += stage_table(b, "bend", state.step, duration);
  s += materials(b, b.mu_p, b.membrane_friction);
  if (b.bend_damping_rate > 0.0)
    s += fmt::format("[effects.background_damping]\nrate = {}\n\n", num(b.bend_damping_rate));
  std::string ids;
  for (std::size_t k = 0; k < defl.size(); ++k) ids += (k ? ", " : "") + std::to_string(defl[k]);
  s += fmt::format(
      "[effects.beam_monitor]\nmaterial = \"grain\"\npressure = {}\nlength = {}\nheight = {}\n"
      "depth = {}\nreference_z = {}\ndeflection_vertex_count = {}\ndeflection_vertices = [{}]\n\n",
      num(b.dp_target), num(len), num(hei), num(dep), num(z_ref), defl.size(), ids);
  s += membrane_table(b);
  s += fmt::format("[membrane.pressure]\ndp_target = {}\ndp_initial = {}\n\n", num(b.dp_target),
                   num(b.dp_target));
  for (int k = 0; k < 2; ++k)
    s += fmt::format(
        "[[walls.cylinder]]\nlabel = \"rod_{}\"\npoint = {}\naxis = [0.0, 1.0, 0.0]\nradius = {}\n"
        "velocity = {}\nmaterial = \"tool\"\nacts_on = \"membrane\"\n{}\n",
        k + 1, vec(state.cylinders[k].point), num(b.rod_radius), vec(Vec3{0.0, 0.0, -speed}),
        b.loading_ramp_time > 0.0
            ? fmt::format("velocity_ramp_start = {}\nvelocity_ramp_time = {}\n", num(state.time),
                          num(b.loading_ramp_time))
            : std::string());
  return s;
}

}  // namespace granbeam
