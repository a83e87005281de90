#pragma once
// Lubachevsky-Stillinger growth: every step R_i <- R_i (1 + g dt), masses at fixed density.
#include <vector>

#include "sim/contact/materials.hpp"
#include "sim/core/effect.hpp"

namespace granbeam {

class RadiusGrowth final : public Effect {
 public:
  RadiusGrowth(double rate, std::vector<double> density_by_material)
      : rate_(rate), density_(std::move(density_by_material)) {}
  std::string name() const override { return "radius_growth"; }
  void advance(State& s, double dt) override {
    ParticleArrays& p = s.particles;
    const double factor = 1.0 + rate_ * dt;
    for (std::size_t i = 0; i < p.size(); ++i)
      p.set_radius(i, p.radius[i] * factor, density_[p.material[i]]);
  }
  double rate() const { return rate_; }

 private:
  double rate_;
  std::vector<double> density_;
};

}  // namespace granbeam
