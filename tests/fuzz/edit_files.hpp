#pragma once
// Consistent edits of a granbeam file through the HDF5 library (checksums stay valid), for the
// cases whose content, not its bits, is wrong: ids out of range, indices naming nothing, other
// types, non-finite values, an edited config.
#include <hdf5.h>

#include <string>
#include <vector>

#include "sim/io/hdf5_util.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace granbeam::fuzz {

// Replaces dataset `path` of `file` by `values` of HDF5 type `type` and shape `shape` (chunked
// with a checksum like granbeam's own).
template <class T>
void replace_dataset(const fs::path& file, const std::string& path, const std::vector<T>& values,
                     const std::vector<hsize_t>& shape, hid_t file_type, hid_t mem_type) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, h5::file_access_plist()));
  ASSERT_TRUE(f.valid()) << file;
  ASSERT_GE(H5Ldelete(f, path.c_str(), H5P_DEFAULT), 0) << path;
  h5::Id space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  h5::Id plist(H5Pcreate(H5P_DATASET_CREATE));
  hsize_t total = 1;
  for (hsize_t d : shape) total *= d;
  if (total > 0) {
    H5Pset_chunk(plist, static_cast<int>(shape.size()), shape.data());
    H5Pset_fletcher32(plist);
  }
  h5::Id ds(H5Dcreate2(f, path.c_str(), file_type, space, H5P_DEFAULT, plist, H5P_DEFAULT));
  ASSERT_TRUE(ds.valid()) << path;
  if (total > 0) {
    ASSERT_GE(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  }
}

inline std::vector<hsize_t> shape_of(const fs::path& file, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return h5::dataset_shape(f, path);
}

inline std::vector<double> doubles_of(const fs::path& file, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return h5::read_doubles(f, path, std::vector<hsize_t>(shape_of(file, path).size(), 0));
}

inline std::vector<unsigned> u32s_of(const fs::path& file, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return h5::read_u32s(f, path, std::vector<hsize_t>(shape_of(file, path).size(), 0));
}

inline void replace_doubles(const fs::path& file, const std::string& path,
                            const std::vector<double>& v) {
  replace_dataset(file, path, v, shape_of(file, path), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}

inline void replace_u32s(const fs::path& file, const std::string& path,
                         const std::vector<unsigned>& v, std::vector<hsize_t> shape = {}) {
  if (shape.empty()) shape = shape_of(file, path);
  replace_dataset(file, path, v, shape, H5T_STD_U32LE, H5T_NATIVE_UINT);
}

// Rewrites a string attribute or the text of a string dataset.
inline void replace_string_attribute(const fs::path& file, const std::string& object,
                                     const std::string& name, const std::string& value) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, h5::file_access_plist()));
  h5::Id o(H5Oopen(f, object.c_str(), H5P_DEFAULT));
  ASSERT_TRUE(o.valid()) << object;
  H5Adelete(o, name.c_str());
  h5::write_string_attribute(o, name, value);
}

inline void replace_string_dataset(const fs::path& file, const std::string& path,
                                   const std::string& value) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, h5::file_access_plist()));
  ASSERT_GE(H5Ldelete(f, path.c_str(), H5P_DEFAULT), 0) << path;
  const std::size_t slash = path.rfind('/');
  h5::Id parent(H5Gopen2(f, path.substr(0, slash).c_str(), H5P_DEFAULT));
  h5::write_string_dataset(parent, path.substr(slash + 1), value);
}

inline void replace_double_attribute(const fs::path& file, const std::string& object,
                                     const std::string& name, double value) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, h5::file_access_plist()));
  h5::Id o(H5Oopen(f, object.c_str(), H5P_DEFAULT));
  H5Adelete(o, name.c_str());
  h5::write_double_attribute(o, name, value);
}

inline void replace_int_attribute(const fs::path& file, const std::string& object,
                                  const std::string& name, long long value) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDWR, h5::file_access_plist()));
  h5::Id o(H5Oopen(f, object.c_str(), H5P_DEFAULT));
  H5Adelete(o, name.c_str());
  h5::write_int_attribute(o, name, value);
}

}  // namespace granbeam::fuzz
