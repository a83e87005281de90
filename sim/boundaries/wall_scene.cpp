#include "sim/boundaries/wall_scene.hpp"

#include <set>

#include <fmt/format.h>

#include "sim/contact/contact_scene.hpp"
#include "sim/core/error.hpp"
#include "sim/core/key_rules.hpp"

namespace granbeam {

namespace {

Vec3 unit_vector(const ConfigTable& t, const std::string& key) {
  const Vec3 v = t.vec3(key);
  const double n = norm(v);
  if (!(n > 0.0)) t.fail(key, "must be a non-zero vector");
  return v * (1.0 / n);
}

PlaneSpec read_plane(const ConfigTable& t, const MaterialTable& mats, std::size_t index,
                     PlaneState& ps) {
  PlaneSpec sp;
  sp.label = t.string("label", fmt::format("plane_{}", index));
  sp.material = material_index(mats, t, "material");
  sp.acts_on = read_wall_targets(t);
  ps.point = t.vec3("point");
  ps.normal = unit_vector(t, "normal");
  ps.velocity = t.vec3("velocity", {});
  sp.motion = ps.velocity == Vec3{} ? WallMotion::Fixed : WallMotion::Prescribed;
  if (auto servo = t.table("servo")) {
    if (t.has("velocity"))
      t.problem("servo", "a servo plane cannot also have a prescribed velocity",
                {t.key_path("velocity")});
    sp.motion = WallMotion::Servo;
    sp.servo_target_force = servo->number("target_force", 0.0, 1.0e9, "N");
    sp.servo_gain = servo->number("gain", 0.0, 1.0e6, "m/(s N)");
    sp.servo_max_speed = servo->number("max_speed", 0.0, 1.0e3, "m/s");
  }
  return sp;
}

CylinderSpec read_cylinder(const ConfigTable& t, const MaterialTable& mats, std::size_t index,
                           CylinderState& cs) {
  CylinderSpec sp;
  sp.label = t.string("label", fmt::format("cylinder_{}", index));
  sp.material = material_index(mats, t, "material");
  sp.radius = t.number("radius", rules::kCylinderRadius.lo, rules::kCylinderRadius.hi,
                       rules::kCylinderRadius.unit);
  sp.acts_on = read_wall_targets(t);
  sp.length = t.number("length", 0.0, 0.0, 1.0e3, "m");
  const std::string side = t.string("side", "outside");
  if (side != "inside" && side != "outside")
    t.problem("side", "expected \"inside\" or \"outside\"");
  sp.inside = side == "inside";
  if (sp.inside && sp.length > 0.0)
    t.problem("length", "a container cylinder (side = \"inside\") is always infinite",
              {t.key_path("side")});
  cs.point = t.vec3("point");
  cs.axis = unit_vector(t, "axis");
  cs.velocity = t.vec3("velocity", {});
  sp.ramp_time = t.number("velocity_ramp_time", 0.0, rules::kRampTime);
  sp.ramp_start = t.number("velocity_ramp_start", 0.0, 0.0, 1.0e9, "s");
  if (t.has("velocity_ramp_start") && !(sp.ramp_time > 0.0))
    t.problem("velocity_ramp_start", "needs velocity_ramp_time > 0",
              {t.key_path("velocity_ramp_time")});
  if (sp.ramp_time > 0.0) {
    // The velocity key is the ramp's final velocity; the rod is at rest before the ramp.
    sp.ramp_velocity = cs.velocity;
    cs.velocity = Vec3{};
  }
  return sp;
}

}  // namespace

WallTargets read_wall_targets(const ConfigTable& wall) {
  WallTargets w;
  const std::string on = wall.string("acts_on", "particles");
  if (on != "particles" && on != "membrane" && on != "both")
    wall.fail("acts_on", "expected \"particles\", \"membrane\" or \"both\"");
  w.particles = on != "membrane";
  w.membrane = on != "particles";
  return w;
}

SceneWalls read_walls(const ConfigTable& root, const MaterialTable& mats, State& state,
                      const State* restored, const std::string& source) {
  SceneWalls walls;
  const std::vector<PlaneState> restored_planes =
      restored ? restored->planes : std::vector<PlaneState>{};
  const std::vector<CylinderState> restored_cylinders =
      restored ? restored->cylinders : std::vector<CylinderState>{};
  state.planes.clear();
  state.cylinders.clear();
  if (auto w = root.table("walls")) {
    for (const ConfigTable& t : w->table_array("plane")) {
      PlaneState ps;
      walls.planes.push_back(read_plane(t, mats, walls.planes.size(), ps));
      state.planes.push_back(ps);
    }
    for (const ConfigTable& t : w->table_array("cylinder")) {
      CylinderState cs;
      walls.cylinders.push_back(read_cylinder(t, mats, walls.cylinders.size(), cs));
      state.cylinders.push_back(cs);
    }
  }
  if (restored && (state.planes.size() != restored_planes.size() ||
                   state.cylinders.size() != restored_cylinders.size()))
    throw InputError(
        fmt::format("{}: the checkpoint has {} planes and {} cylinders, the config {} and {}",
                    source, restored_planes.size(), restored_cylinders.size(), state.planes.size(),
                    state.cylinders.size()));
  if (restored) {
    state.planes = restored_planes;
    state.cylinders = restored_cylinders;
  }
  return walls;
}

void check_wall_labels(const SceneWalls& walls, const std::string& source) {
  std::set<std::string> labels;
  auto check = [&](const std::string& label) {
    if (!labels.insert(label).second || label.find('/') != std::string::npos)
      throw InputError(
          fmt::format("{}: wall label '{}' is repeated or contains '/'", source, label));
  };
  for (const auto& sp : walls.planes) check(sp.label);
  for (const auto& sp : walls.cylinders) check(sp.label);
}

}  // namespace granbeam
