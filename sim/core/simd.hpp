#pragma once
// Small portable double vectors for the contact kernels: V4 (4 lanes: __m256d with AVX2, else
// four scalars) and, when the compiler targets AVX-512 (x86-64-v4 or -march=native on such a
// CPU), V8 (__m512d). `Vd` is the widest one available. Operations are exactly the IEEE
// operations of the scalar code (no FMA contraction: the build uses -ffp-contract=off), so a
// kernel written with them gives the same bits as the scalar reference path, lane by lane.
//
// Besides arithmetic, each width provides the data movement of the pair kernel, with the same
// names so that the kernel is written once:
//   load_rows(rows, idx, a, b, c, d)   lanes l <- the 4-double row rows[4 idx[l] ..] (transposed)
//   load_vec3s(base, idx, x, y, z)     lanes l <- the 3-vector base[3 idx[l] ..]
//   load_vec3s_ahead(base, idx, ...)   the same with full 4-double loads, reading one double
//                                       after each vector (idx[l] must not be the last one)
//   load_vec3s_behind(base, idx, ...)  the same reading one double before (idx[l] >= 1)
//   store_vec3s(base, idx, x, y, z)    the inverse (writes exactly three doubles per lane)
//   add_pair_rows8(acc, i, j, n, f, ti, uj)  for lanes l < n in order: acc[8 i_l ..] +=
//                                       [f 0 ti 0]_l, then acc[8 j_l ..] -= [f 0 uj 0]_l
//                                       (uj = -tj: x - y is x + (-y) in IEEE arithmetic)
//   add_pair_rows4(acc, i, j, n, f)    the same with rows [f 0] of 4 doubles
//   lanes_below(n)                     the mask of lanes l < n
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace granbeam::simd {

#if defined(__AVX2__)

struct V4 {
  static constexpr int kWidth = 4;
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

[[gnu::always_inline]] inline V4 operator+(V4 a, V4 b) {
  return _mm256_add_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V4 operator-(V4 a, V4 b) {
  return _mm256_sub_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V4 operator*(V4 a, V4 b) {
  return _mm256_mul_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V4 operator/(V4 a, V4 b) {
  return _mm256_div_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V4 operator-(V4 a) {
  return _mm256_xor_pd(a.v, _mm256_set1_pd(-0.0));
}
[[gnu::always_inline]] inline V4 sqrt(V4 a) {
  return _mm256_sqrt_pd(a.v);
}
[[gnu::always_inline]] inline M4 operator<(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)};
}
[[gnu::always_inline]] inline M4 operator>(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)};
}
[[gnu::always_inline]] inline M4 operator<=(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)};
}
[[gnu::always_inline]] inline M4 operator>=(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)};
}
// !(a <= b): true where a > b or either is NaN, as the scalar `if (!(a <= b))`.
[[gnu::always_inline]] inline M4 not_le(V4 a, V4 b) {
  return {_mm256_cmp_pd(a.v, b.v, _CMP_NLE_UQ)};
}
// select(m, a, b): a where m, else b.
[[gnu::always_inline]] inline V4 select(M4 m, V4 a, V4 b) {
  return _mm256_blendv_pd(b.v, a.v, m.m);
}
inline bool none(M4 m) {
  return _mm256_movemask_pd(m.m) == 0;
}
// Lane l of m as bit l.
inline unsigned bits(M4 m) {
  return static_cast<unsigned>(_mm256_movemask_pd(m.m));
}

