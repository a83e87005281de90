#include "sim/io/hdf5_util.hpp"

#include <algorithm>
#include <stdexcept>

#include "sim/io/schema.hpp"

namespace granbeam::h5 {

void Id::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      H5Tclose(id_);
      break;
    case H5I_ATTR:
      H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id_);
      break;
    default:
      break;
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
// Fixed-length UTF-8 (the string datasets: HDF5 filters, and so Fletcher-32, need a fixed size).
Id string_type(std::size_t len) {
  Id t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, len == 0 ? 1 : len);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}
// Variable-length UTF-8 (the attributes: h5py and other readers return them as text).
Id vlen_string_type() {
  Id t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}
}  // namespace

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  Id type = vlen_string_type();
  Id space(H5Screate(H5S_SCALAR));
  Id attr(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  const char* text = value.c_str();
  check(H5Awrite(attr, type, &text), "write attribute " + name);
}

void write_string_array_attribute(hid_t obj, const std::string& name,
                                  const std::vector<std::string>& values) {
  std::vector<const char*> text;
  for (const auto& v : values) text.push_back(v.c_str());
  Id type = vlen_string_type();
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr));
  Id attr(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                "create attribute " + name));
  check(H5Awrite(attr, type, text.data()), "write attribute " + name);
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
  // One string in a chunked one-element dataset, so that it carries a Fletcher-32 checksum like
  // every other dataset (a scalar dataset cannot be chunked).
  Id type = string_type(value.size() + 1);
  const hsize_t one = 1;
  Id space(H5Screate_simple(1, &one, nullptr));
  Id plist(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(plist, 1, &one);
  H5Pset_deflate(plist, 1);
  H5Pset_fletcher32(plist);  // last: the checksum covers the stored (compressed) bytes
  Id ds(check(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT),
              "create dataset " + name));
  check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()), "write " + name);
}

namespace {
void write_array(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                 hid_t file_type, hid_t mem_type, const void* data, const std::string& unit) {
  Id space(shape.empty() ? H5Screate(H5S_SCALAR)
                         : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  Id ds(check(
      H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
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

namespace {

Id checked_create_plist(const std::vector<hsize_t>& shape, std::size_t elem_size) {
  Id plist(H5Pcreate(H5P_DATASET_CREATE));
  hsize_t total = 1;
  for (hsize_t d : shape) total *= d;
  if (shape.empty() || total == 0) return plist;
  // Chunks of about 1 MiB along the first axis.
  std::vector<hsize_t> chunk = shape;
  hsize_t row = elem_size;
  for (std::size_t i = 1; i < shape.size(); ++i) row *= shape[i];
  chunk[0] =
      std::max<hsize_t>(1, std::min<hsize_t>(shape[0], (1u << 20) / std::max<hsize_t>(row, 1)));
  H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data());
  // The checksum last, over the stored (compressed) bytes: a flipped bit anywhere in a chunk is
  // detected, even one that inflate would not notice (padding, the zlib trailer).
  H5Pset_shuffle(plist);
  H5Pset_deflate(plist, 1);
  H5Pset_fletcher32(plist);
  return plist;
}

void write_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   hid_t file_type, hid_t mem_type, std::size_t elem, const void* data,
                   const std::string& unit) {
  Id space(shape.empty() ? H5Screate(H5S_SCALAR)
                         : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  Id plist = checked_create_plist(shape, elem);
  Id ds(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, plist, H5P_DEFAULT),
              "create dataset " + name));
  hsize_t total = 1;
  for (hsize_t d : shape) total *= d;
  if (total > 0)
    check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
  if (!unit.empty()) write_string_attribute(ds, "unit", unit);
}

// "float64", "uint32", ...: the name of a numeric HDF5 type.
std::string type_name(hid_t t) {
  const H5T_class_t c = H5Tget_class(t);
  const std::size_t bits = 8 * H5Tget_size(t);
  if (c == H5T_FLOAT) return "float" + std::to_string(bits);
  if (c == H5T_INTEGER)
    return (H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
  if (c == H5T_STRING) return "string";
  return "a non-numeric type";
}

template <class T>
std::vector<T> read_array(hid_t parent, const std::string& name, const std::vector<hsize_t>& expect,
                          hid_t mem_type) {
  const std::vector<hsize_t> shape = dataset_shape(parent, name);
  {
    // The stored type must be the one written (a float32 or int64 copy converts silently).
    Id ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
    Id file_type(H5Dget_type(ds));
    if (!file_type.valid() || type_name(file_type) != type_name(mem_type))
      throw std::runtime_error("dataset " + name + " has type " +
                               (file_type.valid() ? type_name(file_type) : "unknown") +
                               ", expected " + type_name(mem_type));
  }
  bool ok = shape.size() == expect.size();
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = expect[i] == 0 || expect[i] == shape[i];
  if (!ok) throw std::runtime_error("dataset " + name + " has an unexpected shape");
  hsize_t total = 1;
  for (hsize_t d : shape) total *= d;
  std::vector<T> out(total);
  if (total == 0) return out;
  Id ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error("dataset " + name + " is unreadable (corrupt: checksum or format)");
  return out;
}

}  // namespace

void write_doubles_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                           const double* data, const std::string& unit) {
  write_checked(parent, name, shape, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 8, data, unit);
}
void write_u64s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const unsigned long long* data) {
  write_checked(parent, name, shape, H5T_STD_U64LE, H5T_NATIVE_ULLONG, 8, data, "");
}
void write_i32s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const int* data) {
  write_checked(parent, name, shape, H5T_STD_I32LE, H5T_NATIVE_INT, 4, data, "");
}
void write_u32s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const unsigned* data) {
  write_checked(parent, name, shape, H5T_STD_U32LE, H5T_NATIVE_UINT, 4, data, "");
}
void write_i64s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const long long* data) {
  write_checked(parent, name, shape, H5T_STD_I64LE, H5T_NATIVE_LLONG, 8, data, "");
}

