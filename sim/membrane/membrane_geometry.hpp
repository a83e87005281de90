#pragma once
// Geometry of a triangulated membrane: closest point on a triangle, enclosed volume, winding
// number (docs/physics.md, "Membrane").
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sim/core/simd.hpp"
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

// V::kWidth closest points at once: lane l is point p against triangle (x[a_l], x[b_l], x[c_l])
// of the 3-vector array x. The same IEEE operations as closest_point_on_triangle, lane by lane,
// and the same region (the first of its tests that holds, since every test is computed and the
// regions are selected in reverse order): the same bits.
template <class V>
struct TrianglePoints {
  V w0, w1, w2;  // barycentric weights
  V x, y, z;     // the point
};

template <class V>
[[gnu::always_inline]] inline TrianglePoints<V> closest_points_on_triangles(
    V px, V py, V pz, const double* x, const std::uint32_t* ia, const std::uint32_t* ib,
    const std::uint32_t* ic) {
  V ax, ay, az, bx, by, bz, cx, cy, cz;
  simd::load_vec3s(x, ia, ax, ay, az);
  simd::load_vec3s(x, ib, bx, by, bz);
  simd::load_vec3s(x, ic, cx, cy, cz);
  const V zero(0.0), one(1.0);
  const V abx = bx - ax, aby = by - ay, abz = bz - az;
  const V acx = cx - ax, acy = cy - ay, acz = cz - az;
  const V apx = px - ax, apy = py - ay, apz = pz - az;
  const V d1 = abx * apx + aby * apy + abz * apz, d2 = acx * apx + acy * apy + acz * apz;
  const V bpx = px - bx, bpy = py - by, bpz = pz - bz;
  const V d3 = abx * bpx + aby * bpy + abz * bpz, d4 = acx * bpx + acy * bpy + acz * bpz;
  const V vc = d1 * d4 - d3 * d2;
  const V cpx = px - cx, cpy = py - cy, cpz = pz - cz;
  const V d5 = abx * cpx + aby * cpy + abz * cpz, d6 = acx * cpx + acy * cpy + acz * cpz;
  const V vb = d5 * d2 - d1 * d6;
  const V va = d3 * d6 - d5 * d4;
  TrianglePoints<V> r;
  {  // face interior
    const V denom = one / (va + vb + vc);
    const V v = vb * denom, w = vc * denom;
    r.w0 = one - v - w, r.w1 = v, r.w2 = w;
    const V nx0 = aby * acz - abz * acy, ny0 = abz * acx - abx * acz, nz0 = abx * acy - aby * acx;
    const V inv = one / simd::sqrt(nx0 * nx0 + ny0 * ny0 + nz0 * nz0);
    const V nx = nx0 * inv, ny = ny0 * inv, nz = nz0 * inv;
    const V s = apx * nx + apy * ny + apz * nz;
    r.x = px - nx * s, r.y = py - ny * s, r.z = pz - nz * s;
  }
  auto put = [&r](auto m, V w0, V w1, V w2, V qx, V qy, V qz) {
    r.w0 = simd::select(m, w0, r.w0), r.w1 = simd::select(m, w1, r.w1);
    r.w2 = simd::select(m, w2, r.w2);
    r.x = simd::select(m, qx, r.x), r.y = simd::select(m, qy, r.y), r.z = simd::select(m, qz, r.z);
  };
  {  // edge bc
    const V d43 = d4 - d3, d56 = d5 - d6;
    const V w = d43 / (d43 + d56);
    put((va <= zero) && (d43 >= zero) && (d56 >= zero), zero, one - w, w, bx + (cx - bx) * w,
        by + (cy - by) * w, bz + (cz - bz) * w);
  }
  {  // edge ac
    const V w = d2 / (d2 - d6);
    put((vb <= zero) && (d2 >= zero) && (d6 <= zero), one - w, zero, w, ax + acx * w, ay + acy * w,
        az + acz * w);
  }
  put((d6 >= zero) && (d5 <= d6), zero, zero, one, cx, cy, cz);  // vertex c
  {                                                              // edge ab
    const V v = d1 / (d1 - d3);
    put((vc <= zero) && (d1 >= zero) && (d3 <= zero), one - v, v, zero, ax + abx * v, ay + aby * v,
        az + abz * v);
  }
  put((d3 >= zero) && (d4 <= d3), zero, one, zero, bx, by, bz);    // vertex b
  put((d1 <= zero) && (d2 <= zero), one, zero, zero, ax, ay, az);  // vertex a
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