// Rows r0..r3 of 4 doubles -> columns c0..c3 (a 4x4 transpose in registers).
[[gnu::always_inline]] inline void transpose(V4 r0, V4 r1, V4 r2, V4 r3, V4& c0, V4& c1, V4& c2,
                                             V4& c3) {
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
[[gnu::always_inline]] inline V4 load3(const double* p) {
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
  static constexpr int kWidth = 4;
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
[[gnu::always_inline]] inline V4 operator-(V4 a) {
  return {-a.v[0], -a.v[1], -a.v[2], -a.v[3]};
}
[[gnu::always_inline]] inline V4 sqrt(V4 a) {
  return {std::sqrt(a.v[0]), std::sqrt(a.v[1]), std::sqrt(a.v[2]), std::sqrt(a.v[3])};
}
[[gnu::always_inline]] inline M4 operator<(V4 a, V4 b) {
  return {{a.v[0] < b.v[0], a.v[1] < b.v[1], a.v[2] < b.v[2], a.v[3] < b.v[3]}};
}
[[gnu::always_inline]] inline M4 operator>(V4 a, V4 b) {
  return b < a;
}
[[gnu::always_inline]] inline M4 operator<=(V4 a, V4 b) {
  return {{a.v[0] <= b.v[0], a.v[1] <= b.v[1], a.v[2] <= b.v[2], a.v[3] <= b.v[3]}};
}
[[gnu::always_inline]] inline M4 operator>=(V4 a, V4 b) {
  return b <= a;
}
[[gnu::always_inline]] inline M4 not_le(V4 a, V4 b) {
  return {{!(a.v[0] <= b.v[0]), !(a.v[1] <= b.v[1]), !(a.v[2] <= b.v[2]), !(a.v[3] <= b.v[3])}};
}
[[gnu::always_inline]] inline V4 select(M4 m, V4 a, V4 b) {
  return {m.m[0] ? a.v[0] : b.v[0], m.m[1] ? a.v[1] : b.v[1], m.m[2] ? a.v[2] : b.v[2],
          m.m[3] ? a.v[3] : b.v[3]};
}
inline bool none(M4 m) {
  return !(m.m[0] || m.m[1] || m.m[2] || m.m[3]);
}
inline unsigned bits(M4 m) {
  return (m.m[0] ? 1u : 0u) | (m.m[1] ? 2u : 0u) | (m.m[2] ? 4u : 0u) | (m.m[3] ? 8u : 0u);
}
[[gnu::always_inline]] inline void transpose(V4 r0, V4 r1, V4 r2, V4 r3, V4& c0, V4& c1, V4& c2,
                                             V4& c3) {
  c0 = {r0.v[0], r1.v[0], r2.v[0], r3.v[0]};
  c1 = {r0.v[1], r1.v[1], r2.v[1], r3.v[1]};
  c2 = {r0.v[2], r1.v[2], r2.v[2], r3.v[2]};
  c3 = {r0.v[3], r1.v[3], r2.v[3], r3.v[3]};
}
[[gnu::always_inline]] inline V4 load3(const double* p) {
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

[[gnu::always_inline]] inline M4 operator&&(M4 a, M4 b) {
#if defined(__AVX2__)
  return {_mm256_and_pd(a.m, b.m)};
#else
  return {{a.m[0] && b.m[0], a.m[1] && b.m[1], a.m[2] && b.m[2], a.m[3] && b.m[3]}};
#endif
}

// Fused multiply-add with one rounding (IEEE fusedMultiplyAdd), the same bits in every build:
//   mul_add(a, b, c) = a b + c,  mul_sub(a, b, c) = a b - c,  neg_mul_add(a, b, c) = c - a b.
// The double overloads are the scalar reference path's; the contact laws use them in the same
// places as the kernels use the vector ones.
[[gnu::always_inline]] inline double mul_add(double a, double b, double c) {
  return std::fma(a, b, c);
}
[[gnu::always_inline]] inline double mul_sub(double a, double b, double c) {
  return std::fma(a, b, -c);
}
[[gnu::always_inline]] inline double neg_mul_add(double a, double b, double c) {
  return std::fma(-a, b, c);
}
#if defined(__AVX2__) && defined(__FMA__)
[[gnu::always_inline]] inline V4 mul_add(V4 a, V4 b, V4 c) {
  return _mm256_fmadd_pd(a.v, b.v, c.v);
}
[[gnu::always_inline]] inline V4 mul_sub(V4 a, V4 b, V4 c) {
  return _mm256_fmsub_pd(a.v, b.v, c.v);
}
[[gnu::always_inline]] inline V4 neg_mul_add(V4 a, V4 b, V4 c) {
  return _mm256_fnmadd_pd(a.v, b.v, c.v);
}
#else  // no FMA instructions: the correctly rounded library fma, lane by lane (slow but exact)
inline V4 fma_lanes(V4 a, V4 b, V4 c) {
  double x[4], y[4], z[4];
  a.store(x), b.store(y), c.store(z);
  for (int l = 0; l < 4; ++l) x[l] = std::fma(x[l], y[l], z[l]);
  return V4::load(x);
}
inline V4 mul_add(V4 a, V4 b, V4 c) {
  return fma_lanes(a, b, c);
}
inline V4 mul_sub(V4 a, V4 b, V4 c) {
  return fma_lanes(a, b, -c);
}
inline V4 neg_mul_add(V4 a, V4 b, V4 c) {
  return fma_lanes(-a, b, c);
}
#endif

// --- the kernel's data movement, 4 lanes ---
[[gnu::always_inline]] inline M4 lanes_below(V4, int n) {
#if defined(__AVX2__)
  const V4 iota(_mm256_setr_pd(0.0, 1.0, 2.0, 3.0));
#else
  const V4 iota{0.0, 1.0, 2.0, 3.0};
#endif
  return iota < V4(static_cast<double>(n));
}
[[gnu::always_inline]] inline void load_rows(const double* rows, const std::uint32_t* idx, V4& a,
                                             V4& b, V4& c, V4& d) {
  transpose(V4::load(rows + 4 * idx[0]), V4::load(rows + 4 * idx[1]), V4::load(rows + 4 * idx[2]),
            V4::load(rows + 4 * idx[3]), a, b, c, d);
}
[[gnu::always_inline]] inline void load_vec3s(const double* base, const std::uint32_t* idx, V4& x,
                                              V4& y, V4& z) {
  V4 pad;
  transpose(load3(base + 3 * idx[0]), load3(base + 3 * idx[1]), load3(base + 3 * idx[2]),
            load3(base + 3 * idx[3]), x, y, z, pad);
}
[[gnu::always_inline]] inline void load_vec3s_ahead(const double* base, const std::uint32_t* idx,
                                                    V4& x, V4& y, V4& z) {
  V4 pad;
  transpose(V4::load(base + 3 * idx[0]), V4::load(base + 3 * idx[1]), V4::load(base + 3 * idx[2]),
            V4::load(base + 3 * idx[3]), x, y, z, pad);
}
[[gnu::always_inline]] inline void load_vec3s_behind(const double* base, const std::uint32_t* idx,
                                                     V4& x, V4& y, V4& z) {
  V4 pad;
  transpose(V4::load(base + 3 * idx[0] - 1), V4::load(base + 3 * idx[1] - 1),
            V4::load(base + 3 * idx[2] - 1), V4::load(base + 3 * idx[3] - 1), pad, x, y, z);
}
[[gnu::always_inline]] inline void store_vec3s(double* base, const std::uint32_t* idx, V4 x, V4 y,
                                               V4 z) {
  V4 r0, r1, r2, r3;
  transpose(x, y, z, V4(0.0), r0, r1, r2, r3);
  store3(base + 3 * idx[0], r0), store3(base + 3 * idx[1], r1);
  store3(base + 3 * idx[2], r2), store3(base + 3 * idx[3], r3);
}
// Pair results of lanes l < n, in lane order: acc[8 i_l ..] += [f_l 0 ti_l 0] and then
// acc[8 j_l ..] -= [f_l 0 uj_l 0] (rows of 8 doubles: force, torque; uj = -tj).
[[gnu::always_inline]] inline void add_pair_rows8(double* acc, const std::uint32_t* i,
                                                  const std::uint32_t* j, int n, V4 fx, V4 fy,
                                                  V4 fz, V4 tix, V4 tiy, V4 tiz, V4 ujx, V4 ujy,
                                                  V4 ujz) {
  V4 f[4], ti[4], uj[4];
  transpose(fx, fy, fz, V4(0.0), f[0], f[1], f[2], f[3]);
  transpose(tix, tiy, tiz, V4(0.0), ti[0], ti[1], ti[2], ti[3]);
  transpose(ujx, ujy, ujz, V4(0.0), uj[0], uj[1], uj[2], uj[3]);
  for (int l = 0; l < 4; ++l) {
    if (l >= n) break;
    double* p = acc + 8 * std::size_t{i[l]};
    (V4::load(p) + f[l]).store(p);
    (V4::load(p + 4) + ti[l]).store(p + 4);
    double* q = acc + 8 * std::size_t{j[l]};
    (V4::load(q) - f[l]).store(q);
    (V4::load(q + 4) - uj[l]).store(q + 4);
  }
}
// The same with rows of 4 doubles (force only): acc[4 i_l ..] += f_l, acc[4 j_l ..] -= f_l.
[[gnu::always_inline]] inline void add_pair_rows4(double* acc, const std::uint32_t* i,
                                                  const std::uint32_t* j, int n, V4 fx, V4 fy,
                                                  V4 fz) {
  V4 f[4];
  transpose(fx, fy, fz, V4(0.0), f[0], f[1], f[2], f[3]);
  for (int l = 0; l < 4; ++l) {
    if (l >= n) break;
    double* p = acc + 4 * std::size_t{i[l]};
    (V4::load(p) + f[l]).store(p);
    double* q = acc + 4 * std::size_t{j[l]};
    (V4::load(q) - f[l]).store(q);
  }
}

#if defined(__AVX512F__) && defined(__AVX512VL__)

#define GRANBEAM_SIMD_V8 1

// GCC 12's plain forms of several AVX-512 intrinsics (sqrt, gather, unpack, insert, extract)
// pass an uninitialised "undefined" register and trip -Wuninitialized where they are inlined;
// the zero-masked forms with all lanes selected compile to the same instructions.

struct V8 {
  static constexpr int kWidth = 8;
  __m512d v;
  V8() = default;
  V8(__m512d x) : v(x) {}
  explicit V8(double s) : v(_mm512_set1_pd(s)) {}
  static V8 load(const double* p) { return _mm512_loadu_pd(p); }
  // {p[i0], ..., p[i7]}
  static V8 gather(const double* p, const std::uint32_t* i) {
    return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff,
                                    _mm256_loadu_si256(reinterpret_cast<const __m256i*>(i)), p, 8);
  }
  void store(double* p) const { _mm512_storeu_pd(p, v); }
  double lane(int i) const {
    alignas(64) double t[8];
    _mm512_store_pd(t, v);
    return t[i];
  }
};
struct M8 {
  __mmask8 m;  // bit l: lane l is true
};

[[gnu::always_inline]] inline V8 operator+(V8 a, V8 b) {
  return _mm512_add_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V8 operator-(V8 a, V8 b) {
  return _mm512_sub_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V8 operator*(V8 a, V8 b) {
  return _mm512_mul_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V8 operator/(V8 a, V8 b) {
  return _mm512_div_pd(a.v, b.v);
}
[[gnu::always_inline]] inline V8 operator-(V8 a) {  // flips the sign bit, as scalar negation does
  return _mm512_castsi512_pd(
      _mm512_xor_si512(_mm512_castpd_si512(a.v), _mm512_set1_epi64(INT64_MIN)));
}
[[gnu::always_inline]] inline V8 sqrt(V8 a) {
  return _mm512_maskz_sqrt_pd(0xff, a.v);
}
[[gnu::always_inline]] inline V8 mul_add(V8 a, V8 b, V8 c) {
  return _mm512_fmadd_pd(a.v, b.v, c.v);
}
[[gnu::always_inline]] inline V8 mul_sub(V8 a, V8 b, V8 c) {
  return _mm512_fmsub_pd(a.v, b.v, c.v);
}
[[gnu::always_inline]] inline V8 neg_mul_add(V8 a, V8 b, V8 c) {
  return _mm512_fnmadd_pd(a.v, b.v, c.v);
}
[[gnu::always_inline]] inline M8 operator<(V8 a, V8 b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)};
}
[[gnu::always_inline]] inline M8 operator>(V8 a, V8 b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)};
}
[[gnu::always_inline]] inline M8 operator<=(V8 a, V8 b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)};
}
[[gnu::always_inline]] inline M8 operator>=(V8 a, V8 b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)};
}
[[gnu::always_inline]] inline M8 not_le(V8 a, V8 b) {
  return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_NLE_UQ)};
}
[[gnu::always_inline]] inline M8 operator&&(M8 a, M8 b) {
  return {static_cast<__mmask8>(a.m & b.m)};
}
// select(m, a, b): a where m, else b.
[[gnu::always_inline]] inline V8 select(M8 m, V8 a, V8 b) {
  return _mm512_mask_blend_pd(m.m, b.v, a.v);
}
inline bool none(M8 m) {
  return m.m == 0;
}
inline unsigned bits(M8 m) {
  return m.m;
}
[[gnu::always_inline]] inline M8 lanes_below(V8, int n) {
  return {static_cast<__mmask8>(n >= 8 ? 0xff : (1u << n) - 1u)};
}

