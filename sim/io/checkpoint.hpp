#pragma once
// The /checkpoint group: everything exact restart needs beyond the H5MD frames
// (docs/checkpoint-format.md). Written into every output file; read by --resume and the stages.
#include <hdf5.h>

#include <cstdint>
#include <string>

#include "sim/core/state.hpp"
#include "sim/io/provenance.hpp"

namespace granbeam {

inline constexpr int kCheckpointSchemaVersion = 1;

struct CheckpointMeta {
  std::string stage = "run";
  std::string status = "complete";  // complete | interrupted | postmortem
  std::string note;                 // why an interrupted or post-mortem checkpoint was written
};

// Writes /checkpoint (full-precision state, contact history with pair keys, walls, RNG).
void write_checkpoint(hid_t file, const State& state, const CheckpointMeta& meta);

struct LoadedCheckpoint {
  State state;
  CheckpointMeta meta;
  std::string config_toml;    // /parameters/config_toml
  std::string config_source;  // the scene file it came from
  std::string config_sha256;  // provenance of the run that wrote it
  RunCost cost;               // provenance: what the run that wrote it had cost so far
};

// Reads a checkpoint; any problem (missing, truncated, corrupt, foreign or wrong-schema file)
// throws InputError with one line naming the file and what is wrong.
LoadedCheckpoint read_checkpoint(const std::string& path);

// Opens an HDF5 file read-only with errors silenced; throws InputError when it is not one.
hid_t open_granbeam_file(const std::string& path);

}  // namespace granbeam
