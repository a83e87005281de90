// The XDMF sidecar (sim/io/xdmf.*) of an output, with and without a membrane.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <regex>
#include <string>

#include "sim/io/hdf5_util.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"
#include "tests/validation/output_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
namespace fs = std::filesystem;

namespace {

// Checks every HDF reference of a sidecar: file name, dataset existence and dimensions.
int check_sidecar(const std::string& h5) {
  const std::string xml = file_bytes(h5 + ".xdmf");
  EXPECT_FALSE(xml.empty());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  // Every HDF reference: <DataItem Dimensions="D" ... Format="HDF">file:/path</DataItem>
  const std::regex ref(
      "<DataItem Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^<]+)</DataItem>");
  int refs = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), ref); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ((*it)[2].str(), fs::path(h5).filename().string());
    const auto shape = h5::dataset_shape(f, (*it)[3].str());
    std::string dims;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      if (i) dims += ' ';
      dims += std::to_string(shape[i]);
    }
    EXPECT_EQ((*it)[1].str(), dims) << (*it)[3].str();
    ++refs;
  }
  // Every frame slice also carries the XDMF 3 selection (read by ParaView's default reader):
  // file:/path|start:stride:count:dataspace, its dataspace the dataset's shape, its count the
  // item's Dimensions, one per hyperslab.
  const std::regex sel(
      "<DataItem Type=\"HyperSlab\" Dimensions=\"([0-9 ]+)\"[^>]*Format=\"HDF\">([^:<]+):([^|<]+)"
      "\\|([0-9 ]+):([0-9 ]+):([0-9 ]+):([0-9 ]+)\n");
  int slabs = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), sel); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ((*it)[2].str(), fs::path(h5).filename().string());
    EXPECT_EQ((*it)[6].str(), (*it)[1].str()) << (*it)[3].str();
    const auto shape = h5::dataset_shape(f, (*it)[3].str());
    std::string dims;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      if (i) dims += ' ';
      dims += std::to_string(shape[i]);
    }
    EXPECT_EQ((*it)[7].str(), dims) << (*it)[3].str();
    ++slabs;
  }
  std::size_t n_slab = 0;
  for (std::size_t p = xml.find("Type=\"HyperSlab\""); p != std::string::npos;
       p = xml.find("Type=\"HyperSlab\"", p + 1))
    ++n_slab;
  EXPECT_EQ(static_cast<std::size_t>(slabs), n_slab);
  return refs;
}

}  // namespace

TEST(Xdmf, Sidecar_PointsAtExistingDatasetsWithMatchingShapes) {
  const int refs = check_sidecar(reference_file());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(reference_file().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const auto times = h5::read_doubles(f, "/particles/grains/position/time", {0});
  // Per frame: the vertex list (id), position, radius, velocity, angular velocity, force, torque,
  // species, id.
  EXPECT_EQ(refs, 9 * static_cast<int>(times.size()));
  const std::string xml = file_bytes(reference_file() + ".xdmf");
  std::size_t n_time = 0;
  for (std::size_t p = xml.find("<Time Value="); p != std::string::npos;
       p = xml.find("<Time Value=", p + 1))
    ++n_time;
  EXPECT_EQ(n_time, times.size());
}

TEST(Xdmf, MembraneSidecar_AddsTriangleSurfacesPointingAtTheMembraneFrames) {
  const std::string out = (tmp_dir() / "membrane.h5").string();
  auto r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("membrane_jamming.toml") +
                  " --out " + out + " --set run.duration=2e-4 --set run.output_interval=1e-4");
  ASSERT_EQ(r.code, 0) << r.output;
  const int refs = check_sidecar(out);
  const std::string xml = file_bytes(out + ".xdmf");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const auto frames = h5::read_doubles(f, "/particles/grains/position/time", {0}).size();
  // Per frame, grains: vertex list, position, radius, velocity, angular velocity, species, id;
  // membrane: triangles, position, velocity.
  EXPECT_EQ(refs, 10 * static_cast<int>(frames));
  EXPECT_NE(xml.find("TopologyType=\"Triangle\""), std::string::npos);
}
