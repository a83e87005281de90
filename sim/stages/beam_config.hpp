#pragma once
// The beam description read by granbeam-prepare, -jam and -bend (docs/beam-format.md): geometry,
// grains, membrane, the three stages' protocol parameters. Every key has a unit and the default
// of docs/physics.md; unknown keys and implausible values are rejected naming key and file.
#include <cstdint>
#include <string>

#include "sim/core/key_rules.hpp"

namespace granbeam {

struct BeamConfig {
  std::string source;  // file name
  std::string text;    // the TOML text it was read from (stored with every stage's output)

  // [beam] (docs/physics.md, "Coordinates and geometry"): x along L, y across d, z along h.
  double length = 0.40, height = 0.04, depth = 0.08;  // m

  // [grains] (docs/physics.md, "Particles")
  std::int64_t count = 0;        // 0: chosen so that the final mean radius is mean_radius
  double mean_radius = 2.35e-3;  // m, target final mean radius (used when count = 0)
  double radius_min = 1.66e-3, radius_max = 1.84e-3;  // m, initial radii (uniform)
  double phi_init = 0.5;
  double youngs_modulus = 1.0e8, poisson_ratio = 0.245, dissipation_A = 7.0e-6;  // Pa, -, s
  double density = 2000.0;                                                       // kg/m^3
  double mu_init = 0.3, mu_p = 0.3, tangential_damping = 0.3;
  double tangential_stiffness_factor = 2.0;

  // [membrane] (docs/physics.md, "Membrane")
  double membrane_youngs_modulus = rules::MembraneDefaults{}.youngs_modulus;  // Pa
  double membrane_thickness = rules::MembraneDefaults{}.thickness;            // m
  double membrane_poisson_ratio = 1.0 / 3.0;
  double membrane_density = rules::MembraneDefaults{}.density;  // kg/m^3
  double membrane_damping = rules::MembraneDefaults{}.damping, membrane_friction = 1.2;
  double edge_length = 0.0;  // m; 0: the final mean grain radius
  double vertex_radius = rules::MembraneDefaults{}.vertex_radius;  // m

  // [tools]: mold planes and rods (rigid, frictionless)
  double tool_youngs_modulus = 2.0e11, tool_poisson_ratio = 0.3;

  // [prepare] (docs/physics.md, "Preparation protocol", steps 1-2)
  double growth_factor = 1.0e-4;        // g t_c
  double prepare_damping_rate = 0.0;    // 1/s; 0: 0.02 / t_c
  double prepare_speed = 1.0e-3;        // m/s, rms grain speed below which relaxation ends
  double prepare_max_relax_time = 1.0;  // s
  double prepare_inflation = 100.0;     // Pa, overpressure that keeps the membrane on the mold

  // [jam] (step 3)
  double dp_target = 9.0e4;            // Pa
  double ramp_time = 0.05;             // s
  double mold_contact_pressure = 0.0;  // Pa, servo target of the mold on the membrane; 0: dp/100
  double mold_servo_time = 0.0;        // s, servo response time; 0: 20 t_c
  double jam_damping_rate = 0.0;       // 1/s; 0: 0.02 / t_c
  double jam_speed = 1.0e-4;           // m/s, rms speed threshold (quasi-static)
  double jam_force_balance = 1.0e-2;   // mean |F_i| / (dp pi R_mean^2) threshold
  double jam_max_hold_time = 0.5;      // s

  // [bend] (step 4, "Speeding up quasi-static loading")
  double rod_radius = 5.0e-3;      // m
  double rod_speed = 2.0e-4;       // m/s (paper)
  double speed_up = 1.0;           // loading speed-up factor s
  double loading_ramp_time = 0.1;  // s, rods accelerate from rest to full speed; 0: sudden start
  double rod_position_1 = 1.0 / 3.0, rod_position_2 = 2.0 / 3.0;  // fractions of L
  double support_band = 0.0;                                      // m; 0: L/40
  double deflection_band = 0.0;                                   // m; 0: L/40
  double epsilon_max = 0.08;
  double output_strain = 1.0e-4;    // strain between output frames (observables)
  double snapshot_strain = 2.5e-3;  // strain between contact snapshots (a multiple of the above)
  bool cyclic = false;              // unload at cyclic_epsilon, reload to epsilon_max
  double cyclic_epsilon = 2.0e-3;
  // Cyclic reversals: the rods' velocity goes from -v to +v (and back) over reversal_time with
  // the loading ramp's cycloidal profile; < 0: loading_ramp_time. The unloading turns back into
  // reloading when the rod force would have fallen to cyclic_reload_force x the force at the top.
  double reversal_time = -1.0;       // s
  double cyclic_reload_force = 0.1;  // fraction of the turning force
  double reversal_ramp() const { return reversal_time >= 0.0 ? reversal_time : loading_ramp_time; }
  double bend_damping_rate = 0.0;  // 1/s
  double inertial_number_warning = 1.0e-3;
  // Relaxation before loading (mold removed, supports fixed, rods not yet placed).
  double bend_relax_speed = 0.0;          // m/s, rms grain speed threshold; 0: jam_speed
  double bend_relax_force_balance = 0.0;  // force balance threshold; 0: jam_force_balance
  double bend_max_relax_time = 0.1;       // s

  // [run]
  double dt_factor = 0.02;  // dt = dt_factor min(T_R, t_c)
  std::uint64_t seed = 1;
  double output_interval_time = 0.0;  // s between frames in prepare and jam; 0: 100 frames

  // Derived
  std::int64_t particle_count() const;  // count, or from mean_radius and phi_init
  // Thresholds of the bend relaxation (0: the jam's).
  double relax_speed() const { return bend_relax_speed > 0.0 ? bend_relax_speed : jam_speed; }
  double relax_force_balance() const {
    return bend_relax_force_balance > 0.0 ? bend_relax_force_balance : jam_force_balance;
  }
  double initial_mean_radius() const { return 0.5 * (radius_min + radius_max); }
  double final_mean_radius() const;  // from particle_count and phi_init
  double membrane_edge() const { return edge_length > 0.0 ? edge_length : final_mean_radius(); }
  double support_width() const { return support_band > 0.0 ? support_band : length / 40.0; }
  double deflection_width() const {
    return deflection_band > 0.0 ? deflection_band : length / 40.0;
  }
};

BeamConfig read_beam_config_file(const std::string& path);
BeamConfig read_beam_config_text(const std::string& text, const std::string& source);

}  // namespace granbeam
