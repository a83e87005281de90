#pragma once
// Measurements of a beam stage (docs/stages.md), written as observables at every output frame:
// four-point bending load and strain (docs/physics.md, "Four-point bending formulas"), volume
// fraction from the membrane's enclosed volume, coordination number, inertial number and the
// quasi-static criteria. Adds no force: a scene without [effects.beam_monitor] is unchanged.
#include <cstdint>
#include <vector>

#include "sim/contact/contact_report.hpp"
#include "sim/engine/effect.hpp"

namespace granbeam {

struct BeamMonitorSettings {
  double length = 0.0, height = 0.0, depth = 0.0;  // m, the L, h, d of sigma and epsilon
  double reference_z = 0.0;                        // m, mean z of the deflection band at dz = 0
  std::vector<std::uint32_t> deflection_vertices;  // bottom-face membrane vertices around L/2
  double pressure = 0.0;          // Pa, confining pressure for I and the force balance (0: none)
  double growth_rate = 0.0;       // 1/s, radius growth rate (a strain rate for I)
  double grain_rho_factor = 0.0;  // Pa: (4/3) E* of a grain pair, F_n = factor sqrt(R_eff) xi^1.5
};

// Particle-particle contacts (overlap > 0) found with a cell grid.
struct GrainContactSummary {
  std::size_t contacts = 0;
  double virial = 0.0;  // N m, sum of elastic normal force times centre distance
};
GrainContactSummary grain_contacts(const ParticleArrays& p, double rho_factor);

// The quantities of one frame.
struct BeamMeasures {
  double rod_force = 0.0;   // N, total z force on the rods
  double deflection = 0.0;  // m, reference_z - mean z of the deflection band
  double sigma = 0.0;       // Pa, F L / (h^2 d)
  double epsilon = 0.0;     // dz 108 h / (23 L^2)
  double volume_fraction = 0.0;
  double coordination_number = 0.0;  // 2 contacts / N
  double packing_pressure = 0.0;     // Pa, virial / (3 V)
  double rms_speed = 0.0;            // m/s, sqrt(2 KE_trans / M)
  double force_balance = 0.0;        // mean |F_i| / (p pi R_mean^2)
  double strain_rate = 0.0;          // 1/s
  double inertial_number = 0.0;      // strain_rate d_mean sqrt(rho / p)
  double mold_pressure = 0.0;        // Pa, mean normal load of the mold planes per face area
  double dims[3] = {0.0, 0.0, 0.0};  // m, extents of the membrane along x, y, z
};
BeamMeasures measure_beam(const State& s, const BeamMonitorSettings& settings, bool contacts);

// Confining pressure -trace(sigma)/3 of the Love-Weber stress sigma = (1/V) sum over all grain
// contacts c (grain-grain, grain-membrane, grain-wall) and their grains i of f_c (x) (x_c - x_i),
// V the membrane's enclosed volume, from the contact effects' last force evaluation.
double confining_pressure(const State& s, const std::vector<const ContactReport*>& reports);

class BeamMonitor final : public Effect {
 public:
  explicit BeamMonitor(BeamMonitorSettings settings) : settings_(std::move(settings)) {}
  std::string name() const override { return "beam_monitor"; }
  std::vector<Observable> observables(const State& s) const override;
  const BeamMonitorSettings& settings() const { return settings_; }
  // The contact effects whose forces enter `confining_pressure` (the stages attach the scene's
  // effects after building it; without them the observable is not written).
  void attach(const EffectList& effects);
  const std::vector<const ContactReport*>& reports() const { return reports_; }

 private:
  BeamMonitorSettings settings_;
  std::vector<const ContactReport*> reports_;
};

}  // namespace granbeam
