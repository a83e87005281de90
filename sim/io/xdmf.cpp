#include "sim/io/xdmf.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace granbeam {

namespace {

// A hyperslab selecting frame f of a [frames][n][comp] (or [frames][n]) dataset.
std::string slab(const XdmfLayout& l, const std::string& dataset, std::size_t f, int comp,
                 std::size_t n) {
  const std::size_t frames = l.times.size();
  const std::string dims = comp > 0 ? fmt::format("1 {} {}", n, comp) : fmt::format("1 {}", n);
  const std::string full =
      comp > 0 ? fmt::format("{} {} {}", frames, n, comp) : fmt::format("{} {}", frames, n);
  const std::string start = comp > 0 ? fmt::format("{} 0 0", f) : fmt::format("{} 0", f);
  const std::string stride = comp > 0 ? "1 1 1" : "1 1";
  const std::string count = dims;
  const int rank = comp > 0 ? 3 : 2;
  return fmt::format(
      "<DataItem ItemType=\"HyperSlab\" Dimensions=\"{dims}\" Type=\"HyperSlab\">\n"
      "            <DataItem Dimensions=\"3 {rank}\" Format=\"XML\">{start} {stride} "
      "{count}</DataItem>\n"
      "            <DataItem Dimensions=\"{full}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{file}:{ds}</DataItem>\n"
      "          </DataItem>",
      fmt::arg("dims", dims), fmt::arg("rank", rank), fmt::arg("start", start),
      fmt::arg("stride", stride), fmt::arg("count", count), fmt::arg("full", full),
      fmt::arg("file", l.h5_file), fmt::arg("ds", dataset));
}

}  // namespace

std::string xdmf_text(const XdmfLayout& l) {
  std::string out =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      "    <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::size_t n = l.particle_count;
  for (std::size_t f = 0; f < l.times.size(); ++f) {
    out += fmt::format("      <Grid Name=\"frame_{}\" GridType=\"Uniform\">\n", f);
    out += fmt::format("        <Time Value=\"{:.17g}\"/>\n", l.times[f]);
    out +=
        fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
    out += "        <Geometry GeometryType=\"XYZ\">\n          " +
           slab(l, "/particles/grains/position/value", f, 3, n) + "\n        </Geometry>\n";
    auto attr = [&](const std::string& name, const std::string& type, const std::string& item) {
      out += fmt::format(
          "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n          {}\n    "
          "    </Attribute>\n",
          name, type, item);
    };
    if (l.radius_changes) {
      attr("radius", "Scalar", slab(l, "/particles/grains/radius/value", f, 0, n));
    } else {
      attr("radius", "Scalar",
           fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" "
                       "Format=\"HDF\">{}:/particles/grains/radius</DataItem>",
                       n, l.h5_file));
    }
    attr("velocity", "Vector", slab(l, "/particles/grains/velocity/value", f, 3, n));
    if (l.forces) attr("force", "Vector", slab(l, "/particles/grains/force/value", f, 3, n));
    out += "      </Grid>\n";
  }
  out += "    </Grid>\n";
  if (const std::size_t nv = l.membrane_vertex_count; nv > 0) {
    out += "    <Grid Name=\"membrane\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t f = 0; f < l.times.size(); ++f) {
      out += fmt::format("      <Grid Name=\"membrane_{}\" GridType=\"Uniform\">\n", f);
      out += fmt::format("        <Time Value=\"{:.17g}\"/>\n", l.times[f]);
      out += fmt::format(
          "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"{0}\">\n"
          "          <DataItem Dimensions=\"{0} 3\" NumberType=\"UInt\" Precision=\"4\" "
          "Format=\"HDF\">{1}:/particles/membrane/triangles</DataItem>\n        </Topology>\n",
          l.membrane_triangle_count, l.h5_file);
      out += "        <Geometry GeometryType=\"XYZ\">\n          " +
             slab(l, "/particles/membrane/position/value", f, 3, nv) + "\n        </Geometry>\n";
      out +=
          "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n        "
          "  " +
          slab(l, "/particles/membrane/velocity/value", f, 3, nv) + "\n        </Attribute>\n";
      out += "      </Grid>\n";
    }
    out += "    </Grid>\n";
  }
  out += "  </Domain>\n</Xdmf>\n";
  return out;
}

void write_xdmf_sidecar(const std::string& path, const XdmfLayout& layout) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << xdmf_text(layout);
    if (!out) throw std::runtime_error(path + ": cannot write XDMF sidecar");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace granbeam
