#pragma once
// Where an output came from: code version, config hash, environment and cost.
#include <string>

namespace granbeam {

// What an output cost: everything that led to it, i.e. every phase of its stage and, for a run
// continued with --resume, every earlier segment (carried in the checkpoint's provenance).
struct RunCost {
  double wall_time = 0.0, cpu_time = 0.0;  // s
  long long steps = 0;
  int segments = 1;  // processes that ran it (1 + number of resumes)
};

struct Provenance {
  std::string git_describe;  // baked in at build time (git describe --always --dirty)
  std::string version;
  std::string config_sha256;  // of the resolved config text
  std::string compiler, hdf5_version, eigen_version;
  std::string command_line, host, slurm_job_id;
  std::string start_time, end_time;  // ISO 8601 UTC
  int threads = 1;
  double wall_time = 0.0, cpu_time = 0.0;  // s, the whole RunCost (not this process alone)
  long long steps = 0;
  int segments = 1;
  double particle_steps_per_second = 0.0;
};

// Fills the static fields (versions, host, command line, start time, SLURM job id).
Provenance start_provenance(const std::string& resolved_config, const std::string& command_line,
                            int threads);
// Fills the end time; cost and rate are the caller's.
void finish_provenance(Provenance& p);
std::string utc_now_iso8601();
double process_cpu_seconds();

}  // namespace granbeam
