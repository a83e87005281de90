#pragma once
// Grain-membrane contacts (docs/physics.md, "Membrane"): each grain against the triangles, closest
// point on the triangle (face, edge or vertex), exactly one contact per grain and membrane
// patch, the particle normal and tangential laws with the effective material, contact velocity
// and reaction force distributed with the barycentric weights of the contact point.
//
// One contact per patch: a closest point q on an edge or vertex of triangle T is a contact only
// if it is also the closest point of every other triangle containing q (q is then a local
// minimum of the distance over the surface); contacts of one grain with coinciding points (the
// same edge or vertex reported by several triangles) are kept once, by the lowest triangle.
//
// Tangential springs are stored in MembraneState by particle id and contact point; each step a
// contact takes the spring of the grain's previous contact nearest to it (within half the
// grain radius), so the spring survives as the contact slides from one triangle to the next.
//
// Candidates: the triangles within R_i + s_m of grain i. The effect rebuilds them itself when the
// largest grain displacement plus radius growth plus the largest vertex displacement since its
// last build reaches s_m (the distance from a grain centre to a triangle changes by at most the
// two displacements), and on every global rebuild. A candidate that is not hit contributes
// nothing, so the results do not depend on when the candidates were rebuilt, nor on s_m: only
// what a step costs does. So s_m follows the motion: it grows by kSkinStep at a rebuild that comes
// fewer than kShortInterval evaluations after the last, shrinks by it after more than
// kLongInterval, and stays within kMinSkinFraction and kMaxSkinFraction of the neighbour skin.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>

#include <fmt/format.h>
#include <omp.h>

#include "sim/contact/contact_point.hpp"
#include "sim/contact/contact_report.hpp"
#include "sim/contact/materials.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/contact/time_scales.hpp"
#include "sim/core/aligned.hpp"
#include "sim/engine/effect.hpp"
#include "sim/membrane/membrane_geometry.hpp"
#include "sim/neighbors/neighbor_list.hpp"

namespace granbeam {

template <class Normal, class Tangential>
class MembraneContacts final : public Effect, public ContactReport {
 public:
  MembraneContacts(MaterialTable table, int membrane_material, double neighbor_skin,
                   ContactTimeStepPolicy policy)
      : table_(std::move(table)),
        material_(membrane_material),
        neighbor_skin_(neighbor_skin),
        skin_(kSkinFraction * neighbor_skin),
        policy_(policy) {}

  // The candidate skin s_m as a fraction of the neighbour skin: the first (kSkinFraction) and the
  // bounds of the adapted ones; the rebuild intervals (evaluations) it adapts to. The candidates
  // that are no hits lie about evenly over the gaps up to s_m (paper bend at E_p = 5 MPa, s_m =
  // a quarter of the neighbour skin: 60,000 candidates, 43,000 hits) and each costs its closest
  // point every step, while a rebuild costs about two steps: a step costs least near the s_m
  // whose rebuilds come every ~150 steps (docs/performance.md). The motion is not steady (the
  // largest vertex displacement jumps within tens of steps of a rebuild, then creeps), so s_m
  // moves by a factor per rebuild rather than to a rate's estimate.
  static constexpr double kSkinFraction = 0.05;
  static constexpr double kMinSkinFraction = 0.01, kMaxSkinFraction = 0.5;
  static constexpr std::size_t kShortInterval = 100, kLongInterval = 300;
  static constexpr double kSkinStep = 1.25;

  std::string name() const override { return "membrane_contacts"; }

  // The candidate lists follow the motion themselves (motion_since_rebuild), so they ask nothing of
  // the global rebuild criterion.
  double boundary_travel(const State&) const override { return 0.0; }

  void on_rebuild(State& s, const Workspace&) override {
    adapt_skin();
    rebuild(s);
  }

  // The candidate skin s_m now; for tests.
  double candidate_skin() const { return skin_; }

  // The number of candidate rebuilds so far (global and own); for tests.
  std::size_t rebuild_count() const { return rebuilds_; }

  void add_forces(State& s, Workspace&) override {
    ++evaluations_;
    if (!(motion_since_rebuild(s) < skin_)) adapt_skin(), rebuild(s);
    if (batches_.size() < static_cast<std::size_t>(omp_get_max_threads())) size_batches();
    for (LaneBatch& b : batches_) b.n = 0;
    ParticleArrays& p = s.particles;
    MembraneState& m = s.membrane;
    const double dt = s.dt;
    // Where each grain's springs of the previous step start (history is ordered by particle).
    [[maybe_unused]] std::vector<std::uint32_t>& hb = history_begin_;
    if constexpr (Tangential::kHasHistory) {
      hb.assign(p.size() + 1, 0);
      for (std::uint32_t i : m.contact_particle) ++hb[i + 1];
      for (std::size_t i = 0; i < p.size(); ++i) hb[i + 1] += hb[i];
    }
    // A chunk of grains at a time (contacts_of): the closest point of each of their candidates,
    // V::kWidth (grain, triangle) pairs at a time across grains (a grain has ~2-10 candidates:
    // one group per grain would leave lanes empty), then each grain's contacts and the forces on
    // the grain itself, in candidate order; and, in grain order, the reactions on the vertices
    // and the compaction of the spring history over the live contacts. The new history goes to
    // buffers that are swapped with the state's (no allocation once their capacity suffices). On
    // one thread each chunk's reactions follow its contacts at once (still in cache); on several
    // they follow in a serial pass over the threads' contacts in thread order, which is grain
    // order: the same bits.
    std::vector<std::uint32_t>& h_particle = next_particle_;
    std::vector<std::uint32_t>& h_triangle = next_triangle_;
    std::vector<Vec3>& h_point = next_point_;
    std::vector<Vec3>& h_spring = next_spring_;
    h_particle.clear(), h_triangle.clear(), h_point.clear(), h_spring.clear();
    Vec3 total;
    std::size_t count = 0;
    if (omp_get_max_threads() == 1) {
      contacts_of(0, grains_.size(), p, m, dt, &total, &count);
    } else {
      // Each thread takes a contiguous run of grains with about its share of the candidates,
      // and computes their closest points and contacts itself: a grain's contacts never move
      // between cores (on the AMD VM a cache line took up to ~210 ns to move).
#pragma omp parallel
      {
        const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
        const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
        const std::size_t kc = triangle_.size();
        // The first grain whose candidates start at k or later.
        auto first_grain = [&](std::size_t k) {
          return static_cast<std::size_t>(
              std::partition_point(grains_.begin(), grains_.end(),
                                   [&](std::uint32_t i) { return offset_[i] < k; }) -
              grains_.begin());
        };
        const std::size_t g0 = first_grain(kc * t / nt), g1 = first_grain(kc * (t + 1) / nt);
        if (g0 < g1) contacts_of(g0, g1, p, m, dt, nullptr, nullptr);
      }
      for (const LaneBatch& b : batches_) reactions(b, p, m, total, count);
    }
    if constexpr (Tangential::kHasHistory) {
      m.contact_particle.swap(h_particle);
      m.contact_triangle.swap(h_triangle);
      m.contact_point.swap(h_point);
      m.contact_spring.swap(h_spring);
    }
    total_force_ = total;
    evaluated_ = true;
    count_ = count;
  }

