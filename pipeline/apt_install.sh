#!/bin/sh
# Installs the Debian packages that dpkg does not already report as installed (make deps,
# deps-viz, deps-slurm, bench-deps): idempotent, and apt is asked nothing when all are present.
#   apt_install.sh <target> [--with-recommends] <package> ...
# apt-get runs through sudo when not root; recommended packages are skipped unless asked for.
set -eu
target=$1; shift
recommends=--no-install-recommends
if [ "${1:-}" = --with-recommends ]; then recommends=; shift; fi
missing=""
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"
done
if [ -z "$missing" ]; then echo "make $target: all Debian packages present"; exit 0; fi
echo "make $target: installing$missing"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
# shellcheck disable=SC2086 # the package list is meant to split into words
$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $recommends $missing
