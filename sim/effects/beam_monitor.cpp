#include "sim/effects/beam_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/membrane/membrane_geometry.hpp"

namespace granbeam {

GrainContactSummary grain_contacts(const ParticleArrays& p, double rho_factor) {
  GrainContactSummary out;
  const std::size_t n = p.size();
  if (n < 2) return out;
  double r_max = 0.0;
  Vec3 lo = p.position[0];
  for (std::size_t i = 0; i < n; ++i) {
    r_max = std::max(r_max, p.radius[i]);
    lo.x = std::min(lo.x, p.position[i].x);
    lo.y = std::min(lo.y, p.position[i].y);
    lo.z = std::min(lo.z, p.position[i].z);
  }
  // Cells of side 2 r_max: every contact partner is in one of the 27 surrounding cells.
  const double cell = 2.0 * r_max;
  auto coord = [&](double x, double o) { return static_cast<std::int64_t>((x - o) / cell); };
  auto key = [](std::int64_t a, std::int64_t b, std::int64_t c) {
    return (static_cast<std::uint64_t>(a) << 42) | (static_cast<std::uint64_t>(b) << 21) |
           static_cast<std::uint64_t>(c);
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cells(n);
  for (std::size_t i = 0; i < n; ++i)
    cells[i] = {key(coord(p.position[i].x, lo.x), coord(p.position[i].y, lo.y),
                    coord(p.position[i].z, lo.z)),
                static_cast<std::uint32_t>(i)};
  std::sort(cells.begin(), cells.end());
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t cx = coord(p.position[i].x, lo.x), cy = coord(p.position[i].y, lo.y),
                       cz = coord(p.position[i].z, lo.z);
    for (std::int64_t a = cx - 1; a <= cx + 1; ++a)
      for (std::int64_t b = cy - 1; b <= cy + 1; ++b)
        for (std::int64_t c = cz - 1; c <= cz + 1; ++c) {
          if (a < 0 || b < 0 || c < 0) continue;
          const std::uint64_t k = key(a, b, c);
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(k, 0u));
          for (; it != cells.end() && it->first == k; ++it) {
            const std::uint32_t j = it->second;
            if (j <= i) continue;
            const double d = norm(p.position[i] - p.position[j]);
            const double xi = p.radius[i] + p.radius[j] - d;
            if (xi <= 0.0) continue;
            ++out.contacts;
            const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
            out.virial += rho_factor * std::sqrt(r_eff) * xi * std::sqrt(xi) * d;
          }
        }
  }
  return out;
}

