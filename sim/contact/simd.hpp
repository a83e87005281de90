#pragma once
// A small portable 4-lane double vector for the contact kernels. With AVX2 it maps onto
// __m256d; elsewhere it is four scalars. Operations are exactly the IEEE operations of the
// scalar code (no FMA contraction: the build uses -ffp-contract=off), so a kernel written with
// it gives the same bits as the scalar reference path, lane by lane.
#include <cmath>
#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace granbeam::simd {

#if defined(__AVX2__)

struct V4 {
  __m256d v;
  V4() = default;
  V4(__m256d x) : v(x) {}
  explicit V4(double s) : v(_mm256_set1_pd(s)) {}
  static V4 load(const double* p) { return _mm256_loadu_pd(p); }
  // {p[i0], p[i1], p[i2], p[i3]}
  static V4 gather(const double* p, const std::uint32_t* i) {
    return _mm256_set_pd(p[i[3]], p[i[2]], p[i[1]], p[i[0]]);
  }
  void store(double* p) const { _mm256_storeu_pd(p, v); }
  double lane(int i) const {
    alignas(32) double t[4];
    _mm256_store_pd(t, v);
    return t[i];
  }
};
struct M4 {
  __m256d m;  // all-ones lanes are true
};

inline V4 operator+(V4 a, V4 b) {
  return _mm256_add_pd(a.v, b.v);
}
inline V4 operator-(V4 a, V4 b) {
  return _mm256_sub_pd(a.v, b.v);
}
inline V4 operator*(V4 a, V4 b) {
  return _mm256_mul_pd(a.v, b.v);
}
inline V4 operator/(V4 a, V4 b) {
  return _mm256_div_pd(a.v, b.v);
}
inline V4 operator-(V4 a) {
  return _mm256_xor_pd(a.v, _mm256_set1_pd(-0.0));
}
inline V4 sqrt(V4 a) {
  return _mm256_sqrt_pd(a.v);
}
inline M4 operator<(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)};
}
inline M4 operator>(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)};
}
// select(m, a, b): a where m, else b.
inline V4 select(M4 m, V4 a, V4 b) {
  return _mm256_blendv_pd(b.v, a.v, m.m);
}
inline bool none(M4 m) {
  return _mm256_movemask_pd(m.m) == 0;
}

// Rows r0..r3 of 4 doubles -> columns c0..c3 (a 4x4 transpose in registers).
inline void transpose(V4 r0, V4 r1, V4 r2, V4 r3, V4& c0, V4& c1, V4& c2, V4& c3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0.v, r1.v);  // r0[0] r1[0] r0[2] r1[2]
  const __m256d t1 = _mm256_unpackhi_pd(r0.v, r1.v);  // r0[1] r1[1] r0[3] r1[3]
  const __m256d t2 = _mm256_unpacklo_pd(r2.v, r3.v);
  const __m256d t3 = _mm256_unpackhi_pd(r2.v, r3.v);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  c3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// A 3-vector as a row [x y z 0] and back, touching exactly three doubles.
inline V4 load3(const double* p) {
  return _mm256_maskload_pd(p, _mm256_setr_epi64x(-1, -1, -1, 0));
}
inline void store3(double* p, V4 row) {
  _mm256_maskstore_pd(p, _mm256_setr_epi64x(-1, -1, -1, 0), row.v);
}

// Four consecutive 3-vectors (12 doubles, AoS) <-> three 4-lane components (SoA).
inline void load_xyz4(const double* p, V4& x, V4& y, V4& z) {
  const __m256d a = _mm256_loadu_pd(p), b = _mm256_loadu_pd(p + 4), c = _mm256_loadu_pd(p + 8);
  // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
  x = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0100), c, 0b0010), 0b01101100);
  y = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b1001), c, 0b0100), 0b10110001);
  z = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0010), c, 0b1001), 0b11000110);
}
inline void store_xyz4(double* p, V4 x, V4 y, V4 z) {
  alignas(32) double tx[4], ty[4], tz[4];
  _mm256_store_pd(tx, x.v);
  _mm256_store_pd(ty, y.v);
  _mm256_store_pd(tz, z.v);
  for (int l = 0; l < 4; ++l) p[3 * l] = tx[l], p[3 * l + 1] = ty[l], p[3 * l + 2] = tz[l];
}