namespace detail {
// [p0|p4], [p1|p5], [p2|p6], [p3|p7] (two 4-double rows per register) <-> the 8-lane columns
// of the rows p0..p7. The same shuffles transpose either way.
[[gnu::always_inline]] inline void transpose_pairs(__m512d A, __m512d B, __m512d C, __m512d D,
                                                   __m512d& a, __m512d& b, __m512d& c, __m512d& d) {
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512d t0 = _mm512_maskz_unpacklo_pd(0xff, A, B),
                t1 = _mm512_maskz_unpackhi_pd(0xff, A, B);
  const __m512d t2 = _mm512_maskz_unpacklo_pd(0xff, C, D),
                t3 = _mm512_maskz_unpackhi_pd(0xff, C, D);
  a = _mm512_permutex2var_pd(t0, lo, t2);
  b = _mm512_permutex2var_pd(t1, lo, t3);
  c = _mm512_permutex2var_pd(t0, hi, t2);
  d = _mm512_permutex2var_pd(t1, hi, t3);
}
[[gnu::always_inline]] inline __m512d two_rows(__m256d lo, __m256d hi) {
  return _mm512_maskz_insertf64x4(0xff, _mm512_castpd256_pd512(lo), hi, 1);
}
// Rows [x_l y_l z_l 0] of lanes l as four registers [row_l | row_{l+4}], l = 0..3.
[[gnu::always_inline]] inline void rows_of(V8 x, V8 y, V8 z, __m512d r[4]) {
  transpose_pairs(x.v, y.v, z.v, _mm512_setzero_pd(), r[0], r[1], r[2], r[3]);
}
[[gnu::always_inline]] inline __m256d row(const __m512d r[4], int l) {
  return l < 4 ? _mm512_maskz_extractf64x4_pd(0xf, r[l], 0)
               : _mm512_maskz_extractf64x4_pd(0xf, r[l - 4], 1);
}
}  // namespace detail

