#pragma once
// Minimal RAII and helpers over the HDF5 C API (the C++ API adds little and hides errors).
#include <hdf5.h>

#include <string>
#include <vector>

namespace granbeam::h5 {

// Owns one HDF5 identifier and closes it with the right H5*close.
class Id {
 public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  ~Id() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  // Gives up ownership without closing (the caller closed it, or must not).
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Throws std::runtime_error with `what` when status < 0.
hid_t check(hid_t status, const std::string& what);

Id create_group(hid_t parent, const std::string& name);
void write_string_attribute(hid_t obj, const std::string& name, const std::string& value);
void write_string_array_attribute(hid_t obj, const std::string& name,
                                  const std::vector<std::string>& values);
void write_double_attribute(hid_t obj, const std::string& name, double value);
void write_int_attribute(hid_t obj, const std::string& name, long long value);
void write_int_array_attribute(hid_t obj, const std::string& name, const std::vector<int>& v);
// One string as a chunked one-element dataset with a Fletcher-32 checksum.
void write_string_dataset(hid_t parent, const std::string& name, const std::string& value);
// Contiguous datasets without checksums: granbeam's outputs use the *_checked writers below;
// these remain for tests that build foreign or damaged files.
void write_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const double* data, const std::string& unit = "");
void write_ints(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                const int* data);
void write_uint32s(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const unsigned* data);

// Chunked, shuffled, deflated and Fletcher-32 checksummed dataset (corruption is detected on
// read). Empty datasets are stored contiguous.
void write_doubles_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                           const double* data, const std::string& unit = "");
void write_u64s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const unsigned long long* data);
void write_i32s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const int* data);
void write_u32s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const unsigned* data);
void write_i64s_checked(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                        const long long* data);

// Readers: throw std::runtime_error naming the object when it is missing, of another shape or
// unreadable (checksum failure). `expect` entries of 0 accept any extent.
std::vector<hsize_t> dataset_shape(hid_t parent, const std::string& name);
std::vector<double> read_doubles(hid_t parent, const std::string& name,
                                 const std::vector<hsize_t>& expect);
std::vector<unsigned long long> read_u64s(hid_t parent, const std::string& name,
                                          const std::vector<hsize_t>& expect);
std::vector<int> read_i32s(hid_t parent, const std::string& name,
                           const std::vector<hsize_t>& expect);
std::vector<unsigned> read_u32s(hid_t parent, const std::string& name,
                                const std::vector<hsize_t>& expect);
std::vector<long long> read_i64s(hid_t parent, const std::string& name,
                                 const std::vector<hsize_t>& expect);
std::string read_string_dataset(hid_t parent, const std::string& name);
std::string read_string_attribute(hid_t obj, const std::string& name);
double read_double_attribute(hid_t obj, const std::string& name);
long long read_int_attribute(hid_t obj, const std::string& name);
bool has_attribute(hid_t obj, const std::string& name);
bool exists(hid_t parent, const std::string& path);  // every link on the path exists

// Called first thing in main(), before any other HDF5 call: the library then installs no exit
// handler. HDF5 1.10's handler closes what is still open at exit, and a file whose close failed
// (a full disk) made it crash; every granbeam output is closed explicitly, so nothing is lost.
void skip_library_exit_handler();

// File access with the newest format (metadata checksums), errors not printed.
Id file_access_plist();

// An H5MD time-dependent element: group with extendable step, time and value datasets.
class TimeSeries {
 public:
  TimeSeries() = default;
  // frame_shape: shape of one frame's value ({} for a scalar).
  TimeSeries(hid_t parent, const std::string& name, std::vector<hsize_t> frame_shape,
             const std::string& unit);
  void append(long long step, double time, const double* value);

 private:
  Id group_, step_, time_, value_;
  std::vector<hsize_t> frame_shape_;
  hsize_t frames_ = 0;
};

}  // namespace granbeam::h5