 private:
  // One batch per thread of the team, with room for a chunk's closest points (its contacts grow
  // in contacts_of).
  void size_batches() {
    batches_.resize(std::max<std::size_t>(batches_.size(), omp_get_max_threads()));
    for (LaneBatch& b : batches_) b.geo.resize(batch_capacity_);
  }

  // How far the distance from any grain to any triangle may have shrunk since the last rebuild:
  // the largest grain displacement plus radius growth plus the largest vertex displacement. At s_m
  // a triangle that was no candidate may be within reach of a grain.
  double motion_since_rebuild(const State& s) const {
    const double grains = max_motion_since(s.particles, grain_reference_, radius_reference_);
    return grains + max_displacement_since(s.membrane.position, reference_);
  }

  // s_m for the next candidates, from the evaluations since the last rebuild (a first build, or
  // a rebuild without an evaluation since the last, keeps it).
  void adapt_skin() {
    if (evaluations_ == 0 || rebuilds_ == 0) return;
    if (evaluations_ < kShortInterval)
      skin_ = std::min(skin_ * kSkinStep, kMaxSkinFraction * neighbor_skin_);
    else if (evaluations_ > kLongInterval)
      skin_ = std::max(skin_ / kSkinStep, kMinSkinFraction * neighbor_skin_);
  }