#else  // portable fallback: four scalars

struct V4 {
  double v[4];
  V4() = default;
  explicit V4(double s) : v{s, s, s, s} {}
  static V4 load(const double* p) { return V4{p[0], p[1], p[2], p[3]}; }
  static V4 gather(const double* p, const std::uint32_t* i) {
    return V4{p[i[0]], p[i[1]], p[i[2]], p[i[3]]};
  }
  V4(double a, double b, double c, double d) : v{a, b, c, d} {}
  void store(double* p) const {
    for (int i = 0; i < 4; ++i) p[i] = v[i];
  }
  double lane(int i) const { return v[i]; }
};
struct M4 {
  bool m[4];
};
#define GRANBEAM_V4_BINOP(op)                                                        \
  inline V4 operator op(V4 a, V4 b) {                                                \
    return {a.v[0] op b.v[0], a.v[1] op b.v[1], a.v[2] op b.v[2], a.v[3] op b.v[3]}; \
  }
GRANBEAM_V4_BINOP(+)
GRANBEAM_V4_BINOP(-)
GRANBEAM_V4_BINOP(*)
GRANBEAM_V4_BINOP(/)
#undef GRANBEAM_V4_BINOP
inline V4 operator-(V4 a) {
  return {-a.v[0], -a.v[1], -a.v[2], -a.v[3]};
}
inline V4 sqrt(V4 a) {
  return {std::sqrt(a.v[0]), std::sqrt(a.v[1]), std::sqrt(a.v[2]), std::sqrt(a.v[3])};
}
inline M4 operator<(V4 a, V4 b) {
  return {{a.v[0] < b.v[0], a.v[1] < b.v[1], a.v[2] < b.v[2], a.v[3] < b.v[3]}};
}
inline M4 operator>(V4 a, V4 b) {
  return b < a;
}
inline V4 select(M4 m, V4 a, V4 b) {
  return {m.m[0] ? a.v[0] : b.v[0], m.m[1] ? a.v[1] : b.v[1], m.m[2] ? a.v[2] : b.v[2],
          m.m[3] ? a.v[3] : b.v[3]};
}
inline bool none(M4 m) {
  return !(m.m[0] || m.m[1] || m.m[2] || m.m[3]);
}
inline void transpose(V4 r0, V4 r1, V4 r2, V4 r3, V4& c0, V4& c1, V4& c2, V4& c3) {
  c0 = {r0.v[0], r1.v[0], r2.v[0], r3.v[0]};
  c1 = {r0.v[1], r1.v[1], r2.v[1], r3.v[1]};
  c2 = {r0.v[2], r1.v[2], r2.v[2], r3.v[2]};
  c3 = {r0.v[3], r1.v[3], r2.v[3], r3.v[3]};
}
inline V4 load3(const double* p) {
  return {p[0], p[1], p[2], 0.0};
}
inline void store3(double* p, V4 row) {
  p[0] = row.v[0], p[1] = row.v[1], p[2] = row.v[2];
}
inline void load_xyz4(const double* p, V4& x, V4& y, V4& z) {
  x = {p[0], p[3], p[6], p[9]};
  y = {p[1], p[4], p[7], p[10]};
  z = {p[2], p[5], p[8], p[11]};
}
inline void store_xyz4(double* p, V4 x, V4 y, V4 z) {
  for (int l = 0; l < 4; ++l) p[3 * l] = x.v[l], p[3 * l + 1] = y.v[l], p[3 * l + 2] = z.v[l];
}

#endif

inline M4 operator&&(M4 a, M4 b) {
#if defined(__AVX2__)
  return {_mm256_and_pd(a.m, b.m)};
#else
  return {{a.m[0] && b.m[0], a.m[1] && b.m[1], a.m[2] && b.m[2], a.m[3] && b.m[3]}};
#endif
}

}  // namespace granbeam::simd
