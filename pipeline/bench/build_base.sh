#!/usr/bin/env bash
# Builds a base commit's granbeam-jam, granbeam-bend and granbeam-inspect (what the bench runs)
# for `make bench-beam BASE=<commit>`:
# a detached git worktree of the commit in build-base/<sha>/src and its own CMake build in
# build-base/<sha>/build (made once, reused; the working tree's build is not touched). Progress
# goes to stderr; the last line of stdout is the bin folder.
# Usage: build_base.sh COMMIT BUILD_TYPE ARCH JOBS
set -euo pipefail
commit=${1:?commit}; build_type=${2:-Release}; arch=${3:-native}; jobs=${4:-2}
root=$(cd "$(dirname "$0")/../.." && pwd)
sha=$(git -C "$root" rev-parse --verify --quiet "$commit^{commit}") ||
  { echo "bench-beam: BASE=$commit is not a commit of this repository" >&2; exit 2; }
dir="$root/build-base/${sha:0:12}"
if [ ! -d "$dir/src" ]; then
  mkdir -p "$dir"
  git -C "$root" worktree add --detach "$dir/src" "$sha" >&2
fi
cmake -S "$dir/src" -B "$dir/build" -DCMAKE_BUILD_TYPE="$build_type" -DGRANBEAM_ARCH="$arch" >&2
cmake --build "$dir/build" -j "$jobs" --target granbeam-jam granbeam-bend granbeam-inspect >&2
echo "$dir/build/bin"
