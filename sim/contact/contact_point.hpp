#pragma once
// The contact-point evaluator: the glue from a contact's geometry to the normal and tangential
// laws, written once for the three contact loops (grain pairs, grain-wall, grain-membrane).
// A loop finds its contacts and states each one as a ContactPoint: the unit normal towards the
// grain, the overlap, sqrt(R_eff), m_eff, the velocity of the grain's centre relative to the
// other body, and the spin of the contact point (sum of omega l over the bodies that rotate,
// with l the lever arm from a centre to the middle of the overlap). contact_force then gives
// the normal force, the tangential force (updating the spring) and the total force on the grain
// and n x F_t, from which each loop takes its torques (-l n x F_t on each rotating body).
//
// contact_force_lanes is the same evaluation for simd::Vd::kWidth contacts at once, used by the
// grain-pair and plane vector kernels; its lanes have contact_force's bits (tested for every
// registered law: ContactLaws.EveryRegisteredLawPair_*).
//
// The arithmetic is a parameter, each loop's own: the grain pairs evaluate their products as
// fused multiply-adds (FusedArithmetic, one rounding each), the surfaces as separate products
// and sums (PlainArithmetic). Either gives every lane its scalar bits; which one a loop uses
// is part of its summation order and stays fixed so that results keep their bits.
#include "sim/contact/fused.hpp"
#include "sim/contact/materials.hpp"
#include "sim/core/simd.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam {

// Three lanes of V (the components of kWidth vectors).
template <class V>
struct Lanes3 {
  V x, y, z;
};

// a . b, a x b and a s + b, each with one rounding per multiply-add (std::fma, the kernels'
// simd::mul_add): the grain pairs' arithmetic.
struct FusedArithmetic {
  static double dot(const Vec3& a, const Vec3& b) { return fused_dot(a, b); }
  static Vec3 cross(const Vec3& a, const Vec3& b) { return fused_cross(a, b); }
  static Vec3 scale_add(const Vec3& a, double s, const Vec3& b) { return fused_scale_add(a, s, b); }
  template <class V>
  static V dot(const Lanes3<V>& a, const Lanes3<V>& b) {
    return simd::mul_add(a.x, b.x, simd::mul_add(a.y, b.y, a.z * b.z));
  }
  template <class V>
  static Lanes3<V> cross(const Lanes3<V>& a, const Lanes3<V>& b) {
    return {simd::mul_sub(a.y, b.z, a.z * b.y), simd::mul_sub(a.z, b.x, a.x * b.z),
            simd::mul_sub(a.x, b.y, a.y * b.x)};
  }
  template <class V>
  static Lanes3<V> scale_add(const Lanes3<V>& a, V s, const Lanes3<V>& b) {
    return {simd::mul_add(a.x, s, b.x), simd::mul_add(a.y, s, b.y), simd::mul_add(a.z, s, b.z)};
  }
};

