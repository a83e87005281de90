#pragma once
// Lubachevsky-Stillinger growth: every step R_i <- R_i (1 + g dt), masses at fixed density.
#include <vector>

#include <fmt/format.h>

#include "sim/contact/materials.hpp"
#include "sim/engine/effect.hpp"

namespace granbeam {

class RadiusGrowth final : public Effect {
 public:
  RadiusGrowth(double rate, std::vector<double> density_by_material)
      : rate_(rate), density_(std::move(density_by_material)) {}
  std::string name() const override { return "radius_growth"; }
  bool changes_radii() const override { return true; }
  void advance(State& s, double dt) override {
    ParticleArrays& p = s.particles;
    const double factor = 1.0 + rate_ * dt;
    for (std::size_t i = 0; i < p.size(); ++i)
      p.set_radius(i, p.radius[i] * factor, density_[p.material[i]]);
  }
  double rate() const { return rate_; }
  // Keep the radius change per step below 1% so overlaps grow smoothly.
  std::vector<StabilityLimit> stability_limits(const State&) const override {
    if (rate_ <= 0.0) return {};
    return {{name(), fmt::format("growth rate g = {:.4g} 1/s (g dt <= 0.01)", rate_), 0.01 / rate_,
             0.01 / rate_}};
  }

 private:
  double rate_;
  std::vector<double> density_;
};

}  // namespace granbeam
