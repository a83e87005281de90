#include "sim/io/hdf5_util.hpp"

#include <algorithm>
#include <stdexcept>

namespace granbeam::h5 {

void Id::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = H5I_INVALID_HID;
}

hid_t check(hid_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5 error: " + what);
  return status;
}

Id create_group(hid_t parent, const std::string& name) {
  return Id(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "create group " + name));
}

namespace {
Id string_type(std::size_t len) {
  Id t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, len == 0 ? 1 : len);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}
}  // namespace

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Id type = string_type(value.size() + 1);
  Id space(H5Screate(H5S_SCALAR));
  Id attr(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  check(H5Awrite(attr, type, value.c_str()), "write attribute " + name);
}

void write_string_array_attribute(hid_t obj, const std::string& name,
                                  const std::vector<std::string>& values) {
  std::size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size() + 1);
  std::vector<char> buf(len * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i) values[i].copy(buf.data() + i * len, values[i].size());
  Id type = string_type(len);
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr));
  Id attr(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  check(H5Awrite(attr, type, buf.data()), "write attribute " + name);
}

void write_double_attribute(hid_t obj, const std::string& name, double value) {
  Id space(H5Screate(H5S_SCALAR));
  Id attr(check(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void write_int_attribute(hid_t obj, const std::string& name, long long value) {
  Id space(H5Screate(H5S_SCALAR));
  Id attr(check(H5Acreate2(obj, name.c_str(), H5T_NATIVE_LLONG, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  check(H5Awrite(attr, H5T_NATIVE_LLONG, &value), "write attribute " + name);
}

void write_int_array_attribute(hid_t obj, const std::string& name, const std::vector<int>& v) {
  const hsize_t n = v.size();
  Id space(H5Screate_simple(1, &n, nullptr));
  Id attr(check(H5Acreate2(obj, name.c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  check(H5Awrite(attr, H5T_NATIVE_INT, v.data()), "write attribute " + name);
}

void write_string_dataset(hid_t parent, const std::string& name, const std::string& value) {
  Id type = string_type(value.size() + 1);
  Id space(H5Screate(H5S_SCALAR));
  Id ds(check(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              "create dataset " + name));
  check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()), "write " + name);
}

namespace {
void write_array(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                 hid_t file_type, hid_t mem_type, const void* data, const std::string& unit) {
  Id space(shape.empty() ? H5Screate(H5S_SCALAR)
                         : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  Id ds(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT,
                         H5P_DEFAULT),
              "create dataset " + name));
  check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
  if (!unit.empty()) write_string_attribute(ds, "unit", unit);
}
}  // namespace

void write_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const double* data, const std::string& unit) {
  write_array(parent, name, shape, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, unit);
}
void write_ints(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                const int* data) {
  write_array(parent, name, shape, H5T_STD_I32LE, H5T_NATIVE_INT, data, "");
}
void write_uint32s(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const unsigned* data) {
  write_array(parent, name, shape, H5T_STD_U32LE, H5T_NATIVE_UINT, data, "");
}

TimeSeries::TimeSeries(hid_t parent, const std::string& name, std::vector<hsize_t> frame_shape,
                       const std::string& unit)
    : frame_shape_(std::move(frame_shape)) {
  group_ = Id(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    "create group " + name));
  auto make = [&](const char* ds_name, hid_t type, const std::vector<hsize_t>& inner) {
    std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{1};
    for (hsize_t d : inner) {
      dims.push_back(d);
      max.push_back(d);
      chunk.push_back(d);
    }
    // Scalars: chunk several frames together.
    if (inner.empty()) chunk[0] = 256;
    Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()));
    Id plist(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
    return Id(check(H5Dcreate2(group_, ds_name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT),
                    "create dataset " + name + "/" + ds_name));
  };
  step_ = make("step", H5T_STD_I64LE, {});
  time_ = make("time", H5T_IEEE_F64LE, {});
  value_ = make("value", H5T_IEEE_F64LE, frame_shape_);
  write_string_attribute(time_, "unit", "s");
  if (!unit.empty()) write_string_attribute(value_, "unit", unit);
}

void TimeSeries::append(long long step, double time, const double* value) {
  auto extend_write = [&](hid_t ds, hid_t mem_type, const void* data,
                          const std::vector<hsize_t>& inner) {
    std::vector<hsize_t> dims{frames_ + 1}, start{frames_}, count{1};
    for (hsize_t d : inner) {
      dims.push_back(d);
      start.push_back(0);
      count.push_back(d);
    }
    check(H5Dset_extent(ds, dims.data()), "extend dataset");
    Id fspace(H5Dget_space(ds));
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
    Id mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    check(H5Dwrite(ds, mem_type, mspace, fspace, H5P_DEFAULT, data), "write frame");
  };
  extend_write(step_, H5T_NATIVE_LLONG, &step, {});
  extend_write(time_, H5T_NATIVE_DOUBLE, &time, {});
  extend_write(value_, H5T_NATIVE_DOUBLE, value, frame_shape_);
  ++frames_;
}

}  // namespace granbeam::h5