bool exists(hid_t parent, const std::string& path) {
  std::size_t pos = 0;
  while (true) {
    const std::size_t slash = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, slash);
    if (!prefix.empty() && prefix != "/" && H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (slash == std::string::npos) return true;
    pos = slash;
  }
}

std::vector<hsize_t> dataset_shape(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) throw std::runtime_error("dataset " + name + " is missing");
  Id ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!ds.valid()) throw std::runtime_error("dataset " + name + " cannot be opened");
  Id sp(H5Dget_space(ds));
  const int nd = H5Sget_simple_extent_ndims(sp);
  if (nd < 0) throw std::runtime_error("dataset " + name + " has no valid shape");
  std::vector<hsize_t> d(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  return d;
}

std::vector<double> read_doubles(hid_t parent, const std::string& name,
                                 const std::vector<hsize_t>& expect) {
  return read_array<double>(parent, name, expect, H5T_NATIVE_DOUBLE);
}
std::vector<unsigned long long> read_u64s(hid_t parent, const std::string& name,
                                          const std::vector<hsize_t>& expect) {
  return read_array<unsigned long long>(parent, name, expect, H5T_NATIVE_ULLONG);
}
std::vector<int> read_i32s(hid_t parent, const std::string& name,
                           const std::vector<hsize_t>& expect) {
  return read_array<int>(parent, name, expect, H5T_NATIVE_INT);
}
std::vector<unsigned> read_u32s(hid_t parent, const std::string& name,
                                const std::vector<hsize_t>& expect) {
  return read_array<unsigned>(parent, name, expect, H5T_NATIVE_UINT);
}
std::vector<long long> read_i64s(hid_t parent, const std::string& name,
                                 const std::vector<hsize_t>& expect) {
  return read_array<long long>(parent, name, expect, H5T_NATIVE_LLONG);
}

std::string read_string_dataset(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) throw std::runtime_error("dataset " + name + " is missing");
  Id ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  Id type(H5Dget_type(ds));
  if (!ds.valid() || H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0)
    throw std::runtime_error("dataset " + name + " is not a fixed-length string");
  std::string out(H5Tget_size(type), '\0');
  if (H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error("dataset " + name + " is unreadable");
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

bool has_attribute(hid_t obj, const std::string& name) {
  return H5Aexists(obj, name.c_str()) > 0;
}

std::string read_string_attribute(hid_t obj, const std::string& name) {
  if (!has_attribute(obj, name)) throw std::runtime_error("attribute " + name + " is missing");
  Id attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  Id type(H5Aget_type(attr));
  if (H5Tget_class(type) != H5T_STRING)
    throw std::runtime_error("attribute " + name + " is not a string");
  Id space(H5Aget_space(attr));
  if (H5Sget_simple_extent_npoints(space) != 1)
    throw std::runtime_error("attribute " + name + " is not a single string");
  // Both kinds: variable-length (written since string attributes became text for h5py) and
  // fixed-length (the files written before).
  if (H5Tis_variable_str(type) > 0) {
    Id mem = vlen_string_type();
    char* text = nullptr;
    if (H5Aread(attr, mem, &text) < 0 || text == nullptr)
      throw std::runtime_error("attribute " + name + " is unreadable");
    std::string out(text);
    H5free_memory(text);
    return out;
  }
  std::string out(H5Tget_size(type), '\0');
  if (H5Aread(attr, type, out.data()) < 0)
    throw std::runtime_error("attribute " + name + " is unreadable");
  out.resize(out.find('\0') == std::string::npos ? out.size() : out.find('\0'));
  return out;
}

double read_double_attribute(hid_t obj, const std::string& name) {
  if (!has_attribute(obj, name)) throw std::runtime_error("attribute " + name + " is missing");
  Id attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  double v = 0.0;
  if (H5Aread(attr, H5T_NATIVE_DOUBLE, &v) < 0)
    throw std::runtime_error("attribute " + name + " is unreadable");
  return v;
}

long long read_int_attribute(hid_t obj, const std::string& name) {
  if (!has_attribute(obj, name)) throw std::runtime_error("attribute " + name + " is missing");
  Id attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  long long v = 0;
  if (H5Aread(attr, H5T_NATIVE_LLONG, &v) < 0)
    throw std::runtime_error("attribute " + name + " is unreadable");
  return v;
}

void skip_library_exit_handler() {
  H5dont_atexit();
}

Id file_access_plist() {
  Id fapl(H5Pcreate(H5P_FILE_ACCESS));
  // v1.10+ format: superblock, object headers and B-trees carry checksums.
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST);
  return fapl;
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
    H5Pset_shuffle(plist);
    H5Pset_deflate(plist, 1);
    H5Pset_fletcher32(plist);  // last: over the stored bytes
    return Id(check(H5Dcreate2(group_, ds_name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT),
                    "create dataset " + name + "/" + ds_name));
  };
  step_ = make(schema::name::kStep, H5T_STD_I64LE, {});
  time_ = make(schema::name::kTime, H5T_IEEE_F64LE, {});
  value_ = make(schema::name::kValue, H5T_IEEE_F64LE, frame_shape_);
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
