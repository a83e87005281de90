#include "analysis/argument_checks.hpp"

#include <hdf5.h>

#include <cmath>

#include <fmt/format.h>

#include "analysis/table.hpp"
#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/schema.hpp"

namespace granbeam::analysis {

void check_analysis_files(const std::vector<std::string>& inputs,
                          const std::vector<std::string>& outputs) {
  for (const std::string& in : inputs) require_regular_input(in, "--in");
  for (const std::string& out : outputs)
    if (!out.empty()) check_output_path(out, inputs, "output", true);
}

void check_option_range(const std::string& option, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi))
    throw InputError(
        fmt::format("{} {}: expected a finite number in [{}, {}]", option, value, lo, hi));
}

std::size_t frame_particle_count(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) return 0;
  h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) return 0;
  try {
    const auto shape = h5::dataset_shape(f, schema::grain_series(schema::name::kPosition));
    return shape.size() == 3 ? static_cast<std::size_t>(shape[1]) : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

void check_complete_inputs(const std::vector<std::string>& paths) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  for (const std::string& p : paths) {
    if (H5Fis_hdf5(p.c_str()) <= 0) continue;  // the analysis names what is wrong
    h5::Id f(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    if (!f.valid() || H5Lexists(f, schema::name::kCheckpoint, H5P_DEFAULT) <= 0) continue;
    h5::Id cp(H5Gopen2(f, schema::kCheckpoint, H5P_DEFAULT));
    std::string status;
    try {
      status = h5::read_string_attribute(cp, "status");
    } catch (const std::exception&) {
      continue;
    }
    if (status != "complete")
      throw InputError(fmt::format(
          "{}: checkpoint status is '{}', not 'complete': this analysis needs a finished stage "
          "(continue it with --resume first; stress-strain and beam-properties read the frames "
          "so far with --allow-partial)",
          p, status));
  }
}

void check_dat_tables(const std::vector<std::string>& paths) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  for (const std::string& p : paths) {
    if (H5Fis_hdf5(p.c_str()) > 0)
      throw InputError(
          fmt::format("{}: is an HDF5 file; strength-table reads friction-fit tables (.dat)", p));
    try {
      const DatTable d = read_dat_table(p);
      // The notes strength-table reads as numbers.
      for (const char* key :
           {"E_p", "Y0", "Y0_stderr", "Yinf", "Yinf_stderr", "a", "a_stderr", "a_lower_bound"})
        (void)d.note(key);
    } catch (const std::exception& e) {
      // The message names the file, the line (or note) and the token.
      throw InputError(fmt::format("{} (not a friction-fit table, .dat)", e.what()));
    }
  }
}

}  // namespace granbeam::analysis
