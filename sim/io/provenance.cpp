#include "sim/io/provenance.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include <fmt/format.h>

#include "granbeam_git_version.hpp"
#include "sim/io/sha256.hpp"

namespace granbeam {

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Provenance start_provenance(const std::string& resolved_config, const std::string& command_line,
                            int threads) {
  Provenance p;
  p.git_describe = GRANBEAM_GIT_DESCRIBE;
  p.version = GRANBEAM_VERSION;
  p.config_sha256 = sha256_hex(resolved_config);
#if defined(__clang__)
  p.compiler =
      fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  p.compiler = fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#endif
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  p.hdf5_version = fmt::format("{}.{}.{}", maj, min, rel);
  p.eigen_version =
      fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  p.command_line = command_line;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  p.host = host;
  if (const char* job = std::getenv("SLURM_JOB_ID")) p.slurm_job_id = job;
  p.threads = threads;
  p.start_time = utc_now_iso8601();
  return p;
}

void finish_provenance(Provenance& p) {
  p.end_time = utc_now_iso8601();
}

}  // namespace granbeam
