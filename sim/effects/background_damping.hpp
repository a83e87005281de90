#pragma once
// Global viscous damping for relaxation: F = -c m v, T = -c I w, with c a rate in 1/s.
#include <fmt/format.h>

#include "sim/engine/effect.hpp"

namespace granbeam {

class BackgroundDamping final : public Effect {
 public:
  explicit BackgroundDamping(double rate) : rate_(rate) {}
  std::string name() const override { return "background_damping"; }
  void add_forces(State& s, Workspace&) override {
    ParticleArrays& p = s.particles;
    const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i) {
      p.force[i] -= p.velocity[i] * (rate_ * p.mass[i]);
      p.torque[i] -= p.angular_velocity[i] * (rate_ / p.inv_inertia[i]);
    }
  }
  // Explicit damping is stable for c dt < 2; keep a margin.
  std::vector<StabilityLimit> stability_limits(const State&) const override {
    if (rate_ <= 0.0) return {};
    return {{name(), fmt::format("damping rate c = {:.4g} 1/s (c dt < 1)", rate_), 1.0 / rate_,
             0.1 / rate_}};
  }

 private:
  double rate_;
};

}  // namespace granbeam
