#pragma once
// Triangulated membrane surfaces (docs/physics.md, "Membrane"): a closed cuboid skin and a flat
// patch, both built from rows of near-equilateral triangles (hexagonal unit cell), and the
// mass-spring state derived from a mesh.
#include <cstdint>
#include <vector>

#include "sim/core/state.hpp"
#include "sim/core/vec3.hpp"

namespace granbeam {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::uint32_t> triangles;  // 3 per triangle
  std::size_t triangle_count() const { return triangles.size() / 3; }
};

// Closed surface of the box [lo, hi], outward oriented. Rows of the longest axis have vertices
// about `edge_length` apart; the other two axes are split into an even number of rows about
// (sqrt(3)/2) edge_length apart, so every cuboid edge has the same vertices on both its faces.
TriangleMesh cuboid_mesh(const Vec3& lo, const Vec3& hi, double edge_length);

// A flat rectangle [0, nu l] x [0, nv (sqrt(3)/2) l] in the plane z = 0 of equilateral triangles
// with edge l (half triangles at the row ends); normals along +z. nv must be even.
TriangleMesh flat_patch(int nu, int nv, double edge_length);

// Sorted unique edges (lower index first) of a mesh, 2 per edge.
std::vector<std::uint32_t> mesh_edges(const std::vector<std::uint32_t>& triangles);

// The spring net of a mesh: rest lengths = initial lengths, k_e = E_m t (A_1 + A_2) / |e|^2,
// lumped vertex masses sum_T A_T t rho / 3. No vertex is fixed.
MembraneState membrane_from_mesh(const TriangleMesh& mesh, double youngs_modulus, double thickness,
                                 double density);

// Fixes every vertex inside the box [box_min, box_max] (zero velocity, zero inverse mass);
// returns how many were newly fixed.
std::size_t fix_vertices_in_box(MembraneState& m, const Vec3& box_min, const Vec3& box_max);

struct MeshQuality {
  std::size_t vertices = 0, edges = 0, triangles = 0;
  double min_edge = 0.0, max_edge = 0.0;  // m
  double edge_ratio() const { return min_edge / max_edge; }
};
MeshQuality mesh_quality(const MembraneState& m);

}  // namespace granbeam
