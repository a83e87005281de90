#!/usr/bin/env bash
# make test-slurm (docs/pipeline.md): starts a single-node SLURM cluster on localhost, runs smoke
# simulations through LAUNCH="srun ..." both ways a cluster user would, and checks that every
# output is bit-identical to a local run made by the same executables (all datasets and
# attributes; /parameters without its provenance and with the run root, which the stored config
# path names, replaced); stops the cluster on exit.
#   1. inside one allocation: sbatch -n 2 --wrap 'make -j2 LAUNCH="srun --exclusive -n1 -c1" ...'
#   2. one job per recipe from a login node: make LAUNCH="srun -n1 -c1 ..."; the jam stage gets
#      a 1-minute limit with --signal=USR1@58 (and, since SLURM's timer is coarse, the same USR1
#      through scancel once it runs), so SLURM interrupts it, make fails, and a second make (the
#      resubmission) resumes it from its checkpoint.
set -euo pipefail
cd "$(dirname "$0")/../.."
profile=${PROFILE:-smoke}
MAKE=${MAKE:-make}
mk() { "$MAKE" --no-print-directory PROFILE="$profile" "$@"; }
state=$(mktemp -d /tmp/granbeam-slurm.XXXXXX)
cleanup() { pipeline/slurm/local_cluster.sh stop "$state" || true; }
trap cleanup EXIT
pipeline/slurm/local_cluster.sh start "$state" > /dev/null
export SLURM_CONF=$state/slurm.conf
echo "test-slurm: cluster up ($(sinfo -h -o '%D node, %c CPUs, state %T'))"

mk "runs/$profile/cases.mk" > /dev/null  # build and expand first, so that print-* prints only the value
ref=$(mk -s print-ROLE_reference)
other=$(mk -s print-SLURM_TEST_CASE)
[ -n "$ref" ] && [ -n "$other" ] || { echo "test-slurm: profile $profile lacks ROLE_reference / cases" >&2; exit 1; }
chain() { echo "$1/$2/packing.h5 $1/$2/jammed.h5 $1/$2/bending.h5"; }
rm -rf runs-local runs-slurm runs-slurm-jobs
# Local outputs to compare with, made now by the same executables (runs/<profile> may hold
# outputs of an older build: code changes do not rerun finished stages).
echo "test-slurm: 0. local runs of $ref and $other"
mk -j2 RUNS_ROOT=runs-local $(chain runs-local/$profile "$ref") $(chain runs-local/$profile "$other") > "$state/local.out" 2>&1 \
  || { echo "test-slurm: the local runs failed:"; cat "$state/local.out"; exit 1; }
echo "test-slurm: 1. one allocation, make -j2 with srun steps: $ref"
sbatch --wait -n 2 -c 1 -o "$state/alloc.out" --wrap \
  "$MAKE --no-print-directory PROFILE=$profile RUNS_ROOT=runs-slurm -j2 LAUNCH='srun --exclusive -n1 -c1' $(chain runs-slurm/$profile "$ref")" \
  || { echo "test-slurm: the allocation failed:"; cat "$state/alloc.out"; exit 1; }
grep -q "run_stage.sh" "$state/alloc.out" || { echo "test-slurm: make ran no stage inside the allocation"; cat "$state/alloc.out"; exit 1; }

echo "test-slurm: 2. one job per recipe: $other (jam interrupted by the pre-timeout signal, then resumed)"
jobs_root=runs-slurm-jobs/$profile/$other
mk RUNS_ROOT=runs-slurm-jobs LAUNCH="srun -n1 -c1" "$jobs_root/packing.h5"
mk RUNS_ROOT=runs-slurm-jobs LAUNCH="srun -n1 -c1 --time=1 --signal=USR1@58" "$jobs_root/jammed.h5" > "$state/jobs1.out" 2>&1 &
mkpid=$!
# slurmctld checks time limits about every 30 s, so the pre-timeout USR1 may arrive only after
# this short jam (~25 s) has finished. Once the stage runs, send it the same signal through SLURM
# as well (scancel -s USR1 signals the job's steps, as --signal does); whichever comes first
# interrupts it.
for _ in $(seq 600); do
  compgen -G "$jobs_root/jammed.h5.tmp.*" > /dev/null && break
  sleep 0.1
