#include "sim/membrane/membrane_scene.hpp"

#include <cmath>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"
#include "sim/core/key_rules.hpp"
#include "sim/membrane/membrane_edge_springs.hpp"
#include "sim/membrane/membrane_mesh.hpp"

namespace granbeam {

std::optional<MembraneSettings> read_membrane(const ConfigTable& root, const MaterialTable& mats,
                                              State& state) {
  auto t = root.table("membrane");
  if (!t) return std::nullopt;
  MembraneSettings ms;
  // Box: lo/hi or centre/size.
  Vec3 lo, hi;
  if (t->has("lo") || t->has("hi")) {
    if (t->has("centre") || t->has("size"))
      t->fail("centre", "give either lo/hi or centre/size, not both");
    lo = t->vec3("lo");
    hi = t->vec3("hi");
  } else {
    const Vec3 c = t->vec3("centre"), size = t->vec3("size");
    lo = c - size * 0.5;
    hi = c + size * 0.5;
  }
  if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z))
    t->fail(t->has("hi") ? "hi" : "size",
            "the membrane box must have positive size along x, y and z");
  double r_mean = 0.0;
  for (double r : state.particles.radius) r_mean += r;
  r_mean /= std::max<double>(1.0, static_cast<double>(state.particles.size()));
  const double edge = t->number("edge_length", r_mean, rules::kMembraneEdgeLength);
  const rules::MembraneDefaults d;
  const double thickness = t->number("thickness", d.thickness, rules::kMembraneThickness);
  const double youngs = t->number("youngs_modulus", d.youngs_modulus, rules::kYoungsModulus);
  const double density = t->number("density", d.density, rules::kDensity);
  ms.damping = t->number("damping", d.damping, rules::kMembraneDamping);
  ms.vertex_radius = t->number("vertex_radius", d.vertex_radius, rules::kVertexRadius);
  {
    const std::string name = t->string("material", "membrane");
    ms.material = mats.index_of(name);
    if (ms.material < 0)
      t->fail("material", fmt::format("unknown material '{}' (define [materials.{}])", name, name));
  }
  check_edge_length(*t, edge, hi - lo, {});
  {
    // Vertices of the mesh (about one per sqrt(3)/2 edge^2 of surface) times what each holds
    // (state, edges, triangles, contact buffers, frames): refused before the mesh is built.
    const Vec3 d = hi - lo;
    const double area = 2.0 * (d.x * d.y + d.y * d.z + d.z * d.x);
    const double vertices = area / (0.5 * std::sqrt(3.0) * edge * edge);
    constexpr double kBytesPerVertex = 2048.0;
    check_memory_estimate(vertices * kBytesPerVertex,
                          fmt::format("{}: [membrane] with edge_length = {} m ({:.3g} vertices)",
                                      t->source(), edge, vertices));
  }
  MembraneState m = membrane_from_mesh(cuboid_mesh(lo, hi, edge), youngs, thickness, density);
  for (const ConfigTable& f : t->table_array("fixed")) {
    const Vec3 a = f.vec3("box_min"), b = f.vec3("box_max");
    if (fix_vertices_in_box(m, a, b) == 0)
      f.fail("box_min", "the region [box_min, box_max] contains no free membrane vertex");
  }
  if (auto p = t->table("pressure")) {
    PressureRamp r;
    r.dp_target = p->number("dp_target", -1.0e8, 1.0e8, "Pa");
    r.dp_initial = p->number("dp_initial", 0.0, -1.0e8, 1.0e8, "Pa");
    r.start_time = p->number("start_time", 0.0, 0.0, 1.0e6, "s");
    r.ramp_time = p->number("ramp_time", 0.0, 0.0, 1.0e6, "s");
    ms.pressure = r;
  }
  if (state.membrane.size() == 0) {
    state.membrane = std::move(m);
  } else if (state.membrane.size() != m.size() || state.membrane.triangles != m.triangles) {
    throw InputError(
        fmt::format("{}: the restored membrane has {} vertices and {} triangles, the "
                    "config's [membrane] {} and {}",
                    t->source(), state.membrane.size(), state.membrane.triangle_count(), m.size(),
                    m.triangle_count()));
  }
  return ms;
}

void check_edge_length(const ConfigTable& t, double edge, const Vec3& box,
                       std::initializer_list<std::string> given) {
  const double smallest = std::min({box.x, box.y, box.z});
  if (edge > 0.5 * smallest)
    t.problem("edge_length",
              fmt::format("{} m exceeds half the membrane box's smallest side {} m (the mesh has "
                          "at least two rows of triangles across it)",
                          edge, smallest),
              given);
}

void finish_wall_targets(std::vector<PlaneSpec>& planes, std::vector<CylinderSpec>& cylinders,
                         const std::optional<MembraneSettings>& membrane,
                         const std::string& source) {
  auto finish = [&](WallTargets& w, const std::string& label) {
    if (!w.membrane) return;
    if (!membrane)
      throw InputError(fmt::format(
          "{}: wall '{}' acts on the membrane but the scene has no [membrane]", source, label));
    w.vertex_radius = membrane->vertex_radius;
    w.membrane_material = membrane->material;
  };
  for (PlaneSpec& p : planes) finish(p.acts_on, p.label);
  for (CylinderSpec& c : cylinders) finish(c.acts_on, c.label);
}

void add_membrane_effects(EffectList& effects, const MembraneSettings& membrane) {
  effects.push_back(std::make_unique<MembraneEdgeSprings>(membrane.damping));
  if (membrane.pressure) effects.push_back(std::make_unique<MembranePressure>(*membrane.pressure));
}

}  // namespace granbeam
