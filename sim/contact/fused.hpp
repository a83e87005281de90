#pragma once
// Vec3 products with fused multiply-adds (one rounding each, std::fma): the scalar reference
// path's forms of the vector kernels' simd::mul_add chains, operation for operation, so that
// every lane of a kernel has the reference path's bits.
#include <cmath>

#include "sim/core/vec3.hpp"

namespace granbeam {

// a.x b.x + (a.y b.y + a.z b.z), inner product rounded once per fused step.
inline double fused_dot(const Vec3& a, const Vec3& b) {
  return std::fma(a.x, b.x, std::fma(a.y, b.y, a.z * b.z));
}
inline double fused_norm2(const Vec3& a) {
  return fused_dot(a, a);
}
// a x b, each component as one fused multiply-subtract.
inline Vec3 fused_cross(const Vec3& a, const Vec3& b) {
  return {std::fma(a.y, b.z, -(a.z * b.y)), std::fma(a.z, b.x, -(a.x * b.z)),
          std::fma(a.x, b.y, -(a.y * b.x))};
}
// a s + b, component by component.
inline Vec3 fused_scale_add(const Vec3& a, double s, const Vec3& b) {
  return {std::fma(a.x, s, b.x), std::fma(a.y, s, b.y), std::fma(a.z, s, b.z)};
}

}  // namespace granbeam