  void rebuild(const State& s) {
    const MembraneState& m = s.membrane;
    const ParticleArrays& p = s.particles;
    ++rebuilds_;
    evaluations_ = 0;
    if (evaluated_) energy_ = contact_energy(p), evaluated_ = false;
    // No live contacts until the next evaluation (their grain indices may be stale).
    for (LaneBatch& b : batches_) b.n = 0;
    reference_ = m.position;
    grain_reference_ = p.position;
    radius_reference_ = p.radius;
    // Candidates: triangles within R_i + skin of grain i, found through a grid of triangles.
    // Each triangle is listed in the cells its bounding box covers; the cells are at least the
    // reach (largest R_i + skin) wide, so a triangle within reach of a grain's centre has a point,
    // and its box a cell, among the 3 x 3 x 3 cells around the grain's own. (Listing each
    // triangle in every cell its box grown by the reach covers, and searching the grain's cell
    // alone, finds the same candidates but lists each triangle in ~20 cells instead of ~2: on the
    // paper beam 2.07 million entries, 6.7 ms of a 10.7 ms rebuild.)
    double r_max = 0.0;
    for (double r : p.radius) r_max = std::max(r_max, r);
    const double reach = r_max + skin_;
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    for (const Vec3& x : m.position) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    lo -= Vec3{reach, reach, reach};
    hi += Vec3{reach, reach, reach};
    double cell = std::max(reach, 1e-12);
    int n[3];
    const double max_cells = 8.0 * static_cast<double>(m.triangle_count() + p.size()) + 27.0;
    for (;;) {
      for (int a = 0; a < 3; ++a)
        n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)));
      if (static_cast<double>(n[0]) * n[1] * n[2] <= max_cells) break;
      cell *= 1.26;
    }
    auto axis_cell = [&](double v, int a) {
      return std::clamp(static_cast<int>(std::floor((v - lo[a]) / cell)), 0, n[a] - 1);
    };
    const std::size_t ncell = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    const std::size_t ntri = m.triangle_count();
    // The grid lives in members reused from rebuild to rebuild: no allocation (and no page
    // faults of freshly mapped memory) once they have grown to the mesh's size.
    std::vector<std::uint32_t>& start = grid_start_;
    std::vector<std::uint32_t>& members = grid_members_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& cell_tri = grid_cell_tri_;
    start.assign(ncell + 1, 0);
    cell_tri.clear();
    // Per triangle, a sphere around it (centre: the centroid; radius: the farthest vertex): a
    // grain farther than cut + radius from the centre is farther than cut from the triangle.
    sphere_centre_.resize(ntri);
    sphere_radius_.resize(ntri);
    for (std::uint32_t t = 0; t < ntri; ++t) {
      const Vec3* v[3] = {&m.position[m.triangles[3 * t]], &m.position[m.triangles[3 * t + 1]],
                          &m.position[m.triangles[3 * t + 2]]};
      Vec3 a = *v[0], b = a;
      for (int k = 1; k < 3; ++k) {
        const Vec3& x = *v[k];
        a = {std::min(a.x, x.x), std::min(a.y, x.y), std::min(a.z, x.z)};
        b = {std::max(b.x, x.x), std::max(b.y, x.y), std::max(b.z, x.z)};
      }
      const Vec3 centre = (*v[0] + *v[1] + *v[2]) * (1.0 / 3.0);
      sphere_centre_[t] = centre;
      sphere_radius_[t] = std::sqrt(
          std::max({norm2(*v[0] - centre), norm2(*v[1] - centre), norm2(*v[2] - centre)}));
      int c0[3], c1[3];
      for (int d = 0; d < 3; ++d) c0[d] = axis_cell(a[d], d), c1[d] = axis_cell(b[d], d);
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int x = c0[0]; x <= c1[0]; ++x)
            cell_tri.emplace_back(static_cast<std::uint32_t>((z * n[1] + y) * n[0] + x), t);
    }
    for (const auto& ct : cell_tri) ++start[ct.first + 1];
    for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    members.resize(cell_tri.size());
    grid_fill_.assign(start.begin(), start.end() - 1);
    for (const auto& ct : cell_tri) members[grid_fill_[ct.first]++] = ct.second;
    // Which grain last tested each triangle (a triangle in several of a grain's cells is tested
    // once).
    tested_by_.assign(ntri, std::numeric_limits<std::uint32_t>::max());
    offset_.assign(p.size() + 1, 0);
    triangle_.clear();
    grains_.clear();
    constexpr int W = kLanes;
    const double* xv = &m.position.data()->x;
    std::vector<std::uint32_t>& near = near_triangles_;
    candidate_grain_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      const int cx = axis_cell(x.x, 0), cy = axis_cell(x.y, 1), cz = axis_cell(x.z, 2);
      const double cut = p.radius[i] + skin_;
      // The triangles of the 3 x 3 x 3 cells that pass the sphere test, each once. The sphere
      // test has a relative margin far above its round-off: it only skips triangles the exact
      // test below would reject.
      near.clear();
      const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, n[0] - 1);
      for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, n[2] - 1); ++z)
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, n[1] - 1); ++y) {
          // The row's 3 cells are contiguous in the grid.
          const std::size_t row = (static_cast<std::size_t>(z) * n[1] + y) * n[0];
          for (std::uint32_t k = start[row + x0]; k < start[row + x1 + 1]; ++k) {
            const std::uint32_t t = members[k];
            if (tested_by_[t] == i) continue;
            tested_by_[t] = static_cast<std::uint32_t>(i);
            const double lim = (cut + sphere_radius_[t]) * (1.0 + 1e-9);
            if (norm2(x - sphere_centre_[t]) <= lim * lim) near.push_back(t);
          }
        }
      // The exact test, V::kWidth triangles at a time (closest_points_on_triangles: the bits of
      // closest_point_on_triangle); the last group repeats its last triangle in unused lanes.
      const std::size_t first = triangle_.size();
      const V px(x.x), py(x.y), pz(x.z), cut2(cut * cut);
      const std::size_t nn = near.size();
      for (std::size_t k = 0; k < nn; k += W) {
        const int valid = static_cast<int>(std::min<std::size_t>(W, nn - k));
        alignas(64) std::uint32_t ia[W], ib[W], ic[W];
        for (int l = 0; l < W; ++l) {
          const std::size_t c = 3 * static_cast<std::size_t>(near[k + std::min(l, valid - 1)]);
          ia[l] = m.triangles[c], ib[l] = m.triangles[c + 1], ic[l] = m.triangles[c + 2];
        }
        const TrianglePoints<V> q = closest_points_on_triangles(px, py, pz, xv, ia, ib, ic);
        const V dx = px - q.x, dy = py - q.y, dz = pz - q.z;
        for (unsigned in = simd::bits(dx * dx + dy * dy + dz * dz < cut2) & ((1u << valid) - 1u);
             in != 0; in &= in - 1)
          triangle_.push_back(near[k + static_cast<std::size_t>(__builtin_ctz(in))]);
      }
      // Candidates in ascending triangle order, whatever the cells' order.
      std::sort(triangle_.begin() + static_cast<std::ptrdiff_t>(first), triangle_.end());
      candidate_grain_.resize(triangle_.size(), static_cast<std::uint32_t>(i));
      offset_[i + 1] = static_cast<std::uint32_t>(triangle_.size());
      if (offset_[i + 1] > offset_[i]) grains_.push_back(static_cast<std::uint32_t>(i));
    }
    tv_.resize(3 * triangle_.size());
    for (std::size_t k = 0; k < triangle_.size(); ++k)
      for (int j = 0; j < 3; ++j) tv_[3 * k + j] = m.triangles[3 * triangle_[k] + j];
    // Per candidate and vertex of its triangle: the grain's other candidates with that vertex,
    // as bits of their place among the grain's candidates (grains with at most kMaskBits).
    vertex_mask_.assign(3 * triangle_.size(), 0);
    for (const std::uint32_t i : grains_) {
      const std::uint32_t k0 = offset_[i], k1 = offset_[i + 1];
      if (k1 - k0 > kMaskBits) continue;
      for (std::uint32_t k = k0; k < k1; ++k)
        for (int j = 0; j < 3; ++j) {
          std::uint64_t bits = 0;
          for (std::uint32_t l = k0; l < k1; ++l)
            if (l != k && has_vertex(l, tv_[3 * std::size_t{k} + j]))
              bits |= std::uint64_t{1} << (l - k0);
          vertex_mask_[3 * std::size_t{k} + j] = bits;
        }
    }
    flags_.assign(triangle_.size(), 0);
    hit_.assign(triangle_.size(), 0);
    hit_end_.assign(grains_.size(), 0);
    // Each thread's closest points of a chunk: a chunk is any kChunk consecutive grains of
    // grains_ (a thread's chunks start at its first grain).
    batch_capacity_ = 0;
    for (std::size_t g = 0; g < grains_.size(); ++g) {
      const std::size_t e = std::min(grains_.size(), g + kChunk);
      batch_capacity_ =
          std::max<std::size_t>(batch_capacity_, offset_[grains_[e - 1] + 1] - offset_[grains_[g]]);
    }
    batch_capacity_ += kLanes;
    size_batches();
  }

 public:
  std::vector<StabilityLimit> stability_limits(const State& s) const override {
    const ParticleArrays& p = s.particles;
    const MembraneState& m = s.membrane;
    double m_vertex = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < m.size(); ++v)
      if (!m.fixed[v]) m_vertex = std::min(m_vertex, m.mass[v]);
    std::vector<double> r_min(table_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i)
      r_min[p.material[i]] = std::min(r_min[p.material[i]], p.radius[i]);
    std::vector<StabilityLimit> out;
    for (int a = 0; a < table_.size(); ++a) {
      if (!std::isfinite(r_min[a])) continue;
      // The lightest contact: the smallest grain on a free vertex (barycentric weight 1).
      const double mg =
          table_.material(a).density * 4.0 / 3.0 * std::numbers::pi * std::pow(r_min[a], 3);
      const double m_eff = std::isfinite(m_vertex) ? mg * m_vertex / (mg + m_vertex) : mg;
      const double t_c = Normal::contact_time(
          m_eff, r_min[a], table_.pair(a, material_).effective_modulus, policy_.reference_speed);
      out.push_back({name(),
                     fmt::format("{} t_c = {:.4g} s of '{}' on the membrane at {:.3g} m/s",
                                 Normal::kContactTimeName, t_c, table_.material(a).name,
                                 policy_.reference_speed),
                     policy_.limit_fraction * t_c, policy_.auto_fraction * t_c});
    }
    return out;
  }

  // The Hertz energy of the live contacts of the last force evaluation, summed in grain order
  // when asked for (output frames), not in every step.
  double potential_energy(const State& s, const Workspace&) const override {
    return evaluated_ ? contact_energy(s.particles) : energy_;
  }

  std::vector<Observable> observables(const State&) const override {
    return {{"membrane/contact_count", "1", {static_cast<double>(count_)}},
            {"membrane/contact_force", "N", {total_force_.x, total_force_.y, total_force_.z}}};
  }

  std::size_t allocated_bytes(const State& s) const override {
    const MembraneState& m = s.membrane;
    return offset_.capacity() * 4 + triangle_.capacity() * 4 + flags_.capacity() +
           grains_.capacity() * 4 + (tv_.capacity() + candidate_grain_.capacity()) * 4 +
           vertex_mask_.capacity() * 8 + (hit_.capacity() + hit_end_.capacity()) * 4 +
           (reference_.capacity() + grain_reference_.capacity()) * sizeof(Vec3) +
           radius_reference_.capacity() * sizeof(double) + history_begin_.capacity() * 4 +
           (next_particle_.capacity() + next_triangle_.capacity()) * 4 +
           (next_point_.capacity() + next_spring_.capacity()) * sizeof(Vec3) +
           m.contact_particle.capacity() * 4 + m.contact_triangle.capacity() * 4 +
           (m.contact_point.capacity() + m.contact_spring.capacity()) * sizeof(Vec3) +
           (grid_start_.capacity() + grid_members_.capacity() + grid_fill_.capacity()) * 4 +
           grid_cell_tri_.capacity() * 8 + sphere_centre_.capacity() * sizeof(Vec3) +
           sphere_radius_.capacity() * sizeof(double) +
           (tested_by_.capacity() + near_triangles_.capacity()) * 4 + batch_bytes();
  }

  std::size_t batch_bytes() const {
    std::size_t b = batches_.capacity() * sizeof(LaneBatch);
    for (const LaneBatch& l : batches_)
      b += (l.k.capacity() + l.i.capacity()) * 4 + l.live.capacity() * sizeof(Slot) +
           l.geo.capacity() * sizeof(Geo);
    return b;
  }

  // The live contacts of the last force evaluation; for tests.
  std::size_t active_contacts() const {
    return count_;
  }

  // Sum of the elastic energies of the live contacts, in grain and hit order.
  double contact_energy(const ParticleArrays& p) const {
    double e = 0.0;
    for (const LaneBatch& b : batches_)
      for (std::size_t a = 0; a < b.n; ++a)
        e += Normal::elastic_energy(table_.pair(p.material[b.i[a]], material_), b.live[a].sqrt_reff,
                                    b.live[a].xi);
    return e;
  }

  // Grains with more candidates than this take the local-minimum tests by scanning their hits
  // (at most kMaskBits, the default; 0: every grain); for tests of the two ways.
  void set_mask_limit(std::uint32_t candidates) {
    mask_limit_ = std::min(candidates, kMaskBits);
  }

  // The candidate triangles of grain i since the last rebuild, ascending; for tests.
  std::span<const std::uint32_t> candidates(std::size_t i) const {
    return {triangle_.data() + offset_[i], triangle_.data() + offset_[i + 1]};
  }

  // Live contacts of the last force evaluation, in grain order: f . (contact point - centre).
  double love_weber_trace(const State& s) const override {
    const ParticleArrays& p = s.particles;
    double t = 0.0;
    for (const LaneBatch& b : batches_)
      for (std::size_t a = 0; a < b.n; ++a)
        t += dot(b.live[a].f, b.live[a].point - p.position[b.i[a]]);
    return t;
  }

 private:
  // A live contact: its closest point, force, torque and spring.
  struct Slot {
    Vec3 f, torque, point, spring;
    double w[3] = {0.0, 0.0, 0.0};
    double distance = 0.0, xi = 0.0, sqrt_reff = 0.0;
  };
  static constexpr std::uint8_t kHit = 1, kActive = 2;
  // A hit's flags also hold its point's place on the triangle, from the pattern of weights that
  // are exactly zero (bit j: w_j == 0): 0 the face; 1 + j the edge (j, j + 1) (one zero, opposite
  // vertex j + 2); 4 + j vertex j (two zeros). Three zeros cannot occur (the weights sum to 1).
  static constexpr std::uint8_t kPlace[8] = {0, 2, 3, 6, 1, 5, 4, 0};
  // A slot as 3-vectors (contact_lanes stores f, torque and spring through them): f, torque,
  // point, spring, w, then distance, xi and sqrt_reff.
  static constexpr int kForce = 0, kTorque = 1, kSpring = 3, kSlotVec3 = 6;
  static_assert(sizeof(Slot) == kSlotVec3 * sizeof(Vec3) && offsetof(Slot, f) == 0 &&
                offsetof(Slot, torque) == kTorque * sizeof(Vec3) &&
                offsetof(Slot, spring) == kSpring * sizeof(Vec3) && sizeof(Vec3) == 24);

  // A hit's closest point (a cache line).
  struct alignas(64) Geo {
    Vec3 point;
    double w[3];
    double distance;
  };

  // One thread's live contacts of the evaluation (their candidate k, grain i and slot), in grain
  // and hit order, with a group of padding; and the closest points of its chunk's candidates
  // (sized at each rebuild: no allocation in a step). A cache line each: the threads write their
  // own counts.
  struct alignas(64) LaneBatch {
    std::vector<std::uint32_t> k, i;
    std::vector<Slot> live;
    std::vector<Geo, AlignedAllocator<Geo>> geo;  // per candidate of the chunk, valid for hits
    std::size_t n = 0;
  };

  // Whether candidate l's triangle has vertex v.
  bool has_vertex(std::uint32_t l, std::uint32_t v) const {
    const std::uint32_t* t = &tv_[3 * static_cast<std::size_t>(l)];
    return t[0] == v || t[1] == v || t[2] == v;
  }

  using V = simd::Vd;
  static constexpr int kLanes = V::kWidth;
  // Grains with at most this many candidates take the local-minimum tests through bit masks.
  static constexpr std::uint32_t kMaskBits = 64;

  // Grains grains_[g0 .. g1): closest points, contacts and the forces on the grains, a chunk of
  // kChunk grains at a time (the closest points of a chunk's candidates, then its grains: their
  // slots are still in cache); with total and count, each grain's reactions follow its contacts.
  // A chunk's live contacts are evaluated kLanes at a time (contact_lanes): each grain's
  // contacts and their springs first (grain_contacts), then the laws of the whole chunk, then
  // each grain's forces and reactions, in the order of the scalar loop.
  static constexpr std::size_t kChunk = 32;
  void contacts_of(std::size_t g0, std::size_t g1, ParticleArrays& p, MembraneState& m, double dt,
                   Vec3* total, std::size_t* count) {
    if (g0 >= g1) return;
    LaneBatch& batch = batches_[static_cast<std::size_t>(omp_get_thread_num())];
    // Room for a contact per candidate of the grains and a group of padding (allocated only while
    // the thread's share of the candidates grows).
    if (const std::size_t need = offset_[grains_[g1 - 1] + 1] - offset_[grains_[g0]] + kLanes;
        batch.live.size() < need)
      batch.k.resize(need), batch.i.resize(need), batch.live.resize(need);
    for (std::size_t c0 = g0; c0 < g1; c0 += kChunk) {
      const std::size_t c1 = std::min(g1, c0 + kChunk);
      const std::size_t k0 = offset_[grains_[c0]], k1 = offset_[grains_[c1 - 1] + 1];
      Geo* const geo = batch.geo.data();
      for (std::size_t k = k0; k < k1; k += kLanes) closest_points(k, k1, p, m, geo + (k - k0));
      const std::size_t first = batch.n;
      for (std::size_t g = c0; g < c1; ++g)
        grain_contacts(static_cast<std::uint32_t>(g), p, m, batch, static_cast<std::uint32_t>(k0));
      contact_lanes(batch, first, p, m, dt);
      batch_sums(batch, first, p, m, total, count);
    }
  }

  // The batch's contacts from first on in its order (grains in order, each grain's live contacts
  // in hit order): their forces and torques summed on the grains and, with total and count, their
  // reactions as reactions() gives them (the grains' and the vertices' sums are disjoint, so
  // each keeps the order of a grain-by-grain pass).
  void batch_sums(const LaneBatch& batch, std::size_t first, ParticleArrays& p, MembraneState& m,
                  Vec3* total, std::size_t* count) {
    for (std::size_t e = first; e < batch.n; ++e) {
      const std::uint32_t k = batch.k[e], i = batch.i[e];
      const Slot& c = batch.live[e];
      p.force[i] += c.f;
      if constexpr (Tangential::kHasHistory) p.torque[i] += c.torque;
      if (!total) continue;
      for (int j = 0; j < 3; ++j) m.force[tv_[3 * std::size_t{k} + j]] -= c.f * c.w[j];
      *total -= c.f;
      ++*count;
      if constexpr (Tangential::kHasHistory) {
        next_particle_.push_back(p.id[i]);
        next_triangle_.push_back(triangle_[k]);
        next_point_.push_back(c.point);
        next_spring_.push_back(c.spring);
      }
    }
  }

  // The live contacts of one thread: their reactions on the triangles' vertices (minus the force
  // times each barycentric weight), their sum and count, and their springs appended to the new
  // history.
  void reactions(const LaneBatch& b, const ParticleArrays& p, MembraneState& m, Vec3& total,
                 std::size_t& count) {
    for (std::size_t e = 0; e < b.n; ++e) {
      const std::uint32_t k = b.k[e], i = b.i[e];
      const Slot& c = b.live[e];
      for (int j = 0; j < 3; ++j) m.force[tv_[3 * std::size_t{k} + j]] -= c.f * c.w[j];
      total -= c.f;
      ++count;
      if constexpr (Tangential::kHasHistory) {
        next_particle_.push_back(p.id[i]);
        next_triangle_.push_back(triangle_[k]);
        next_point_.push_back(c.point);
        next_spring_.push_back(c.spring);
      }
    }
  }

  // Candidates k .. min(k + kLanes, end) - 1 (any grains; a short group repeats its last
  // candidate in the unused lanes): the closest point of each to its grain's centre; a hit (closer
  // than the grain's radius) gets kHit and its point, weights and distance in geo[0 ..), any other
  // candidate flag 0.
  void closest_points(std::size_t k, std::size_t end, const ParticleArrays& p,
                      const MembraneState& m, Geo* geo) {
    constexpr int W = kLanes;
    const int valid = static_cast<int>(std::min<std::size_t>(W, end - k));
    alignas(64) std::uint32_t ia[W], ib[W], ic[W], ig[W];
    for (int l = 0; l < W; ++l) {
      const std::size_t kl = k + static_cast<std::size_t>(std::min(l, valid - 1));
      ia[l] = tv_[3 * kl], ib[l] = tv_[3 * kl + 1], ic[l] = tv_[3 * kl + 2];
      ig[l] = candidate_grain_[kl];
    }
    V px, py, pz;
    simd::load_vec3s(&p.position.data()->x, ig, px, py, pz);
    const V r = V::gather(p.radius.data(), ig);
    const TrianglePoints<V> q =
        closest_points_on_triangles(px, py, pz, &m.position.data()->x, ia, ib, ic);
    const V dx = px - q.x, dy = py - q.y, dz = pz - q.z;
    const V dd = dx * dx + dy * dy + dz * dz;
    std::uint8_t* const flags = flags_.data() + k;
    for (int l = 0; l < valid; ++l) flags[l] = 0;
    // sqrt(d2) < r is impossible when d2 exceeds r^2 by more than the rounding of either side:
    // the square root is taken for the near lanes only. Lanes that may be hits: not
    // d2 > r^2 (1 + 1e-12) (a NaN goes on to the test below, which drops it).
    unsigned near = ~simd::bits(dd > r * r * V(1.0 + 1e-12)) & ((1u << valid) - 1u);
    if (near == 0) return;
    alignas(64) double d2[W], w0[W], w1[W], w2[W], qx[W], qy[W], qz[W], rr[W];
    dd.store(d2), r.store(rr);
    q.w0.store(w0), q.w1.store(w1), q.w2.store(w2);
    q.x.store(qx), q.y.store(qy), q.z.store(qz);
    for (; near != 0; near &= near - 1) {
      const int l = __builtin_ctz(near);
      const double distance = std::sqrt(d2[l]);
      if (!(distance < rr[l])) continue;
      // Where on its triangle the point lies (the weights that are exactly zero), for the
      // local-minimum tests.
      flags[l] = static_cast<std::uint8_t>(
          kHit | kPlace[(w0[l] == 0.0) | (w1[l] == 0.0) << 1 | (w2[l] == 0.0) << 2] << 2);
      Geo& c = geo[l];
      c.point = {qx[l], qy[l], qz[l]};
      c.w[0] = w0[l], c.w[1] = w1[l], c.w[2] = w2[l];
      c.distance = distance;
    }
  }

  // Grain grains_[g]: its hits (candidates closer than its radius) go to hit_[offset_[i]..) in
  // candidate order, hit_end_[g] marks their end; the live contacts among them get kActive, the
  // spring they continue in their slot, and their place in the batch (in hit order).
  void grain_contacts(std::uint32_t g, const ParticleArrays& p, const MembraneState& m,
                      LaneBatch& batch, std::uint32_t kc) {
    const std::uint32_t i = grains_[g];
    const double r = p.radius[i];
    const std::uint32_t k0 = offset_[i], k1 = offset_[i + 1];
    const Geo* const geo = batch.geo.data();
    std::uint8_t* const flags = flags_.data();
    std::uint32_t* const hits = hit_.data() + k0;
    std::uint32_t nh = 0;
    // 1. The hits (candidates closer than the radius, closest_points), in candidate order,
    // without a branch per candidate; and, for the masks, as bits.
    const double tol = 1e-9 * r, tol2 = tol * tol;
    if (k1 - k0 <= mask_limit_) {
      std::uint64_t hit_bits = 0;
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t h = flags[k] & kHit;
        hits[nh] = k, nh += h;
        hit_bits |= std::uint64_t{h} << (k - k0);
      }
      hit_end_[g] = k0 + nh;
      // 2. Local minima only, each once. Coincidence tolerance: far above round-off of the
      // closest point, far below any distance between two distinct contacts of one grain.
      local_minima_by_masks(k0, nh, hit_bits, tol2, geo, kc);
    } else {
      for (std::uint32_t k = k0; k < k1; ++k) {
        hits[nh] = k;
        nh += flags[k] & kHit;
      }
      hit_end_[g] = k0 + nh;
      local_minima_by_scan(k0, nh, tol2, geo, kc);
    }
    // 3. The live contacts into the batch, with their closest points; each takes the previous
    // spring of this grain nearest to its point, if close enough (a spring is taken once).
    [[maybe_unused]] std::uint64_t used = 0;  // previous springs already taken (bit per entry)
    for (std::uint32_t a = 0; a < nh; ++a) {
      const std::uint32_t k = hits[a];
      if (!(flags[k] & kActive)) continue;
      const Geo& q = geo[k - kc];
      Slot& c = batch.live[batch.n];
      c.point = q.point;
      c.w[0] = q.w[0], c.w[1] = q.w[1], c.w[2] = q.w[2];
      c.distance = q.distance;
      if constexpr (Tangential::kHasHistory) {
        const std::uint32_t h0 = history_begin_[i], h1 = history_begin_[i + 1];
        double best = 0.25 * r * r;
        std::uint32_t pick = h1;
        for (std::uint32_t h = h0; h < h1 && h - h0 < 64; ++h) {
          const double d2 = norm2(m.contact_point[h] - c.point);
          if (!(used >> (h - h0) & 1u) && d2 < best) best = d2, pick = h;
        }
        c.spring = Vec3{};
        if (pick < h1) {
          c.spring = m.contact_spring[pick];
          used |= std::uint64_t{1} << (pick - h0);
        }
      }
      batch.k[batch.n] = k;
      batch.i[batch.n] = i;
      ++batch.n;
    }
  }

  // Step 2 of grain_contacts for a grain whose hits are hit_[k0 .. k0 + nh), their closest
  // points in geo (candidate kc first): each hit's test against the other hits, by scanning them
  // (any number of candidates).
  void local_minima_by_scan(std::uint32_t k0, std::uint32_t nh, double tol2, const Geo* geo,
                            std::uint32_t kc) {
    auto point = [&](std::uint32_t l) -> const Vec3& { return geo[l - kc].point; };
    std::uint8_t* const flags = flags_.data();
    const std::uint32_t* const hits = hit_.data() + k0;
    for (std::uint32_t a = 0; a < nh; ++a) {
      const std::uint32_t k = hits[a];
      const Geo& c = geo[k - kc];
      const std::uint32_t* tk = &tv_[3 * static_cast<std::size_t>(k)];
      const int place = flags[k] >> 2;  // kPlace: the face, an edge or a vertex
      bool valid = true;
      if (place >= 1 && place <= 3) {  // on the edge opposite the vertex of zero weight
        const int j = place - 1;       // edge (j, j+1)
        const std::uint32_t ea = tk[j], eb = tk[(j + 1) % 3];
        // The triangle across the edge (one, on a manifold mesh), if it is a hit.
        for (std::uint32_t b = 0; b < nh; ++b) {
          const std::uint32_t l = hits[b];
          if (l != k && has_vertex(l, ea) && has_vertex(l, eb)) {
            valid = norm2(point(l) - c.point) <= tol2;
            break;
          }
        }
      } else if (place >= 4) {  // on a vertex: every triangle of its fan that is hit must agree
        const std::uint32_t v = tk[place - 4];
        for (std::uint32_t b = 0; b < nh && valid; ++b) {
          const std::uint32_t l = hits[b];
          if (l != k && has_vertex(l, v)) valid = norm2(point(l) - c.point) <= tol2;
        }
      }
      for (std::uint32_t b = 0; b < a && valid; ++b) {
        const std::uint32_t l = hits[b];
        if ((flags[l] & kActive) && norm2(point(l) - c.point) <= tol2) valid = false;
      }
      if (valid) flags[k] = kActive;
    }
  }

  // The same tests through the grain's vertex masks (at most kMaskBits candidates): the hits
  // sharing an edge or vertex with a hit, and the live contacts before it, as bits; in a mask
  // the lowest bit is the first of them in hit order, so the result is the scan's.
  void local_minima_by_masks(std::uint32_t k0, std::uint32_t nh, std::uint64_t hit_bits,
                             double tol2, const Geo* geo, std::uint32_t kc) {
    auto point = [&](std::uint32_t l) -> const Vec3& { return geo[l - kc].point; };
    std::uint8_t* const flags = flags_.data();
    const std::uint32_t* const hits = hit_.data() + k0;
    std::uint64_t live_bits = 0;
    for (std::uint32_t a = 0; a < nh; ++a) {
      const std::uint32_t k = hits[a];
      const Geo& c = geo[k - kc];
      const std::uint64_t* vm = &vertex_mask_[3 * static_cast<std::size_t>(k)];
      const int place = flags[k] >> 2;  // kPlace: the face, an edge or a vertex
      bool valid = true;
      if (place >= 1 && place <= 3) {  // on the edge opposite the vertex of zero weight
        const int j = place - 1;       // edge (j, j+1)
        // The triangle across the edge (one, on a manifold mesh), if it is a hit.
        if (const std::uint64_t across = vm[j] & vm[(j + 1) % 3] & hit_bits; across != 0)
          valid = norm2(point(k0 + static_cast<std::uint32_t>(__builtin_ctzll(across))) -
                        c.point) <= tol2;
      } else if (place >= 4) {  // on a vertex: every triangle of its fan that is hit must agree
        const int j = place - 4;
        for (std::uint64_t fan = vm[j] & hit_bits; fan != 0 && valid; fan &= fan - 1)
          valid =
              norm2(point(k0 + static_cast<std::uint32_t>(__builtin_ctzll(fan))) - c.point) <= tol2;
      }
      for (std::uint64_t live = live_bits; live != 0 && valid; live &= live - 1)
        if (norm2(point(k0 + static_cast<std::uint32_t>(__builtin_ctzll(live))) - c.point) <= tol2)
          valid = false;
      if (valid) flags[k] = kActive, live_bits |= std::uint64_t{1} << (k - k0);
    }
  }

  // The forces of the batch's contacts from first on into their slots: kLanes at a time with
  // contact_force_lanes (whose lanes have contact_force's bits), a group whose grains differ in
  // material or that holds a contact with its grain's centre on the surface one contact at a time
  // (scalar_contact). The last group repeats its last contact in the unused lanes, which store
  // the same results twice.
  void contact_lanes(LaneBatch& batch, std::size_t first, const ParticleArrays& p,
                     const MembraneState& m, double dt) {
    constexpr int W = kLanes;
    const std::size_t n = batch.n;
    if (n == first) return;
    for (std::size_t e = n; (e - first) % W != 0; ++e)
      batch.k[e] = batch.k[n - 1], batch.i[e] = batch.i[n - 1];
    Slot* const slot = batch.live.data();
    // Slot fields as 3-vectors of the slot array: a slot is kSlotVec3 of them.
    double* const base = &slot->f.x;
    for (std::size_t s = first; s < n; s += W) {
      const std::uint32_t* const ks = &batch.k[s];
      const std::uint32_t* const is = &batch.i[s];
      const int material = p.material[is[0]];
      bool plain = true;
      alignas(64) double qx[W], qy[W], qz[W], d[W], w0[W], w1[W], w2[W];
      alignas(64) std::uint32_t ia[W], ib[W], ic[W], kv[W];
      for (int l = 0; l < W; ++l) {
        const std::size_t e = std::min(s + static_cast<std::size_t>(l), n - 1);
        const Slot& c = slot[e];
        plain = plain && p.material[is[l]] == material && c.distance > 0.0;
        qx[l] = c.point.x, qy[l] = c.point.y, qz[l] = c.point.z, d[l] = c.distance;
        w0[l] = c.w[0], w1[l] = c.w[1], w2[l] = c.w[2];
        const std::uint32_t* v = &tv_[3 * static_cast<std::size_t>(ks[l])];
        ia[l] = v[0], ib[l] = v[1], ic[l] = v[2];
        kv[l] = static_cast<std::uint32_t>(kSlotVec3 * e);
      }
      if (!plain) {
        const std::size_t end = std::min<std::size_t>(n, s + W);
        for (std::size_t e = s; e < end; ++e)
          scalar_contact(slot[e], batch.k[e], batch.i[e], p, m, dt);
        continue;
      }
      const ContactParameters& cp = table_.pair(material, material_);
      V x, y, z;
      simd::load_vec3s(&p.position.data()->x, is, x, y, z);
      const V r = V::gather(p.radius.data(), is);
      const V dist = V::load(d);
      const V inv = V(1.0) / dist;
      ContactLanes<V> pt;
      pt.n = {(x - V::load(qx)) * inv, (y - V::load(qy)) * inv, (z - V::load(qz)) * inv};
      pt.xi = r - dist;
      pt.sqrt_xi = simd::sqrt(pt.xi), pt.sqrt_reff = simd::sqrt(r);
      // The contact point's velocity and 1 / its mass, summed over the vertices from zero (the
      // scalar loop's order and its +0 start).
      const V a0 = V::load(w0), a1 = V::load(w1), a2 = V::load(w2);
      const V zero(0.0);
      V u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z;
      simd::load_vec3s(&m.velocity.data()->x, ia, u0x, u0y, u0z);
      simd::load_vec3s(&m.velocity.data()->x, ib, u1x, u1y, u1z);
      simd::load_vec3s(&m.velocity.data()->x, ic, u2x, u2y, u2z);
      const V vqx = ((zero + u0x * a0) + u1x * a1) + u2x * a2;
      const V vqy = ((zero + u0y * a0) + u1y * a1) + u2y * a2;
      const V vqz = ((zero + u0z * a0) + u1z * a1) + u2z * a2;
      V vx, vy, vz;
      simd::load_vec3s(&p.velocity.data()->x, is, vx, vy, vz);
      pt.v_rel = {vx - vqx, vy - vqy, vz - vqz};
      Lanes3<V> spr;
      [[maybe_unused]] V lever;
      if constexpr (Tangential::kHasHistory) {
        const V inv_mc = ((zero + a0 * a0 * V::gather(m.inv_mass.data(), ia)) +
                          a1 * a1 * V::gather(m.inv_mass.data(), ib)) +
                         a2 * a2 * V::gather(m.inv_mass.data(), ic);
        // The lever arm to the middle of the overlap.
        lever = r - V(0.5) * pt.xi;
        V ox, oy, oz;
        simd::load_vec3s(&p.angular_velocity.data()->x, is, ox, oy, oz);
        pt.spin = {ox * lever, oy * lever, oz * lever};
        pt.m_eff = V(1.0) / (V::gather(p.inv_mass.data(), is) + inv_mc);
        simd::load_vec3s(base + 3 * kSpring, kv, spr.x, spr.y, spr.z);
      }
      const ContactForceLanes<V> cf =
          contact_force_lanes<Normal, Tangential, PlainArithmetic>(cp, pt, V(dt), spr);
      simd::store_vec3s(base + 3 * kForce, kv, cf.f.x, cf.f.y, cf.f.z);
      if constexpr (Tangential::kHasHistory) {
        simd::store_vec3s(base + 3 * kSpring, kv, spr.x, spr.y, spr.z);
        const V ml = -lever;
        simd::store_vec3s(base + 3 * kTorque, kv, cf.n_x_ft.x * ml, cf.n_x_ft.y * ml,
                          cf.n_x_ft.z * ml);
      }
      alignas(64) double xi[W], sr[W];
      pt.xi.store(xi), pt.sqrt_reff.store(sr);
      for (int l = 0; l < W; ++l) {
        Slot& c = slot[std::min(s + static_cast<std::size_t>(l), n - 1)];
        c.xi = xi[l], c.sqrt_reff = sr[l];
      }
    }
  }

  // One live contact's force into its slot (its spring already there), contact_force itself.
  void scalar_contact(Slot& c, std::uint32_t k, std::uint32_t i, const ParticleArrays& p,
                      const MembraneState& m, double dt) {
    const Vec3 x = p.position[i];
    const double r = p.radius[i];
    const double sqrt_reff = std::sqrt(r);  // R_eff = R against the membrane
    const std::uint32_t* v = &tv_[3 * static_cast<std::size_t>(k)];
    Vec3 nrm;
    if (c.distance > 0.0) {
      nrm = (x - c.point) * (1.0 / c.distance);
    } else {  // centre on the surface: push inwards
      nrm = normalized(area_vector(m.position[v[0]], m.position[v[1]], m.position[v[2]])) * -1.0;
    }
    ContactPoint pt;
    pt.n = nrm;
    pt.xi = r - c.distance;
    pt.sqrt_xi = std::sqrt(pt.xi), pt.sqrt_reff = sqrt_reff;
    Vec3 v_q;
    double inv_mc = 0.0;
    for (int j = 0; j < 3; ++j) {
      v_q += m.velocity[v[j]] * c.w[j];
      inv_mc += c.w[j] * c.w[j] * m.inv_mass[v[j]];
    }
    pt.v_rel = p.velocity[i] - v_q;
    const ContactParameters& cp = table_.pair(p.material[i], material_);
    // The lever arm to the middle of the overlap.
    [[maybe_unused]] const double l = r - 0.5 * pt.xi;
    if constexpr (Tangential::kHasHistory) {
      pt.spin = p.angular_velocity[i] * l;
      pt.m_eff = 1.0 / (p.inv_mass[i] + inv_mc);
    }
    const ContactForce cf =
        contact_force<Normal, Tangential, PlainArithmetic>(cp, pt, dt, c.spring);
    c.f = cf.f;
    c.xi = pt.xi, c.sqrt_reff = sqrt_reff;
    if constexpr (Tangential::kHasHistory) c.torque = cf.n_x_ft * (-l);
  }

  MaterialTable table_;
  int material_;
  double neighbor_skin_;
  double skin_;                  // s_m of the current candidates
  std::size_t evaluations_ = 0;  // force evaluations since the last rebuild
  ContactTimeStepPolicy policy_;
  // Derived data, rebuilt from the state (never checkpointed).
  std::vector<Vec3> reference_;        // vertex positions at the last rebuild
  std::vector<Vec3> grain_reference_;  // grain positions and radii at the last rebuild
  std::vector<double> radius_reference_;
  std::vector<std::uint32_t> offset_, triangle_;  // candidates per grain (CSR, ascending t)
  std::vector<std::uint32_t> grains_;             // grains with candidates, ascending
  // rebuild's grid of triangles (cell CSR, members, (cell, triangle) pairs, fill cursors).
  std::vector<std::uint32_t> grid_start_, grid_members_, grid_fill_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> grid_cell_tri_;
  std::vector<Vec3> sphere_centre_;            // per triangle: its centroid and the distance to its
  std::vector<double> sphere_radius_;          // farthest vertex (rebuild's sphere test)
  std::vector<std::uint32_t> tested_by_;       // per triangle: the grain that tested it last
  std::vector<std::uint32_t> near_triangles_;  // rebuild: one grain's triangles near enough
  std::vector<std::uint32_t> tv_;  // per candidate: its triangle's 3 vertices (fixed mesh)
  std::vector<std::uint32_t> candidate_grain_;  // per candidate: its grain
  std::uint32_t mask_limit_ = kMaskBits;        // grains with more candidates scan their hits
  std::vector<std::uint64_t> vertex_mask_;      // per candidate, vertex: candidates sharing it
  std::vector<LaneBatch> batches_;              // per thread: a chunk's live contacts
  std::size_t batch_capacity_ = 0;              // closest points of a chunk each batch holds
  std::vector<std::uint8_t> flags_;     // per candidate, each evaluation: 0, kHit or kActive
  std::vector<std::uint32_t> hit_;      // per grain (CSR like the candidates): its hits, in order
  std::vector<std::uint32_t> hit_end_;  // per entry of grains_: where its hits end in hit_
  std::size_t rebuilds_ = 0;
  std::vector<std::uint32_t> history_begin_;
  // The spring history being compacted (swapped with MembraneState's each step).
  std::vector<std::uint32_t> next_particle_, next_triangle_;
  std::vector<Vec3> next_point_, next_spring_;
  Vec3 total_force_;
  double energy_ = 0.0;     // contact_energy of the evaluation before the last rebuild
  bool evaluated_ = false;  // slots hold a force evaluation since the last rebuild
  std::size_t count_ = 0;
};

}  // namespace granbeam
