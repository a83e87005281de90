#pragma once
// The tangential law with a spring: Kruggel-Emden. Each tangential law declares through
// kHasHistory whether it keeps a spring per contact; the contact loops are templates over the law,
// so a frictionless scene (NoTangential, sim/contact/no_tangential.hpp) never touches history.
#include <cmath>

#include "sim/contact/fused.hpp"
#include "sim/contact/materials.hpp"
#include "sim/core/simd.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam {

// Kruggel-Emden spring with Coulomb cap (docs/physics.md, "Tangential force"):
//   k_t = f_t sqrt(R_eff xi); F_t = -(2/3) k_t xi_t - gamma sqrt(m_eff k_t) v_t;
//   |F_t| <= mu F_n, and on slip the spring is reset to the capped elastic force.
struct KruggelEmdenTangential {
  static constexpr const char* kName = "kruggel_emden";
  static constexpr bool kHasHistory = true;

  // spring: the contact's tangential displacement, updated in place. n: unit normal (j -> i).
  // v_t: tangential relative velocity of i's contact point. Returns the force on i.
  [[gnu::always_inline]] static inline Vec3 force(const ContactParameters& p, double sqrt_reff,
                                                  double sqrt_xi, double m_eff, double f_n,
                                                  const Vec3& n, const Vec3& v_t, double dt,
                                                  Vec3& spring) {
    using simd::mul_add, simd::mul_sub, simd::neg_mul_add;
    // Rotate the spring back into the current tangent plane, keeping its length.
    const double s2 = fused_norm2(spring);
    if (s2 > 0.0) {
      const double ns = fused_dot(n, spring);
      const Vec3 projected{neg_mul_add(n.x, ns, spring.x), neg_mul_add(n.y, ns, spring.y),
                           neg_mul_add(n.z, ns, spring.z)};
      spring = projected * rotation_scale(s2, ns, projected);
    }
    spring = {mul_add(v_t.x, dt, spring.x), mul_add(v_t.y, dt, spring.y),
              mul_add(v_t.z, dt, spring.z)};
    const double k_t = p.tangential_factor * sqrt_reff * sqrt_xi;
    const double k_spring = -2.0 / 3.0 * k_t;
    const double damp = p.tangential_damping * std::sqrt(m_eff * k_t);
    Vec3 f_t{mul_sub(spring.x, k_spring, v_t.x * damp), mul_sub(spring.y, k_spring, v_t.y * damp),
             mul_sub(spring.z, k_spring, v_t.z * damp)};
    const double f2 = fused_norm2(f_t);
    const double cap = p.friction * f_n;
    if (f2 > cap * cap) {
      // Slip: cap the force along the trial direction, reset the spring to its elastic part.
      f_t *= cap / std::sqrt(f2);
      spring = f_t * (-1.5 / k_t);
    }
    return f_t;
  }

  // The factor that restores the projected spring's length, sqrt(s2 / p2) = (1 - u)^(-1/2) with
  // u = ns^2 / s2, the squared sine of the angle the spring's plane turned by since the last
  // step. Below kSeriesBound (about 1e-3 rad: every step of a slowly deforming packing) it is
  // the series 1 + u/2 + 3u^2/8, exact to rounding (the next term, 5u^3/16 < 3.2e-19, lies far
  // below half an ulp of 1, 1.1e-16) and free of the square root; above, the square root.
  // p2 = 0 (a spring along the normal) gives 0.
  static constexpr double kSeriesBound = 1e-6;
  static double rotation_scale(double s2, double ns, const Vec3& projected) {
    using simd::mul_add;
    const double u = ns * ns / s2;
    if (u < kSeriesBound) return mul_add(u, mul_add(0.375, u, 0.5), 1.0);
    const double p2 = fused_norm2(projected);
    return p2 > 0.0 ? std::sqrt(s2 / p2) : 0.0;
  }

  // force() for V::kWidth contacts at once (the particle and wall kernels): the same IEEE
  // operations lane by lane, so every lane has the scalar bits. The caller loads the springs
  // (s) and stores them back; f_t receives the force on i.
  template <class V>
  [[gnu::always_inline]] static inline void force_lanes(const ContactParameters& p, V sqrt_reff,
                                                        V sqrt_xi, V m_eff, V f_n, V nx, V ny, V nz,
                                                        V vtx, V vty, V vtz, V dt, V& sx, V& sy,
                                                        V& sz, V& ftx, V& fty, V& ftz) {
    const V zero(0.0);
    const V s2 = simd::mul_add(sx, sx, simd::mul_add(sy, sy, sz * sz));
    const V ns = simd::mul_add(nx, sx, simd::mul_add(ny, sy, nz * sz));
    const V px = simd::neg_mul_add(nx, ns, sx), py = simd::neg_mul_add(ny, ns, sy),
            pz = simd::neg_mul_add(nz, ns, sz);
    // rotation_scale, lane by lane: the series everywhere, the square root where a lane with a
    // spring needs it (lanes without one keep their spring, 0, whatever u is).
    const auto has_spring = s2 > zero;
    const V u = ns * ns / s2;
    V scale = simd::mul_add(u, simd::mul_add(V(0.375), u, V(0.5)), V(1.0));
    const auto exact = has_spring && u >= V(kSeriesBound);
    if (!simd::none(exact)) {
      const V p2 = simd::mul_add(px, px, simd::mul_add(py, py, pz * pz));
      scale = simd::select(exact, simd::select(p2 > zero, simd::sqrt(s2 / p2), zero), scale);
    }
    sx = simd::select(has_spring, px * scale, sx);
    sy = simd::select(has_spring, py * scale, sy);
    sz = simd::select(has_spring, pz * scale, sz);
    sx = simd::mul_add(vtx, dt, sx), sy = simd::mul_add(vty, dt, sy),
    sz = simd::mul_add(vtz, dt, sz);
    const V k_t = V(p.tangential_factor) * sqrt_reff * sqrt_xi;
    const V k_spring = V(-2.0 / 3.0) * k_t;
    const V damp = V(p.tangential_damping) * simd::sqrt(m_eff * k_t);
    ftx = simd::mul_sub(sx, k_spring, vtx * damp), fty = simd::mul_sub(sy, k_spring, vty * damp),
    ftz = simd::mul_sub(sz, k_spring, vtz * damp);
    const V f2 = simd::mul_add(ftx, ftx, simd::mul_add(fty, fty, ftz * ftz));
    const V cap = V(p.friction) * f_n;
    const auto slip = f2 > cap * cap;
    if (!simd::none(slip)) {  // most groups of a jammed packing stick
      const V factor = cap / simd::sqrt(f2);
      ftx = simd::select(slip, ftx * factor, ftx);
      fty = simd::select(slip, fty * factor, fty);
      ftz = simd::select(slip, ftz * factor, ftz);
      const V reset = V(-1.5) / k_t;
      sx = simd::select(slip, ftx * reset, sx);
      sy = simd::select(slip, fty * reset, sy);
      sz = simd::select(slip, ftz * reset, sz);
    }
  }
};

}  // namespace granbeam