// The same operations as separate products and sums, left to right: the walls' and the
// membrane's arithmetic.
struct PlainArithmetic {
  static double dot(const Vec3& a, const Vec3& b) { return granbeam::dot(a, b); }
  static Vec3 cross(const Vec3& a, const Vec3& b) { return granbeam::cross(a, b); }
  static Vec3 scale_add(const Vec3& a, double s, const Vec3& b) { return a * s + b; }
  template <class V>
  static V dot(const Lanes3<V>& a, const Lanes3<V>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  }
  template <class V>
  static Lanes3<V> cross(const Lanes3<V>& a, const Lanes3<V>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  template <class V>
  static Lanes3<V> scale_add(const Lanes3<V>& a, V s, const Lanes3<V>& b) {
    return {a.x * s + b.x, a.y * s + b.y, a.z * s + b.z};
  }
};

// One touching contact as the laws see it (xi > 0). spin and m_eff are read only by a
// tangential law with history.
struct ContactPoint {
  Vec3 n;  // unit normal, from the other body towards the grain
  double xi = 0.0, sqrt_xi = 0.0, sqrt_reff = 0.0;
  Vec3 v_rel;  // velocity of the grain's centre minus the other body's at the contact
  Vec3 spin;   // omega_i l_i (+ omega_j l_j for a rotating partner)
  double m_eff = 0.0;
};

struct ContactForce {
  double f_n = 0.0;  // normal force (>= 0)
  Vec3 f_t;          // tangential force on the grain
  Vec3 f;            // total force on the grain: n f_n + f_t
  Vec3 n_x_ft;       // n x f_t: the torque on a body with lever arm l is -l n x f_t
};

// The laws for one contact; spring is the contact's tangential spring (updated in place, not
// read by a law without history).
template <class Normal, class Tangential, class Arith>
inline ContactForce contact_force(const ContactParameters& cp, const ContactPoint& c, double dt,
                                  Vec3& spring) {
  ContactForce out;
  const double xi_dot = -Arith::dot(c.v_rel, c.n);
  out.f_n = Normal::force(cp, c.sqrt_reff, c.xi, c.sqrt_xi, xi_dot);
  if constexpr (Tangential::kHasHistory) {
    const Vec3 v_c = c.v_rel - Arith::cross(c.spin, c.n);
    const Vec3 v_t = Arith::scale_add(c.n, -Arith::dot(c.n, v_c), v_c);
    out.f_t = Tangential::force(cp, c.sqrt_reff, c.sqrt_xi, c.m_eff, out.f_n, c.n, v_t, dt, spring);
    out.f = Arith::scale_add(c.n, out.f_n, out.f_t);
    out.n_x_ft = Arith::cross(c.n, out.f_t);
  } else {
    (void)dt, (void)spring;
    out.f = c.n * out.f_n;
  }
  return out;
}

// ContactPoint for kWidth contacts. A lane out of contact passes xi = 0 (and sqrt_xi = 0): its
// normal force, k_t and damping are then exact zeros, and so is its tangential force if its
// spring is zero.
template <class V>
struct ContactLanes {
  Lanes3<V> n;
  V xi, sqrt_xi, sqrt_reff;
  Lanes3<V> v_rel;
  Lanes3<V> spin;
  V m_eff;
};

template <class V>
struct ContactForceLanes {
  V f_n;
  Lanes3<V> f, n_x_ft;
};

// contact_force lane by lane: the same IEEE operations in the same order. The caller loads the
// springs into s and stores them back (s is not touched by a law without history).
template <class Normal, class Tangential, class Arith, class V>
[[gnu::always_inline]] inline ContactForceLanes<V> contact_force_lanes(const ContactParameters& cp,
                                                                       const ContactLanes<V>& c,
                                                                       V dt, Lanes3<V>& s) {
  ContactForceLanes<V> out;
  const V xi_dot = -Arith::dot(c.v_rel, c.n);
  out.f_n = Normal::force_lanes(cp, c.sqrt_reff, c.xi, c.sqrt_xi, xi_dot);
  if constexpr (Tangential::kHasHistory) {
    const Lanes3<V> cr = Arith::cross(c.spin, c.n);
    const Lanes3<V> v_c{c.v_rel.x - cr.x, c.v_rel.y - cr.y, c.v_rel.z - cr.z};
    const Lanes3<V> v_t = Arith::scale_add(c.n, -Arith::dot(c.n, v_c), v_c);
    Lanes3<V> f_t;
    Tangential::force_lanes(cp, c.sqrt_reff, c.sqrt_xi, c.m_eff, out.f_n, c.n.x, c.n.y, c.n.z,
                            v_t.x, v_t.y, v_t.z, dt, s.x, s.y, s.z, f_t.x, f_t.y, f_t.z);
    out.f = Arith::scale_add(c.n, out.f_n, f_t);
    out.n_x_ft = Arith::cross(c.n, f_t);
  } else {
    (void)dt, (void)s;
    out.f = {c.n.x * out.f_n, c.n.y * out.f_n, c.n.z * out.f_n};
    out.n_x_ft = {V(0.0), V(0.0), V(0.0)};  // no tangential force (contact_force's Vec3{})
  }
  return out;
}

}  // namespace granbeam
