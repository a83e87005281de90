#include "sim/core/file_checks.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "sim/core/error.hpp"

namespace granbeam {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string folder_of(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

}  // namespace

void require_regular_input(const std::string& path, const std::string& what) {
  if (path.empty()) throw InputError(fmt::format("{}: empty file name", what));
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    struct stat lst {};
    if (err == ELOOP)
      throw InputError(fmt::format("{}: {} is a loop of symbolic links", path, what));
    if (err == ENOENT && ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode))
      throw InputError(fmt::format("{}: {} is a dangling symbolic link", path, what));
    if (err == ENOENT || err == ENOTDIR)
      throw InputError(fmt::format("{}: file does not exist ({})", path, what));
    throw InputError(fmt::format("{}: cannot read {}: {}", path, what, std::strerror(err)));
  }
  if (!S_ISREG(st.st_mode))
    throw InputError(
        fmt::format("{}: {} is {}, not a regular file", path, what, kind_of(st.st_mode)));
}

void check_output_path(const std::string& out, const std::vector<std::string>& inputs,
                       const std::string& option, bool folders_created) {
  if (out.empty()) throw InputError(fmt::format("{}: empty file name", option));
  struct stat st {};
  bool exists = ::stat(out.c_str(), &st) == 0;
  if (!exists && errno == ELOOP)
    throw InputError(fmt::format("{} {}: is a loop of symbolic links", option, out));
  if (!exists) {
    // The file the path will name once its missing folders exist: `sub/../in.h5` is in.h5 even
    // while `sub` is missing (granbeam-analyze creates it, and the rename then lands on in.h5).
    std::error_code ec;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(out, ec);
    if (!ec) exists = ::stat(resolved.c_str(), &st) == 0;
  }
  if (exists && !S_ISREG(st.st_mode))
    throw InputError(fmt::format("{} {}: is {}; refusing to replace it (outputs are regular files)",
                                 option, out, kind_of(st.st_mode)));
  if (exists)
    for (const std::string& in : inputs) {
      struct stat si {};
      if (in.empty() || ::stat(in.c_str(), &si) != 0) continue;
      if (si.st_dev == st.st_dev && si.st_ino == st.st_ino)
        throw InputError(fmt::format(
            "{} {}: is the input file {}{}; refusing to overwrite an input", option, out, in,
            std::filesystem::path(in).lexically_normal() ==
                    std::filesystem::path(out).lexically_normal()
                ? ""
                : " (the same file under another name or a link)"));
    }
  std::string dir = folder_of(out);
  struct stat sd {};
  if (folders_created)
    while (::stat(dir.c_str(), &sd) != 0 && errno == ENOENT && dir != "." && dir != "/")
      dir = folder_of(dir);
  if (::stat(dir.c_str(), &sd) != 0 || !S_ISDIR(sd.st_mode))
    throw InputError(fmt::format("{} {}: output folder '{}' does not exist{}", option, out, dir,
                                 folders_created ? " (nor a folder above it)" : ""));
  // Writable: create and remove a probe beside it (the output goes there through a temporary
  // file and a rename).
  const std::string probe =
      fmt::format("{}/.{}.probe.{}", dir, std::filesystem::path(out).filename().string(),
                  static_cast<long long>(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0644);
  if (fd < 0)
    throw InputError(fmt::format("{} {}: cannot write in folder '{}': {}", option, out, dir,
                                 std::strerror(errno)));
  ::close(fd);
  ::unlink(probe.c_str());
}

std::uint64_t memory_limit_bytes() {
  if (const char* env = std::getenv("GRANBEAM_MEMORY_LIMIT"); env && *env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    double unit = 1.0;
    if (end && *end) {
      switch (*end) {
        case 'K':
        case 'k':
          unit = 1024.0;
          break;
        case 'M':
        case 'm':
          unit = 1024.0 * 1024.0;
          break;
        case 'G':
        case 'g':
          unit = 1024.0 * 1024.0 * 1024.0;
          break;
        case 'T':
        case 't':
          unit = 1024.0 * 1024.0 * 1024.0 * 1024.0;
          break;
        default:
          unit = -1.0;
      }
      if (unit > 0.0 && end[1] != '\0' && !(end[1] == 'B' && end[2] == '\0')) unit = -1.0;
    }
    if (end == env || unit < 0.0 || !std::isfinite(v) || !(v > 0.0) || v * unit > 1.8e19)
      throw InputError(fmt::format(
          "GRANBEAM_MEMORY_LIMIT='{}': expected a positive number of bytes (suffix K, M, G or T)",
          env));
    return static_cast<std::uint64_t>(v * unit);
  }
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream ls(line.substr(13));
      std::uint64_t kb = 0;
      if (ls >> kb) return kb * 1024;
    }
  return std::uint64_t{1} << 62;  // unknown: no limit
}

void check_memory_estimate(double estimate_bytes, const std::string& what) {
  const double limit = static_cast<double>(memory_limit_bytes());
  if (!(estimate_bytes <= limit))
    throw InputError(fmt::format(
        "{}: needs an estimated {:.3g} GB of memory, more than the limit of {:.3g} GB ({}); "
        "refused before allocating",
        what, estimate_bytes / 1e9, limit / 1e9,
        std::getenv("GRANBEAM_MEMORY_LIMIT") ? "GRANBEAM_MEMORY_LIMIT"
                                             : "the machine's available memory; "
                                               "GRANBEAM_MEMORY_LIMIT sets another"));
}

}  // namespace granbeam
