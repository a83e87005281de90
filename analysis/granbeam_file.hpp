#pragma once
// Read access to a granbeam HDF5 file for the analyses: frames, observables, provenance and
// config values (docs/checkpoint-format.md). Every problem throws InputError naming the file.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/table.hpp"  // InputProvenance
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

// --- what the analyses read of a run file besides its frames ---

// The file's provenance, as a table's header lists it.
InputProvenance input_provenance(const GranbeamFile& f);

// A text table's provenance line: path, config hash, version and, for a partial input, its status.
std::string provenance_line(const InputProvenance& p);

// config_number, or NaN where the key is in neither the scene nor the beam config: for parameters
// a table reports but does not need (figure legends, rows of cases without a bending stage).
double optional_config_number(const GranbeamFile& f, const std::string& key);

// The series' value at the sample nearest in time to t (the first of equally near samples); NaN
// for an empty series. Observables are sampled on their own clock, frames on theirs.
double value_at_time(const Series& s, double t);

}  // namespace granbeam::analysis