namespace detail {
// [row idx[l] | row idx[l + 4]], rows of 4 doubles `stride` doubles apart.
[[gnu::always_inline]] inline __m512d rows_at(const double* rows, const std::uint32_t* idx, int l,
                                              std::size_t stride = 4) {
  return two_rows(_mm256_loadu_pd(rows + stride * idx[l]),
                  _mm256_loadu_pd(rows + stride * idx[l + 4]));
}
[[gnu::always_inline]] inline __m512d vec3s_at(const double* base, const std::uint32_t* idx,
                                               int l) {
  return two_rows(_mm256_maskz_loadu_pd(0x7, base + 3 * idx[l]),
                  _mm256_maskz_loadu_pd(0x7, base + 3 * idx[l + 4]));
}
// [a_l | b_l]: the low halves of a[l], b[l] for l < 4, the high halves of a[l-4], b[l-4].
[[gnu::always_inline]] inline __m512d join(const __m512d* a, const __m512d* b, int l) {
  return l < 4 ? _mm512_maskz_shuffle_f64x2(0xff, a[l], b[l], 0x44)
               : _mm512_maskz_shuffle_f64x2(0xff, a[l - 4], b[l - 4], 0xEE);
}
}  // namespace detail

[[gnu::always_inline]] inline void load_rows(const double* rows, const std::uint32_t* idx, V8& a,
                                             V8& b, V8& c, V8& d) {
  detail::transpose_pairs(detail::rows_at(rows, idx, 0), detail::rows_at(rows, idx, 1),
                          detail::rows_at(rows, idx, 2), detail::rows_at(rows, idx, 3), a.v, b.v,
                          c.v, d.v);
}
[[gnu::always_inline]] inline void load_vec3s(const double* base, const std::uint32_t* idx, V8& x,
                                              V8& y, V8& z) {
  __m512d pad;
  detail::transpose_pairs(detail::vec3s_at(base, idx, 0), detail::vec3s_at(base, idx, 1),
                          detail::vec3s_at(base, idx, 2), detail::vec3s_at(base, idx, 3), x.v, y.v,
                          z.v, pad);
}
[[gnu::always_inline]] inline void load_vec3s_ahead(const double* base, const std::uint32_t* idx,
                                                    V8& x, V8& y, V8& z) {
  __m512d pad;
  detail::transpose_pairs(detail::rows_at(base, idx, 0, 3), detail::rows_at(base, idx, 1, 3),
                          detail::rows_at(base, idx, 2, 3), detail::rows_at(base, idx, 3, 3), x.v,
                          y.v, z.v, pad);
}
[[gnu::always_inline]] inline void load_vec3s_behind(const double* base, const std::uint32_t* idx,
                                                     V8& x, V8& y, V8& z) {
  __m512d pad;
  detail::transpose_pairs(detail::rows_at(base - 1, idx, 0, 3),
                          detail::rows_at(base - 1, idx, 1, 3),
                          detail::rows_at(base - 1, idx, 2, 3),
                          detail::rows_at(base - 1, idx, 3, 3), pad, x.v, y.v, z.v);
}
[[gnu::always_inline]] inline void store_vec3s(double* base, const std::uint32_t* idx, V8 x, V8 y,
                                               V8 z) {
  __m512d r[4];
  detail::rows_of(x, y, z, r);
  for (int l = 0; l < 8; ++l) _mm256_mask_storeu_pd(base + 3 * idx[l], 0x7, detail::row(r, l));
}
[[gnu::always_inline]] inline void add_pair_rows8(double* acc, const std::uint32_t* i,
                                                  const std::uint32_t* j, int n, V8 fx, V8 fy,
                                                  V8 fz, V8 tix, V8 tiy, V8 tiz, V8 ujx, V8 ujy,
                                                  V8 ujz) {
  __m512d f[4], ti[4], uj[4];
  detail::rows_of(fx, fy, fz, f);
  detail::rows_of(tix, tiy, tiz, ti);
  detail::rows_of(ujx, ujy, ujz, uj);
  for (int l = 0; l < 8; ++l) {
    if (l >= n) break;
    double* p = acc + 8 * std::size_t{i[l]};
    _mm512_storeu_pd(p, _mm512_add_pd(_mm512_loadu_pd(p), detail::join(f, ti, l)));
    double* q = acc + 8 * std::size_t{j[l]};
    _mm512_storeu_pd(q, _mm512_sub_pd(_mm512_loadu_pd(q), detail::join(f, uj, l)));
  }
}
[[gnu::always_inline]] inline void add_pair_rows4(double* acc, const std::uint32_t* i,
                                                  const std::uint32_t* j, int n, V8 fx, V8 fy,
                                                  V8 fz) {
  __m512d f[4];
  detail::rows_of(fx, fy, fz, f);
  for (int l = 0; l < 8; ++l) {
    if (l >= n) break;
    double* p = acc + 4 * std::size_t{i[l]};
    _mm256_storeu_pd(p, _mm256_add_pd(_mm256_loadu_pd(p), detail::row(f, l)));
    double* q = acc + 4 * std::size_t{j[l]};
    _mm256_storeu_pd(q, _mm256_sub_pd(_mm256_loadu_pd(q), detail::row(f, l)));
  }
}

