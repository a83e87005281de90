#pragma once
// Uniform gravity: F = m g on every particle.
#include "sim/engine/effect.hpp"

namespace granbeam {

class Gravity final : public Effect {
 public:
  explicit Gravity(Vec3 g) : g_(g) {}
  std::string name() const override { return "gravity"; }
  void add_forces(State& s, Workspace&) override {
    ParticleArrays& p = s.particles;
    const long long n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i) p.force[i] += g_ * p.mass[i];
  }
  double potential_energy(const State& s, const Workspace&) const override {
    double e = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      e -= s.particles.mass[i] * dot(g_, s.particles.position[i]);
    return e;
  }
  const Vec3& acceleration() const {
    return g_;
  }

 private:
  Vec3 g_;
};

}  // namespace granbeam
