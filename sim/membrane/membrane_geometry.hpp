#pragma once
// Geometry of a triangulated membrane: closest point on a triangle, enclosed volume, winding
// number (physics.md, "Membrane").
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam {

// Closest point of triangle (a, b, c) to p as barycentric weights (w_a + w_b + w_c = 1, all
// >= 0). Face, edge and vertex regions follow Ericson, "Real-Time Collision Detection", 5.1.5.
struct TrianglePoint {
  double w[3] = {0.0, 0.0, 0.0};
  Vec3 point;
};

inline TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                               const Vec3& c) {
  TrianglePoint r;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) {  // vertex a
    r.w[0] = 1.0;
    r.point = a;
    return r;
  }
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) {  // vertex b
    r.w[1] = 1.0;
    r.point = b;
    return r;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {  // edge ab
    const double v = d1 / (d1 - d3);
    r.w[0] = 1.0 - v, r.w[1] = v;
    r.point = a + ab * v;
    return r;
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) {  // vertex c
    r.w[2] = 1.0;
    r.point = c;
    return r;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {  // edge ac
    const double w = d2 / (d2 - d6);
    r.w[0] = 1.0 - w, r.w[2] = w;
    r.point = a + ac * w;
    return r;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {  // edge bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    r.w[1] = 1.0 - w, r.w[2] = w;
    r.point = b + (c - b) * w;
    return r;
  }
  const double denom = 1.0 / (va + vb + vc);  // face interior
  const double v = vb * denom, w = vc * denom;
  r.w[0] = 1.0 - v - w, r.w[1] = v, r.w[2] = w;
  // The point itself by projection along the unit normal: p - q is then parallel to the normal
  // to round-off, whereas a + ab v + ac w carries the cancellation error of va, vb, vc.
  const Vec3 n = normalized(cross(ab, ac));
  r.point = p - n * dot(ap, n);
  return r;
}

// Area-weighted outward normal A_T n_T = (1/2) (b - a) x (c - a).
inline Vec3 area_vector(const Vec3& a, const Vec3& b, const Vec3& c) {
  return cross(b - a, c - a) * 0.5;
}

// V = (1/3) sum_T (c_T . n_T) A_T over an outward-oriented closed surface.
inline double enclosed_volume(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& tri) {
  double v = 0.0;
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const Vec3 &a = x[tri[t]], &b = x[tri[t + 1]], &c = x[tri[t + 2]];
    v += dot((a + b + c) * (1.0 / 3.0), area_vector(a, b, c));
  }
  return v / 3.0;
}

// Winding number of a closed outward surface around p: 1 inside, 0 outside (signed solid
// angles, Van Oosterom and Strackee 1983).
inline double winding_number(const std::vector<Vec3>& x, const std::vector<std::uint32_t>& tri,
                             const Vec3& p) {
  double omega = 0.0;
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const Vec3 a = x[tri[t]] - p, b = x[tri[t + 1]] - p, c = x[tri[t + 2]] - p;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  return omega / (4.0 * std::numbers::pi);
}

}  // namespace granbeam
