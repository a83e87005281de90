#pragma once
// ParaView/VisIt sidecar: an XDMF 3 temporal collection pointing into the H5MD frames, so the
// grains (position, radius, velocity, force) open as a time series of point clouds.
#include <string>
#include <vector>

namespace granbeam {

struct XdmfLayout {
  std::string h5_file;            // file name relative to the sidecar
  std::size_t particle_count = 0;
  std::vector<double> times;      // one per frame
  bool radius_changes = false;    // radius is a time series
  bool forces = false;            // force frames present
};

std::string xdmf_text(const XdmfLayout& layout);
// Written via a temporary file and rename.
void write_xdmf_sidecar(const std::string& path, const XdmfLayout& layout);

}  // namespace granbeam
