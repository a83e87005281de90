# Sourced by the benches. round_trip DIR: the core-to-core round trip of this machine in ns
# (core_round_trip.cpp, compiled into DIR once), or "null" where it cannot be measured.
round_trip() {
  local exe="$1/core_round_trip"
  [ -x "$exe" ] || g++ -O2 -pthread "$(dirname "${BASH_SOURCE[0]}")/core_round_trip.cpp" \
    -o "$exe" 2> /dev/null || { echo null; return 0; }
  "$exe" 2> /dev/null || echo null
}
# range FILE: "median (min-max)" of the numbers in FILE, "null" when it holds none.
range() {
  grep -v null "$1" | sort -g | awk '{a[NR] = $1} END {
    if (NR == 0) { print "null"; exit }
    m = (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2
    printf "%g (%g-%g)\n", m, a[1], a[NR] }'
}
