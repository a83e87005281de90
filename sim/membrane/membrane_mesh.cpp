#include "sim/membrane/membrane_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "sim/core/interrupt.hpp"
#include "sim/membrane/membrane_geometry.hpp"

namespace granbeam {

namespace {

// Triangulates a grid of rows along u: row j (0..nv) has vertices at half-unit positions
// 0, 2, ..., 2 nu on even rows and 0, 1, 3, ..., 2 nu - 1, 2 nu on odd rows. vertex(h, j)
// returns the mesh index of the vertex at half position h on row j. Adjacent rows are zipped,
// each new triangle taking the shorter of the two possible diagonals.
template <class VertexOf>
void triangulate_rows(int nu, int nv, VertexOf vertex, std::vector<std::uint32_t>& tri) {
  auto row = [nu](int j) {
    std::vector<int> h;
    if (j % 2 == 0) {
      for (int i = 0; i <= nu; ++i) h.push_back(2 * i);
    } else {
      h.push_back(0);
      for (int i = 0; i < nu; ++i) h.push_back(2 * i + 1);
      h.push_back(2 * nu);
    }
    return h;
  };
  for (int j = 0; j < nv; ++j) {
    const std::vector<int> a = row(j), b = row(j + 1);
    std::size_t p = 0, q = 0;
    while (p + 1 < a.size() || q + 1 < b.size()) {
      // Shorter diagonal first (rows are equally far apart, so compare offsets along u).
      const bool advance_a =
          q + 1 == b.size() ||
          (p + 1 < a.size() && std::abs(a[p + 1] - b[q]) <= std::abs(b[q + 1] - a[p]));
      const std::uint32_t va = vertex(a[p], j), vb = vertex(b[q], j + 1);
      if (advance_a) {
        tri.insert(tri.end(), {va, vb, vertex(a[p + 1], j)});
        ++p;
      } else {
        tri.insert(tri.end(), {va, vb, vertex(b[q + 1], j + 1)});
        ++q;
      }
    }
  }
}

// Flips triangles [first, end) whose normal points against `outward`.
void orient(const std::vector<Vec3>& x, std::vector<std::uint32_t>& tri, std::size_t first,
            const Vec3& outward) {
  for (std::size_t t = first; t < tri.size(); t += 3)
    if (dot(area_vector(x[tri[t]], x[tri[t + 1]], x[tri[t + 2]]), outward) < 0.0)
      std::swap(tri[t + 1], tri[t + 2]);
}

int even_rows(double length, double spacing) {
  return std::max(2, 2 * static_cast<int>(std::lround(length / spacing / 2.0)));
}

}  // namespace

TriangleMesh cuboid_mesh(const Vec3& lo, const Vec3& hi, double edge_length) {
  const double size[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const double lo_a[3] = {lo.x, lo.y, lo.z}, hi_a[3] = {hi.x, hi.y, hi.z};
  int longest = 0;
  for (int a = 1; a < 3; ++a)
    if (size[a] > size[longest]) longest = a;
  // Segments per axis: the longest axis carries the rows, the others an even row count.
  int n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = a == longest ? std::max(1, static_cast<int>(std::lround(size[a] / edge_length)))
                        : even_rows(size[a], 0.5 * std::sqrt(3.0) * edge_length);
  // Coordinates on half-unit positions h in [0, 2 n]: identical bits on both faces of an edge.
  auto coord = [&](int axis, int h) {
    if (h == 2 * n[axis]) return hi_a[axis];
    return lo_a[axis] + size[axis] * (static_cast<double>(h) / (2.0 * n[axis]));
  };
  TriangleMesh m;
  std::map<std::array<int, 3>, std::uint32_t> index;
  for (int w = 0; w < 3; ++w) {
    int u = (w + 1) % 3, v = (w + 2) % 3;
    if (v == longest || (u != longest && v < u)) std::swap(u, v);
    for (int side = 0; side < 2; ++side) {
      const std::size_t first = m.triangles.size();
      auto vertex = [&](int hu, int j) {
        if ((m.vertices.size() & 0xffff) == 0) throw_if_interrupted("the membrane mesh");
        std::array<int, 3> key{};
        key[w] = side * 2 * n[w];
        key[u] = hu;
        key[v] = 2 * j;
        auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(m.vertices.size()));
        if (inserted) m.vertices.push_back({coord(0, key[0]), coord(1, key[1]), coord(2, key[2])});
        return it->second;
      };
      triangulate_rows(n[u], n[v], vertex, m.triangles);
      Vec3 out;
      (w == 0 ? out.x : w == 1 ? out.y : out.z) = side == 0 ? -1.0 : 1.0;
      orient(m.vertices, m.triangles, first, out);
    }
  }
  return m;
}

TriangleMesh flat_patch(int nu, int nv, double edge_length) {
  TriangleMesh m;
  const double row = 0.5 * std::sqrt(3.0) * edge_length;
  std::map<std::pair<int, int>, std::uint32_t> index;
  auto vertex = [&](int hu, int j) {
    auto [it, inserted] =
        index.emplace(std::pair{hu, j}, static_cast<std::uint32_t>(m.vertices.size()));
    if (inserted) m.vertices.push_back({0.5 * hu * edge_length, j * row, 0.0});
    return it->second;
  };
  triangulate_rows(nu, nv, vertex, m.triangles);
  orient(m.vertices, m.triangles, 0, {0.0, 0.0, 1.0});
  return m;
}

std::vector<std::uint32_t> mesh_edges(const std::vector<std::uint32_t>& tri) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[t + k], b = tri[t + (k + 1) % 3];
      e.emplace_back(std::min(a, b), std::max(a, b));
    }
  throw_if_interrupted("the membrane mesh");
  std::sort(e.begin(), e.end());
  throw_if_interrupted("the membrane mesh");
  e.erase(std::unique(e.begin(), e.end()), e.end());
  std::vector<std::uint32_t> out;
  out.reserve(2 * e.size());
  for (auto [a, b] : e) out.insert(out.end(), {a, b});
  return out;
}

