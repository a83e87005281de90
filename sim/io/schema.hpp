#pragma once

// The HDF5 schema of a granbeam file: every group and dataset path that the writers
// (TrajectoryWriter, write_checkpoint, the stage outputs), the readers (read_checkpoint,
// resume), granbeam-inspect, the XDMF sidecar and the analysis name. What each path holds, its
// shape and its units are described in docs/checkpoint-format.md (the checkpoint) and
// docs/outputs.md (frames, observables, contact snapshots). Python users of the schema
// (analysis/python, tests) spell the same paths out.

#include <cstddef>
#include <string>
#include <string_view>

namespace granbeam::schema {

// Names of single groups and datasets, for writers that create a path one group at a time.
namespace name {
inline constexpr const char* kH5md = "h5md";            // H5MD metadata group
inline constexpr const char* kAuthor = "author";        // /h5md/author
inline constexpr const char* kCreator = "creator";      // /h5md/creator
inline constexpr const char* kParticles = "particles";  // H5MD particle groups
inline constexpr const char* kGrains = "grains";        // /particles/grains
inline constexpr const char* kBox = "box";              // /particles/grains/box
inline constexpr const char* kMembrane = "membrane";    // /particles/membrane, /checkpoint/membrane
inline constexpr const char* kObservables = "observables";  // H5MD observables
inline constexpr const char* kParameters = "parameters";    // run parameters and provenance
inline constexpr const char* kProvenance = "provenance";    // /parameters/provenance
inline constexpr const char* kConfigToml = "config_toml";   // /parameters/config_toml
inline constexpr const char* kConfigEffective = "config_effective";  // /parameters/config_effective
inline constexpr const char* kCheckpoint = "checkpoint";             // the restartable state
inline constexpr const char* kContacts = "contacts";    // /checkpoint/contacts, /contacts
inline constexpr const char* kPairs = "pairs";          // /checkpoint/contacts/pairs
inline constexpr const char* kPlanes = "planes";        // contacts/planes, walls/planes
inline constexpr const char* kCylinders = "cylinders";  // contacts/cylinders, walls/cylinders
inline constexpr const char* kWalls = "walls";          // /checkpoint/walls
inline constexpr const char* kRngState = "rng_state";   // /checkpoint/rng_state
// Datasets (or time series groups) of /particles/grains and /particles/membrane that more than
// one writer or reader names; /checkpoint/membrane holds its mesh under the same names.
inline constexpr const char* kPosition = "position";
inline constexpr const char* kVelocity = "velocity";
inline constexpr const char* kAngularVelocity = "angular_velocity";
inline constexpr const char* kForce = "force";          // written with output.forces
inline constexpr const char* kTorque = "torque";        // written with output.forces
inline constexpr const char* kRadius = "radius";        // a series when radii change
inline constexpr const char* kId = "id";                // 0 .. N-1 in row order
inline constexpr const char* kSpecies = "species";      // the material index
inline constexpr const char* kTriangles = "triangles";  // [T][3] vertex indices
inline constexpr const char* kEdges = "edges";          // [E][2] vertex indices
inline constexpr const char* kFixed = "fixed";          // 0/1 per vertex
inline constexpr const char* kMass = "mass";            // per vertex
// The datasets of an H5MD time series group, each with frames along axis 0.
inline constexpr const char* kStep = "step";
inline constexpr const char* kTime = "time";
inline constexpr const char* kValue = "value";
}  // namespace name

// H5MD metadata: /h5md/creator's attribute name = "granbeam" marks a granbeam file.
inline constexpr const char* kH5mdCreator = "/h5md/creator";

// Frames (docs/outputs.md): H5MD particle groups and observables.
inline constexpr const char* kParticles = "/particles";
inline constexpr const char* kGrains = "/particles/grains";      // grain series, id, species
inline constexpr const char* kMembrane = "/particles/membrane";  // vertex series, static mesh
inline constexpr const char* kObservables = "/observables";      // one series per observable

// Parameters: the resolved scene, the effective scene and provenance (checkpoint-format.md).
inline constexpr const char* kParameters = "/parameters";
inline constexpr const char* kConfigToml = "/parameters/config_toml";
inline constexpr const char* kConfigEffective = "/parameters/config_effective";
inline constexpr const char* kProvenance = "/parameters/provenance";

// The checkpoint (checkpoint-format.md): attributes on /checkpoint, state in its groups.
inline constexpr const char* kCheckpoint = "/checkpoint";
inline constexpr const char* kCheckpointParticles = "/checkpoint/particles";
inline constexpr const char* kPairHistory = "/checkpoint/contacts/pairs";
inline constexpr const char* kPlaneHistory = "/checkpoint/contacts/planes";        // one per wall
inline constexpr const char* kCylinderHistory = "/checkpoint/contacts/cylinders";  // one per wall
inline constexpr const char* kPlanes = "/checkpoint/walls/planes";
inline constexpr const char* kCylinders = "/checkpoint/walls/cylinders";
inline constexpr const char* kCheckpointMembrane = "/checkpoint/membrane";
inline constexpr const char* kRngState = "/checkpoint/rng_state";

// Contact snapshots of the bend stage (docs/outputs.md).
inline constexpr const char* kContactSnapshots = "/contacts/grains";

// `group`/`leaf`: a dataset or subgroup of a group above.
inline std::string join(std::string_view group, std::string_view leaf) {
  std::string out(group);
  out += '/';
  out += leaf;
  return out;
}

// A wall's contact history group by index, e.g. wall_history(kPlaneHistory, 0) =
// "/checkpoint/contacts/planes/0".
inline std::string wall_history(std::string_view group, std::size_t wall) {
  return join(group, std::to_string(wall));
}

// A dataset of a grain time series, e.g. grain_series("position") =
// "/particles/grains/position/value".
inline std::string grain_series(std::string_view quantity, std::string_view field = name::kValue) {
  return join(join(kGrains, quantity), field);
}

// A dataset of a membrane vertex time series, e.g. "/particles/membrane/position/value".
inline std::string membrane_series(std::string_view quantity,
                                   std::string_view field = name::kValue) {
  return join(join(kMembrane, quantity), field);
}

// An observable's series group, e.g. observable("beam/deflection") =
// "/observables/beam/deflection".
inline std::string observable(std::string_view series) {
  return join(kObservables, series);
}

}  // namespace granbeam::schema
