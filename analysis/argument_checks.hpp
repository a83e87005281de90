#pragma once
// granbeam-analyze's checks before any work: inputs regular files, outputs that replace neither
// an input nor a special file, numeric options finite and in range, and the memory an analysis
// would allocate within the limit (sim/core/file_checks.hpp).
#include <cstddef>
#include <string>
#include <vector>

#include "sim/core/file_checks.hpp"  // check_memory_estimate

namespace granbeam::analysis {

// Every input a regular file; every non-empty output a path check_output_path accepts.
void check_analysis_files(const std::vector<std::string>& inputs,
                          const std::vector<std::string>& outputs);

// Throws InputError "<option> <value>: expected a finite number in [lo, hi]" otherwise.
void check_option_range(const std::string& option, double value, double lo, double hi);

// Particles of the frames of a granbeam file (0 when it cannot be told: the analysis itself then
// reports what is wrong with the file).
std::size_t frame_particle_count(const std::string& path);

// For the analyses of a finished stage (stress-strain, friction-fit, force-per-contact,
// d2min-windows, beam-properties): throws InputError naming the file when its /checkpoint status
// is not "complete" (a stage stopped by --until or a signal). Files without a /checkpoint group
// (synthetic tables of frames) pass.
void check_complete_inputs(const std::vector<std::string>& paths);

// Friction-fit tables (.dat) that strength-table reads: throws InputError naming the file when
// one is an HDF5 file or does not parse as a table.
void check_dat_tables(const std::vector<std::string>& paths);

}  // namespace granbeam::analysis