// Eight consecutive 3-vectors (24 doubles, "AoS") in three registers a0, a1, a2, for passes that
// work component by component without transposing:
//   spread3(s, e0, e1, e2)   the 8 per-vector scalars s over their 24 components
//   column3(a0, a1, a2, c)   component c (0, 1, 2) of the 8 vectors, lane l <- vector l
//   rows4(a0, a1, a2, w, r)  the rows [x y z w] of the 8 vectors, two per register r[0..3]
[[gnu::always_inline]] inline void spread3(V8 s, V8& e0, V8& e1, V8& e2) {
  e0 = _mm512_maskz_permutexvar_pd(0xff, _mm512_setr_epi64(0, 0, 0, 1, 1, 1, 2, 2), s.v);
  e1 = _mm512_maskz_permutexvar_pd(0xff, _mm512_setr_epi64(2, 3, 3, 3, 4, 4, 4, 5), s.v);
  e2 = _mm512_maskz_permutexvar_pd(0xff, _mm512_setr_epi64(5, 5, 6, 6, 6, 7, 7, 7), s.v);
}
[[gnu::always_inline]] inline V8 column3(V8 a0, V8 a1, V8 a2, int c) {
  // Element 3l + c of [a0 a1 a2]: the lanes whose element is below 16 from a0 | a1, then the
  // others (l >= 6 for c = 0, l >= 5 else) from a2.
  alignas(64) static constexpr std::int64_t kFirst[3][8] = {
      {0, 3, 6, 9, 12, 15, 0, 0}, {1, 4, 7, 10, 13, 0, 0, 0}, {2, 5, 8, 11, 14, 0, 0, 0}};
  alignas(64) static constexpr std::int64_t kSecond[3][8] = {
      {0, 1, 2, 3, 4, 5, 10, 13}, {0, 1, 2, 3, 4, 8, 11, 14}, {0, 1, 2, 3, 4, 9, 12, 15}};
  const __m512d t = _mm512_maskz_permutex2var_pd(0xff, a0.v, _mm512_load_si512(kFirst[c]), a1.v);
  return _mm512_maskz_permutex2var_pd(0xff, t, _mm512_load_si512(kSecond[c]), a2.v);
}
[[gnu::always_inline]] inline void rows4(V8 a0, V8 a1, V8 a2, V8 w, __m512d r[4]) {
  // Row pair k: elements 6k .. 6k + 5 of [a0 a1 a2] in lanes 0, 1, 2, 4, 5, 6, w_2k and w_2k+1
  // in lanes 3 and 7.
  r[0] = _mm512_maskz_permutex2var_pd(0xff, a0.v, _mm512_setr_epi64(0, 1, 2, 8, 3, 4, 5, 9), w.v);
  const __m512d u1 =
      _mm512_maskz_permutex2var_pd(0xff, a0.v, _mm512_setr_epi64(6, 7, 8, 0, 9, 10, 11, 0), a1.v);
  r[1] = _mm512_maskz_permutex2var_pd(0xff, u1, _mm512_setr_epi64(0, 1, 2, 10, 4, 5, 6, 11), w.v);
  const __m512d u2 =
      _mm512_maskz_permutex2var_pd(0xff, a1.v, _mm512_setr_epi64(4, 5, 6, 0, 7, 8, 9, 0), a2.v);
  r[2] = _mm512_maskz_permutex2var_pd(0xff, u2, _mm512_setr_epi64(0, 1, 2, 12, 4, 5, 6, 13), w.v);
  r[3] = _mm512_maskz_permutex2var_pd(0xff, a2.v, _mm512_setr_epi64(2, 3, 4, 14, 5, 6, 7, 15), w.v);
}
// max(b, a) lane by lane with std::max(a, b)'s result, NaN in b included (a is kept).
[[gnu::always_inline]] inline V8 max_keep(V8 a, V8 b) {
  return _mm512_maskz_max_pd(0xff, b.v, a.v);
}
inline double max_lanes(V8 a) {
  alignas(64) double t[8];
  _mm512_store_pd(t, a.v);
  double m = t[0];
  for (int l = 1; l < 8; ++l) m = std::max(m, t[l]);
  return m;
}