MembraneState membrane_from_mesh(const TriangleMesh& mesh, double youngs_modulus, double thickness,
                                 double density) {
  MembraneState m;
  const std::size_t nv = mesh.vertices.size();
  m.position = mesh.vertices;
  m.velocity.assign(nv, Vec3{});
  m.force.assign(nv, Vec3{});
  m.mass.assign(nv, 0.0);
  m.fixed.assign(nv, 0);
  m.triangles = mesh.triangles;
  throw_if_interrupted("the membrane mesh");
  m.edges = mesh_edges(mesh.triangles);
  const std::size_t ne = m.edge_count();
  // Area of the triangles adjacent to each edge, found by binary search in the sorted edges.
  std::vector<double> adjacent_area(ne, 0.0);
  auto edge_index = [&](std::uint32_t a, std::uint32_t b) {
    const std::pair<std::uint32_t, std::uint32_t> key{std::min(a, b), std::max(a, b)};
    std::size_t l = 0, h = ne;
    while (l < h) {
      const std::size_t mid = (l + h) / 2;
      const std::pair<std::uint32_t, std::uint32_t> e{m.edges[2 * mid], m.edges[2 * mid + 1]};
      if (e < key)
        l = mid + 1;
      else
        h = mid;
    }
    return l;
  };
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    if ((t & 0x3ffff) == 0) throw_if_interrupted("the membrane mesh");
    const std::uint32_t v[3] = {m.triangles[t], m.triangles[t + 1], m.triangles[t + 2]};
    const double area = norm(area_vector(m.position[v[0]], m.position[v[1]], m.position[v[2]]));
    for (int k = 0; k < 3; ++k) {
      adjacent_area[edge_index(v[k], v[(k + 1) % 3])] += area;
      m.mass[v[k]] += area * thickness * density / 3.0;
    }
  }
  m.rest_length.resize(ne);
  m.stiffness.resize(ne);
  for (std::size_t e = 0; e < ne; ++e) {
    const double l = norm(m.position[m.edges[2 * e + 1]] - m.position[m.edges[2 * e]]);
    m.rest_length[e] = l;
    m.stiffness[e] = youngs_modulus * thickness * adjacent_area[e] / (l * l);
  }
  m.inv_mass.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) m.inv_mass[i] = 1.0 / m.mass[i];
  throw_if_interrupted("the membrane mesh");
  return m;
}

std::size_t fix_vertices_in_box(MembraneState& m, const Vec3& lo, const Vec3& hi) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Vec3& x = m.position[i];
    if (m.fixed[i] || x.x < lo.x || x.x > hi.x || x.y < lo.y || x.y > hi.y || x.z < lo.z ||
        x.z > hi.z)
      continue;
    m.fixed[i] = 1;
    m.inv_mass[i] = 0.0;
    m.velocity[i] = Vec3{};
    ++count;
  }
  return count;
}

MeshQuality mesh_quality(const MembraneState& m) {
  MeshQuality q;
  q.vertices = m.size();
  q.edges = m.edge_count();
  q.triangles = m.triangle_count();
  q.min_edge = std::numeric_limits<double>::infinity();
  for (double l : m.rest_length) {
    q.min_edge = std::min(q.min_edge, l);
    q.max_edge = std::max(q.max_edge, l);
  }
  return q;
}

}  // namespace granbeam