BeamMeasures measure_beam(const State& s, const BeamMonitorSettings& st, bool contacts) {
  BeamMeasures m;
  const ParticleArrays& p = s.particles;
  const MembraneState& mem = s.membrane;
  const double n = static_cast<double>(p.size());
  double v_grains = 0.0, mass = 0.0, ke2 = 0.0, r_mean = 0.0, f_abs = 0.0, rho = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    v_grains += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
    mass += p.mass[i];
    ke2 += p.mass[i] * norm2(p.velocity[i]);
    r_mean += p.radius[i];
    f_abs += norm(p.force[i]);
  }
  r_mean /= n;
  rho = mass / v_grains;
  m.rms_speed = std::sqrt(ke2 / mass);
  const double volume = mem.size() ? enclosed_volume(mem.position, mem.triangles) : 0.0;
  if (volume > 0.0) m.volume_fraction = v_grains / volume;
  if (contacts) {
    const GrainContactSummary c = grain_contacts(p, st.grain_rho_factor);
    m.coordination_number = 2.0 * static_cast<double>(c.contacts) / n;
    if (volume > 0.0) m.packing_pressure = c.virial / (3.0 * volume);
  }
  if (mem.size()) {
    Vec3 lo = mem.position[0], hi = mem.position[0];
    for (const Vec3& x : mem.position) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    m.dims[0] = hi.x - lo.x;
    m.dims[1] = hi.y - lo.y;
    m.dims[2] = hi.z - lo.z;
  }
  // Mold: normal load of each plane over the area of the face it holds.
  if (!s.planes.empty() && m.dims[0] > 0.0) {
    double sum = 0.0;
    for (const PlaneState& w : s.planes) {
      const double area = std::abs(w.normal.x) > 0.5   ? m.dims[1] * m.dims[2]
                          : std::abs(w.normal.y) > 0.5 ? m.dims[0] * m.dims[2]
                                                       : m.dims[0] * m.dims[1];
      sum += -dot(w.force, w.normal) / area;
    }
    m.mold_pressure = sum / static_cast<double>(s.planes.size());
  }
  // Strain rate: growth, the fastest mold plane relative to its face distance, the rods.
  m.strain_rate = st.growth_rate;
  for (const PlaneState& w : s.planes) {
    const double extent = std::abs(w.normal.x) > 0.5   ? m.dims[0]
                          : std::abs(w.normal.y) > 0.5 ? m.dims[1]
                                                       : m.dims[2];
    if (extent > 0.0) m.strain_rate = std::max(m.strain_rate, norm(w.velocity) / extent);
  }
  for (const CylinderState& c : s.cylinders) {
    m.rod_force += c.force.z;
    if (st.length > 0.0)
      m.strain_rate = std::max(m.strain_rate, std::abs(c.velocity.z) * 108.0 * st.height /
                                                  (23.0 * st.length * st.length));
  }
  if (!st.deflection_vertices.empty()) {
    double z = 0.0;
    for (std::uint32_t v : st.deflection_vertices) z += mem.position[v].z;
    z /= static_cast<double>(st.deflection_vertices.size());
    m.deflection = st.reference_z - z;
    m.sigma = m.rod_force * st.length / (st.height * st.height * st.depth);
    m.epsilon = m.deflection * 108.0 * st.height / (23.0 * st.length * st.length);
  }
  if (st.pressure > 0.0) {
    m.force_balance = f_abs / n / (st.pressure * std::numbers::pi * r_mean * r_mean);
    m.inertial_number = m.strain_rate * 2.0 * r_mean * std::sqrt(rho / st.pressure);
  }
  return m;
}

double confining_pressure(const State& s, const std::vector<const ContactReport*>& reports) {
  if (s.membrane.size() == 0) return 0.0;
  const double volume = enclosed_volume(s.membrane.position, s.membrane.triangles);
  double trace = 0.0;
  for (const ContactReport* r : reports) trace += r->love_weber_trace(s);
  return volume > 0.0 ? -trace / (3.0 * volume) : 0.0;
}

void BeamMonitor::attach(const EffectList& effects) {
  reports_.clear();
  for (const auto& e : effects)
    if (const auto* r = dynamic_cast<const ContactReport*>(e.get())) reports_.push_back(r);
}

std::vector<Observable> BeamMonitor::observables(const State& s) const {
  const BeamMeasures m = measure_beam(s, settings_, true);
  std::vector<Observable> out{{"volume_fraction", "1", {m.volume_fraction}},
                              {"coordination_number", "1", {m.coordination_number}},
                              {"packing_pressure", "Pa", {m.packing_pressure}},
                              {"rms_speed", "m s-1", {m.rms_speed}},
                              {"strain_rate", "s-1", {m.strain_rate}},
                              {"beam_dimensions", "m", {m.dims[0], m.dims[1], m.dims[2]}}};
  if (!reports_.empty())
    out.push_back({"confining_pressure", "Pa", {confining_pressure(s, reports_)}});
  if (!s.planes.empty()) out.push_back({"mold_pressure", "Pa", {m.mold_pressure}});
  if (settings_.pressure > 0.0) {
    out.push_back({"force_balance", "1", {m.force_balance}});
    out.push_back({"inertial_number", "1", {m.inertial_number}});
  }
  if (!settings_.deflection_vertices.empty()) {
    out.push_back({"rod_force", "N", {m.rod_force}});
    out.push_back({"deflection", "m", {m.deflection}});
    out.push_back({"sigma", "Pa", {m.sigma}});
    out.push_back({"epsilon", "1", {m.epsilon}});
    // +1 while the rods move down (loading), -1 while they move up (cyclic unloading).
    if (!s.cylinders.empty())
      out.push_back({"loading_direction", "1", {s.cylinders[0].velocity.z > 0.0 ? -1.0 : 1.0}});
  }
  return out;
}

}  // namespace granbeam