using Vd = V8;
using Md = M8;
#else
using Vd = V4;
using Md = M4;
#endif

// Eight running sums of selected lane values, in a fixed order whatever the vector width:
// add_selected_rotating(acc, q, m, v) adds the t-th lane of v selected by m (lanes in order) to
// sum (q + t) % 8 and returns q + (lanes selected), so that the q-th value ever selected goes to
// sum q % 8 (the Love-Weber trace of the pair kernel: touching pair q of a block in sum q % 8).
#if defined(GRANBEAM_SIMD_V8)
struct Sums8 {
  V8 v = V8(0.0);
  void store(double* p) const { v.store(p); }
};
[[gnu::always_inline]] inline unsigned add_selected_rotating(Sums8& acc, unsigned q, M8 m, V8 v) {
  // Sum L takes the compressed value (L - r) mod 8, r = q mod 8; the compression zero-fills the
  // lanes past the selected ones, and adding +0.0 leaves a sum that started at +0.0 unchanged.
  alignas(64) static constexpr std::int64_t kRotate[8][8] = {
      {0, 1, 2, 3, 4, 5, 6, 7}, {7, 0, 1, 2, 3, 4, 5, 6}, {6, 7, 0, 1, 2, 3, 4, 5},
      {5, 6, 7, 0, 1, 2, 3, 4}, {4, 5, 6, 7, 0, 1, 2, 3}, {3, 4, 5, 6, 7, 0, 1, 2},
      {2, 3, 4, 5, 6, 7, 0, 1}, {1, 2, 3, 4, 5, 6, 7, 0}};
  const __m512d c = _mm512_maskz_compress_pd(m.m, v.v);
  const __m512i idx = _mm512_load_si512(kRotate[q & 7u]);
  acc.v = _mm512_add_pd(acc.v.v, _mm512_maskz_permutexvar_pd(0xff, idx, c));
  return q + static_cast<unsigned>(__builtin_popcount(m.m));
}
#else
struct Sums8 {
  double v[8] = {};
  void store(double* p) const {
    for (int l = 0; l < 8; ++l) p[l] = v[l];
  }
};
[[gnu::always_inline]] inline unsigned add_selected_rotating(Sums8& acc, unsigned q, M4 m, V4 v) {
  const unsigned b = bits(m);
  for (int l = 0; l < 4; ++l)
    if (b >> l & 1u) acc.v[q++ & 7u] += v.lane(l);
  return q;
}
#endif

}  // namespace granbeam::simd
