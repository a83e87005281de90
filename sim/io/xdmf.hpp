#pragma once
// ParaView/VisIt sidecar: XDMF 3 temporal collections pointing into the H5MD frames, so the
// grains (vertex cells with radius, velocity, angular velocity, force and torque where written,
// species, id) open as a time series of point clouds and the membrane (vertex position and
// velocity on its triangles) as a time series of surfaces. Each frame's slice is written so that
// both ParaView 5.11 readers read it: the default XDMF 3 reader and the legacy XDMF 2 one.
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
