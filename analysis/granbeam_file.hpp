#pragma once
// Read access to a granbeam HDF5 file for the analyses: frames, observables, provenance and
// config values (docs/checkpoint-format.md). Every problem throws InputError naming the file.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/vec3.hpp"
#include "sim/io/hdf5_util.hpp"

namespace granbeam::analysis {

struct Series {
  std::vector<double> time;   // s
  std::vector<double> value;  // in the unit of the observable
};

class GranbeamFile {
 public:
  explicit GranbeamFile(const std::string& path);

  const std::string& path() const { return path_; }
  // Provenance of the run that wrote the file ("unknown" where absent).
  const std::string& config_sha256() const { return config_sha256_; }
  const std::string& git_describe() const { return git_describe_; }
  // /checkpoint@status: "complete", "interrupted" (a stage still running or stopped), ... ("" when
  // the file has no checkpoint).
  const std::string& status() const { return status_; }

  // Frames of /particles/grains/position; a negative frame counts from the end (-1 = last).
  std::size_t frame_count() const { return frames_; }
  std::size_t particle_count() const { return particles_; }
  std::size_t frame_index(long frame) const;
  std::vector<Vec3> positions(long frame) const;
  std::vector<double> radii(long frame) const;  // fixed radius or the frame's (growth)
  double frame_time(long frame) const;

  // Times of every frame of /particles/grains/position (s).
  std::vector<double> frame_times() const;

  // /observables/<name>/{time, value} for a scalar observable.
  Series observable(const std::string& name) const;
  bool has_observable(const std::string& name) const;

  // A value of /parameters/config_effective (`dotted.key = value` lines), as text; keys that are
  // not there are looked up in the beam config the stage executables store in
  // /parameters/config_toml ([stage] beam_config, e.g. `grains.mu_init`, `jam.dp_target`; only
  // the keys the beam file sets).
  std::string config_value(const std::string& key) const;
  double config_number(const std::string& key) const;

  // /parameters/provenance attributes (NaN / "unknown" where absent).
  double provenance_number(const std::string& attribute) const;
  std::string provenance_text(const std::string& attribute) const;

  // The open file, for readers of further groups (e.g. contact_snapshots.hpp).
  hid_t handle() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const;

  // Plane walls of the final state (/checkpoint/walls/planes), empty when there are none.
  void final_planes(std::vector<Vec3>& point, std::vector<Vec3>& normal) const;
  // The membrane of the final state (/checkpoint/membrane: vertex positions, triangles), empty
  // when there is none.
  void final_membrane(std::vector<Vec3>& vertex,
                      std::vector<std::array<std::uint32_t, 3>>& triangle) const;
  // The membrane of one frame (/particles/membrane/position/value, written with the grain frames,
  // and the static /particles/membrane/triangles); false when the file has no membrane frames.
  bool membrane_frame(long frame, std::vector<Vec3>& vertex,
                      std::vector<std::array<std::uint32_t, 3>>& triangle) const;

 private:
  std::string beam_config_value(const std::string& key) const;  // "" when absent
  std::vector<double> frame_slab(const std::string& dataset, std::size_t frame,
                                 std::size_t per_frame) const;

  std::string path_;
  h5::Id file_;
  std::string config_sha256_ = "unknown", git_describe_ = "unknown", status_;
  std::size_t frames_ = 0, particles_ = 0;
};

}  // namespace granbeam::analysis
