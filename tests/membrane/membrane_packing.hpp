#pragma once
// A small dense packing of E_p = 100 MPa grains (jittered simple-cubic lattice, touching) inside
// a membrane that fits it, as scene TOML; optional mold of six servo planes on the membrane.
#include <fmt/format.h>

#include <random>
#include <string>

namespace granbeam::membrane_test {

struct PackingOptions {
  int nx = 6, ny = 3, nz = 3;
  double radius = 2.35e-3;      // m, mean
  double dp_target = 1.8e5;     // Pa
  double ramp_time = 5.0e-3;    // s
  double duration = 0.05;       // s
  double damping_rate = 100.0;  // 1/s background damping of the grains
  bool mold = false;
  double servo_force = 0.2;  // N
};

inline std::string packing_scene(const PackingOptions& o) {
  const double a = 2.0 * o.radius * 1.02;  // lattice spacing: largest grain diameter
  const double lx = o.nx * a, ly = o.ny * a, lz = o.nz * a;
  std::string s = fmt::format(R"(
[run]
duration = {}
dt = "auto"
[materials.grain]
youngs_modulus = 1.0e8
[materials.membrane]
youngs_modulus = 1.0e7
poisson_ratio = 0.49
friction = 1.2
[materials.steel]
youngs_modulus = 2.0e11
poisson_ratio = 0.3
dissipation_A = 0.0
friction = 0.0
[[interactions]]
materials = ["grain", "membrane"]
friction = 1.2
[effects.contacts]
[effects.background_damping]
rate = {}
[membrane]
lo = [0.0, 0.0, 0.0]
hi = [{:.17g}, {:.17g}, {:.17g}]
material = "membrane"
[membrane.pressure]
dp_target = {}
ramp_time = {}
)",
                              o.duration, o.damping_rate, lx, ly, lz, o.dp_target, o.ramp_time);
  std::mt19937_64 gen(17);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  for (int i = 0; i < o.nx; ++i)
    for (int j = 0; j < o.ny; ++j)
      for (int k = 0; k < o.nz; ++k) {
        const double r = o.radius * (1.0 + 0.02 * jitter(gen));
        const double slack = 0.5 * a - r;
        s += fmt::format(
            "[[particles]]\nposition = [{:.17g}, {:.17g}, {:.17g}]\nradius = {:.17g}\nmaterial = "
            "\"grain\"\n",
            (i + 0.5) * a + slack * jitter(gen), (j + 0.5) * a + slack * jitter(gen),
            (k + 0.5) * a + slack * jitter(gen), r);
      }
  if (o.mold) {
    const double rv = 3.0e-4;  // vertex radius: planes touch the flat membrane faces
    const double p[6][6] = {{-rv, 0, 0, 1, 0, 0}, {lx + rv, 0, 0, -1, 0, 0},
                            {0, -rv, 0, 0, 1, 0}, {0, ly + rv, 0, 0, -1, 0},
                            {0, 0, -rv, 0, 0, 1}, {0, 0, lz + rv, 0, 0, -1}};
    for (const auto& q : p)
      s += fmt::format(R"(
[[walls.plane]]
point = [{:.17g}, {:.17g}, {:.17g}]
normal = [{}, {}, {}]
material = "steel"
acts_on = "membrane"
[walls.plane.servo]
target_force = {}
gain = 0.25
max_speed = 0.05
)",
                       q[0], q[1], q[2], q[3], q[4], q[5], o.servo_force);
  }
  return s;
}

}  // namespace granbeam::membrane_test
