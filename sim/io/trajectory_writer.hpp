#pragma once
// Writes a run as H5MD 1.1: /h5md, /particles/grains/{position,velocity,angular_velocity,...}
// (step/time/value, value [frames][N][3], SI units, particles in id order), /observables
// (kinetic energy, wall forces, ...) and /parameters (resolved config, provenance).
// The file is written under a temporary name and renamed by finish(): an interrupted run never
// leaves a file under the final name.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/engine/simulation.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/provenance.hpp"

namespace granbeam {

struct OutputOptions {
  std::string stage = "run";
  std::string resolved_config;   // TOML text
  std::string effective_config;  // every value used, defaults included
  std::string config_source;     // file name
  std::vector<std::string> effects;
  bool radius_changes = false;  // radius as a time series instead of a fixed dataset
  bool forces = false;          // force and torque frames
};

class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::string& path, const Simulation& sim, OutputOptions options);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void write_frame(const Simulation& sim);
  long long frames() const { return frames_; }
  // Writes the checkpoint of `state` (normally the final state) and the provenance, closes the
  // file, renames it to final_path (default: the path given at construction) and writes the
  // ParaView sidecar final_path.xdmf. Returns the path written.
  std::string finish(const State& state, const CheckpointMeta& meta, const Provenance& provenance,
                     const std::string& final_path = "");

  // Writes what finish() would write for `state` (the state of the last frame written), with
  // `before_close` applied to the copy, to final_path through a temporary file and rename, and
  // leaves this output open: a periodic checkpoint that a later run can resume from.
  void write_copy(const State& state, const CheckpointMeta& meta, const Provenance& provenance,
                  const std::function<void(hid_t)>& before_close, const std::string& final_path);

  const std::string& temporary_path() const { return tmp_path_; }
  hid_t file() const { return file_; }  // the open output (until finish)

 private:
  void write_sidecar(const std::string& target) const;
  void append_frame(const Simulation& sim);
  void close_objects();  // every open group and dataset of the output, not the file

  std::string path_, tmp_path_;
  OutputOptions options_;
  h5::Id file_, grains_, observables_;
  h5::TimeSeries position_, velocity_, angular_velocity_, radius_, force_, torque_;
  h5::Id membrane_;  // only with a membrane
  h5::TimeSeries membrane_position_, membrane_velocity_;
  std::map<std::string, h5::TimeSeries> observable_series_;
  std::vector<double> frame_times_;
  std::size_t particle_count_ = 0;
  std::size_t membrane_vertices_ = 0, membrane_triangles_ = 0;
  long long frames_ = 0;
  bool finished_ = false;
};

}  // namespace granbeam
