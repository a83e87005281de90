#include "sim/io/xdmf.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "sim/io/schema.hpp"

namespace granbeam {

namespace {

// Frame f of a [frames][n][comp] (or [frames][n]) float64 dataset, written so that both ParaView
// readers take it. The legacy XDMF 2 reader ("XDMF Reader") reads the classic hyperslab: a
// Type="HyperSlab" item whose children are the start/stride/count block and the whole dataset.
// The XDMF 3 reader, ParaView's default for .xdmf, skips such an item (its array type is never
// set: "Skipping unrecognized array type [None]"); it ignores Type and the children and reads
// instead the item's own text, the XDMF 3 selection file:dataset|start:stride:count:dataspace.
std::string slab(const XdmfLayout& l, const std::string& dataset, std::size_t f, int comp,
                 std::size_t n) {
  const std::size_t frames = l.times.size();
  const std::string count = comp > 0 ? fmt::format("1 {} {}", n, comp) : fmt::format("1 {}", n);
  const std::string full =
      comp > 0 ? fmt::format("{} {} {}", frames, n, comp) : fmt::format("{} {}", frames, n);
  const std::string start = comp > 0 ? fmt::format("{} 0 0", f) : fmt::format("{} 0", f);
  const std::string stride = comp > 0 ? "1 1 1" : "1 1";
  const int rank = comp > 0 ? 3 : 2;
  return fmt::format(
      "<DataItem Type=\"HyperSlab\" Dimensions=\"{count}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{file}:{ds}|{start}:{stride}:{count}:{full}\n"
      "            <DataItem Dimensions=\"3 {rank}\" Format=\"XML\">{start} {stride} "
      "{count}</DataItem>\n"
      "            <DataItem Dimensions=\"{full}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{file}:{ds}</DataItem>\n"
      "          </DataItem>",
      fmt::arg("rank", rank), fmt::arg("start", start), fmt::arg("stride", stride),
      fmt::arg("count", count), fmt::arg("full", full), fmt::arg("file", l.h5_file),
      fmt::arg("ds", dataset));
}

// A whole (static) dataset: float64, or 4-byte Int/UInt.
std::string whole(const XdmfLayout& l, const std::string& dims, const char* number_type,
                  int precision, const std::string& dataset) {
  return fmt::format(
      "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
      "Format=\"HDF\">{}:{}</DataItem>",
      dims, number_type, precision, l.h5_file, dataset);
}

}  // namespace

std::string xdmf_text(const XdmfLayout& l) {
  std::string out =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      "    <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::size_t n = l.particle_count;
  const std::string ns = std::to_string(n);
  auto attr = [&](const std::string& name, const std::string& type, const std::string& item) {
    out += fmt::format(
        "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n          {}\n    "
        "    </Attribute>\n",
        name, type, item);
  };
  for (std::size_t f = 0; f < l.times.size(); ++f) {
    out += fmt::format("      <Grid Name=\"frame_{}\" GridType=\"Uniform\">\n", f);
    out += fmt::format("        <Time Value=\"{:.17g}\"/>\n", l.times[f]);
    // One vertex cell per grain: the ids are 0 .. n-1 in row order (checked when a file is read),
    // so /particles/grains/id is the vertex list. Without it the XDMF 3 reader makes no cells.
    out += fmt::format(
        "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\">\n          {}\n"
        "        </Topology>\n",
        n, whole(l, ns, "UInt", 4, schema::join(schema::kGrains, schema::name::kId)));
    out += "        <Geometry GeometryType=\"XYZ\">\n          " +
           slab(l, schema::grain_series(schema::name::kPosition), f, 3, n) +
           "\n        </Geometry>\n";
    if (l.radius_changes)
      attr("radius", "Scalar", slab(l, schema::grain_series(schema::name::kRadius), f, 0, n));
    else
      attr("radius", "Scalar",
           whole(l, ns, "Float", 8, schema::join(schema::kGrains, schema::name::kRadius)));
    attr("velocity", "Vector", slab(l, schema::grain_series(schema::name::kVelocity), f, 3, n));
    attr("angular_velocity", "Vector",
         slab(l, schema::grain_series(schema::name::kAngularVelocity), f, 3, n));
    if (l.forces) {
      attr("force", "Vector", slab(l, schema::grain_series(schema::name::kForce), f, 3, n));
      attr("torque", "Vector", slab(l, schema::grain_series(schema::name::kTorque), f, 3, n));
    }
    attr("species", "Scalar",
         whole(l, ns, "Int", 4, schema::join(schema::kGrains, schema::name::kSpecies)));
    attr("id", "Scalar", whole(l, ns, "UInt", 4, schema::join(schema::kGrains, schema::name::kId)));
    out += "      </Grid>\n";
  }
  out += "    </Grid>\n";
  if (const std::size_t nv = l.membrane_vertex_count; nv > 0) {
    out += "    <Grid Name=\"membrane\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t f = 0; f < l.times.size(); ++f) {
      out += fmt::format("      <Grid Name=\"membrane_{}\" GridType=\"Uniform\">\n", f);
      out += fmt::format("        <Time Value=\"{:.17g}\"/>\n", l.times[f]);
      out += fmt::format(
          "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n          {}\n"
          "        </Topology>\n",
          l.membrane_triangle_count,
          whole(l, fmt::format("{} 3", l.membrane_triangle_count), "UInt", 4,
                schema::join(schema::kMembrane, schema::name::kTriangles)));
      out += "        <Geometry GeometryType=\"XYZ\">\n          " +
             slab(l, schema::membrane_series(schema::name::kPosition), f, 3, nv) +
             "\n        </Geometry>\n";
      attr("velocity", "Vector",
           slab(l, schema::membrane_series(schema::name::kVelocity), f, 3, nv));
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
