#pragma once
// Checks of the files an executable is asked to read and write, made before any work
// (README, "Bad input"): inputs must be regular files (opening a FIFO or a device would block or
// read garbage), and an output must never replace an input or a special file.
#include <cstdint>
#include <string>
#include <vector>

namespace granbeam {

// Throws InputError "<what> <path>: ..." unless path names an existing regular file (symbolic
// links followed; a loop or a dangling link is named as such). Never opens the file.
void require_regular_input(const std::string& path, const std::string& what = "input");

// Throws InputError naming `option` and the path when `out` is empty, is a directory or any
// other non-regular file (a device, a FIFO, a socket), is one of `inputs` (the same device and
// inode, links followed; when `out` does not exist yet, the file its weakly canonical path names,
// so `sub/../in.h5` is in.h5 even while `sub` is missing), lies in a folder that does not exist,
// or cannot be written there (a probe file `.<name>.probe.<pid>` is created in the folder and
// removed).
// With folders_created (granbeam-analyze's outputs create missing parent folders) a missing
// folder is accepted when its nearest existing ancestor is a writable folder.
void check_output_path(const std::string& out, const std::vector<std::string>& inputs,
                       const std::string& option = "--out", bool folders_created = false);

// The memory an executable may plan to use: GRANBEAM_MEMORY_LIMIT (bytes, or with a K, M, G or
// T suffix) when set, else the machine's available memory (MemAvailable of /proc/meminfo).
std::uint64_t memory_limit_bytes();

// Throws InputError "<what>: needs an estimated X GB, more than the memory limit Y GB ..." when
// estimate_bytes exceeds memory_limit_bytes().
void check_memory_estimate(double estimate_bytes, const std::string& what);

}  // namespace granbeam
