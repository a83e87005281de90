#pragma once
// ParaView/VisIt sidecar: XDMF 3 temporal collections pointing into the H5MD frames, so the
// grains (position, radius, velocity, force) open as a time series of point clouds and the
// membrane (vertex position and velocity on its triangles) as a time series of surfaces.
#include <string>
#include <vector>

namespace granbeam {

struct XdmfLayout {
  std::string h5_file;  // file name relative to the sidecar
  std::size_t particle_count = 0;
  std::vector<double> times;              // one per frame
  bool radius_changes = false;            // radius is a time series
  bool forces = false;                    // force frames present
  std::size_t membrane_vertex_count = 0;  // 0: no membrane grid
  std::size_t membrane_triangle_count = 0;
};

std::string xdmf_text(const XdmfLayout& layout);
// Written via a temporary file and rename.
void write_xdmf_sidecar(const std::string& path, const XdmfLayout& layout);

}  // namespace granbeam