done
sleep 2
for job in $(squeue -h -o %i); do scancel -s USR1 "$job" || true; done
if wait "$mkpid"; then
  echo "test-slurm: the jam stage finished before SLURM's signal; expected an interruption"; cat "$state/jobs1.out"; exit 1
fi
[ -f "$jobs_root/jammed.interrupted.h5" ] || { echo "test-slurm: no interrupted checkpoint:"; cat "$state/jobs1.out"; exit 1; }
[ ! -e "$jobs_root/jammed.h5" ] || { echo "test-slurm: an interrupted stage left its output"; exit 1; }
mk RUNS_ROOT=runs-slurm-jobs LAUNCH="srun -n1 -c1" "$jobs_root/bending.h5" > "$state/jobs2.out" 2>&1 \
  || { echo "test-slurm: resubmission failed:"; cat "$state/jobs2.out"; exit 1; }
grep -q "resuming from" "runs-slurm-jobs/logs/$profile/$other/jam.log" || { echo "test-slurm: jam did not resume"; exit 1; }
[ ! -e "$jobs_root/jammed.interrupted.h5" ] || { echo "test-slurm: interrupted checkpoint left behind"; exit 1; }

# Bit-identity: every dataset and attribute outside /parameters with h5diff; /parameters (the
# resolved config, the effective values, dt and effects) as text with the run root replaced (the
# stored config file path names it) and without /parameters/provenance (host, times, job id).
params() {  # <file> <run root>
  h5dump -g /parameters "$1" | tail -n +2 | awk '
    /GROUP "provenance" \{|ATTRIBUTE "dt_mode" \{|ATTRIBUTE "dt_limited_by" \{/ { skip = 1; depth = 0 }
    skip { depth += gsub(/\{/, "{"); depth -= gsub(/\}/, "}"); if (depth <= 0) skip = 0; next }
    /STRSIZE/ { next }
    { print }' | sed "s|$2/|ROOT/|g"
}
# What a resume records about itself is not state and is left out: /checkpoint's note ("resumed
# from ..."), /parameters' dt_mode and dt_limited_by (the resumed run takes the stored dt, which
# is compared) and /checkpoint/walls/planes/travel (the distance a plane moved since the run or the
# resume began, a diagnostic). /checkpoint's step, time and status are compared as text.
DIFF_EXCLUDE=(--exclude-path /parameters --exclude-path /checkpoint/walls/planes/travel
  --exclude-attribute /checkpoint)
state_attrs() { for a in step time status; do h5dump -a "/checkpoint/$a" "$1" | grep '(0)'; done; }
status=0
for pair in "runs-slurm/$profile/$ref:runs-local/$profile/$ref" "$jobs_root:runs-local/$profile/$other"; do
  a=${pair%%:*} b=${pair#*:}
  for f in packing.h5 jammed.h5 bending.h5; do
    if h5diff -q "${DIFF_EXCLUDE[@]}" "$a/$f" "$b/$f" > /dev/null 2>&1 &&
       [ "$(params "$a/$f" "${a%%/*}")" = "$(params "$b/$f" "${b%%/*}")" ] &&
       [ "$(state_attrs "$a/$f")" = "$(state_attrs "$b/$f")" ]; then
      echo "ok   $a/$f = $b/$f"
    else
      echo "FAIL $a/$f differs from $b/$f:"
      h5diff -r "${DIFF_EXCLUDE[@]}" "$a/$f" "$b/$f" | grep -v '^0 differences' | head -40 || true
      diff <(params "$a/$f" "${a%%/*}") <(params "$b/$f" "${b%%/*}") | head -20 || true
      status=1
    fi
  done
done
[ $status -eq 0 ] && echo "test-slurm: passed" && rm -rf runs-local runs-slurm runs-slurm-jobs
exit $status
