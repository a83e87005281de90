#!/usr/bin/env bash
# "Effects cost nothing when absent": time per step and memory held by the effects for the same
# 10,000-grain peer packing with friction off/on, with and without gravity, background damping,
# rods and a pressurised membrane around it. Writes results/bench/effects.md.
# Usage: effects_bench.sh BIN_DIR STEPS
set -euo pipefail
bin=${1:?bin dir}; steps=${2:-2000}
root=$(cd "$(dirname "$0")/../.." && pwd)
out="$root/results/bench"; mkdir -p "$out"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
base="$root/experiments/bench/dense_packing_10k.toml"
cp "$root/experiments/bench/dense_packing_10k.data" "$work/"

variant() {  # name, extra TOML appended to the base scene
  cp "$base" "$work/$1.toml"
  printf '%s\n' "$2" >> "$work/$1.toml"
}
variant friction ""
variant frictionless ""
variant gravity $'[effects.gravity]\nacceleration = [0.0, 0.0, -9.81]'
variant damping $'[effects.background_damping]\nrate = 5.0'
variant rods $'[[walls.cylinder]]\npoint = [0.0, 0.04, 0.1]\naxis = [1.0, 0.0, 0.0]\nradius = 5.0e-3\nlength = 0.0953\nmaterial = "grain"\n[[walls.cylinder]]\npoint = [0.0, 0.06, 0.1]\naxis = [1.0, 0.0, 0.0]\nradius = 5.0e-3\nlength = 0.0953\nmaterial = "grain"'
variant membrane $'[materials.membrane]\nyoungs_modulus = 1.0e7\npoisson_ratio = 0.49\nfriction = 1.2\n[membrane]\nlo = [0.0005, 0.0005, 0.0005]\nhi = [0.0948, 0.0948, 0.0948]\nedge_length = 2.35e-3\nmaterial = "membrane"\n[membrane.pressure]\ndp_target = 9.0e4\nramp_time = 1.0'

echo "| scene | effects | ms per step | bytes held by effects |" > "$out/effects.md.tmp"
echo "|---|---|---|---|" >> "$out/effects.md.tmp"
for v in friction frictionless gravity damping rods membrane; do
  sets=(--set "bench.timed_steps=$steps" --set bench.warmup_steps=200)
  [ $v = frictionless ] && sets+=(--set 'effects.contacts.tangential="none"')
  [ $v = membrane ] && sets+=(--set run.dt_override=true)
  log="$work/$v.log"
  "$bin/granbeam-run" --config "$work/$v.toml" --out "$work/$v.h5" "${sets[@]}" > "$log" 2>&1 || {
    echo "effects_bench: $v failed:"; tail -3 "$log"; exit 1; }
  rate=$(awk '/particle-steps\/s:/ {print $2}' "$log")
  ms=$(awk -v r="$rate" 'BEGIN {printf "%.3f", 10000 / r * 1000}')
  effects=$(sed -n 's/.*particles, effects: //p' "$log" | head -1)
  bytes=$(sed -n 's/.*memory: effects hold \([0-9]*\) bytes.*/\1/p' "$log")
  echo "| $v | $effects | $ms | $bytes |" | tee -a "$out/effects.md.tmp"
done
mv "$out/effects.md.tmp" "$out/effects.md"
