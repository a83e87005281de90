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
void write_string_dataset(hid_t parent, const std::string& name, const std::string& value);
// A fixed-size dataset of doubles with the given shape.
void write_doubles(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const double* data, const std::string& unit = "");
void write_ints(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                const int* data);
void write_uint32s(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const unsigned* data);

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
