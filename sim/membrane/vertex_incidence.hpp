#pragma once
// Which mesh elements (edges, triangles) touch each membrane vertex, so that per-element forces
// can be added to the vertices in parallel over vertices with the summation order of a serial
// loop over the elements: each vertex takes its elements' contributions in ascending element
// order, the order in which `for (e...) force[vertex of e] += f_e` adds them. Same bits for any
// thread count. The mesh's topology is fixed for a scene (only positions move), so the lists are
// built once, from the element-vertex table.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam {

class VertexIncidence {
 public:
  // Rebuilds the lists if `ids` (S vertex indices per element, e.g. MembraneState::edges with
  // S = 2 or ::triangles with S = 3) is not the table they were built from (by its size and the
  // vertex count).
  void update(const std::vector<std::uint32_t>& ids, std::size_t vertices) {
    if (begin_.size() == vertices + 1 && ids.size() == ids_size_) return;
    ids_size_ = ids.size();
    begin_.assign(vertices + 1, 0);
    for (std::uint32_t v : ids) ++begin_[v + 1];
    for (std::size_t v = 0; v < vertices; ++v) begin_[v + 1] += begin_[v];
    entry_.resize(ids.size());
    std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
    // Ascending k = element * S + slot: each vertex's list is in element order.
    for (std::size_t k = 0; k < ids.size(); ++k)
      entry_[fill[ids[k]]++] = static_cast<std::uint32_t>(k);
  }

  // For every vertex v, add(out[v], k) for each of its entries k = element * S + slot (the slot
  // says which vertex of the element v is), in ascending k: a worksharing loop over the vertices
  // (`omp for`), to be reached by every thread of the enclosing parallel region.
  template <class Add>
  void add_to_vertices(std::vector<Vec3>& out, Add add) const {
    const long long nv = static_cast<long long>(begin_.size()) - 1;
#pragma omp for schedule(static)
    for (long long v = 0; v < nv; ++v) {
      Vec3& f = out[static_cast<std::size_t>(v)];
      for (std::uint32_t k = begin_[v]; k < begin_[v + 1]; ++k) add(f, entry_[k]);
    }
  }

  std::size_t allocated_bytes() const {
    return (begin_.capacity() + entry_.capacity()) * 4;
  }

 private:
  std::vector<std::uint32_t> begin_, entry_;
  std::size_t ids_size_ = 0;
};

}  // namespace granbeam
