#!/bin/sh
# pipeline/run_stage.sh's resume rules (docs/pipeline.md, "Interrupted runs and resume"), with a
# stand-in stage executable. ctest PipelineResumeKey. Usage: run_stage_resume.sh <scratch folder>
# Claims: an interrupted stage resumes on the next run with the same config, input and build; a
# rebuilt executable keeps the checkpoint and refuses to start over (exit 2, saying how to resume
# it) unless GRANBEAM_RESUME_ANY_BUILD=1, which resumes and logs the change of build; a changed config
# discards the checkpoint even then; a stage killed outright (SIGKILL) after a periodic checkpoint
# resumes from it, and GRANBEAM_CHECKPOINT_MINUTES sets the period the stage is given; a second
# run of an output whose first run still holds its lock does not start.
set -u
tmp=$1
rm -rf "$tmp" && mkdir -p "$tmp"
status=0
fail() { echo "FAIL $*"; status=1; }
wrapper=$(pwd)/pipeline/run_stage.sh
cd "$tmp" || exit 1
# The stand-in: interrupted (exit 3, writes the checkpoint) while the file 'interrupt' exists,
# killed by SIGKILL after a periodic checkpoint while 'kill' exists, else writes its output,
# recording how it started and its checkpoint period.
cat > granbeam-fake <<'FAKE'
#!/bin/sh
out="" how="" minutes=""
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift ;;
    --config) how="config $2"; shift ;;
    --resume) how="resume $(cat "$2")"; shift ;;
    --checkpoint-minutes) minutes=$2; shift ;;
  esac
  shift
done
if [ -e interrupt ]; then echo "segment of $how" > "${out%.h5}.interrupted.h5"; exit 3; fi
if [ -e kill ]; then echo "periodic of $how" > "${out%.h5}.interrupted.h5"; kill -9 $$; fi
echo "$how every $minutes" > "$out"
FAKE
chmod +x granbeam-fake
echo "a = 1" > cfg.toml
echo "input" > in.h5
run() { "$wrapper" ./granbeam-fake cfg.toml in.h5 out.h5 stage.log 1 > run.out 2>&1; echo $?; }

touch interrupt
[ "$(run)" = 3 ] || fail "1: the interrupted stage did not exit 3"
[ -f out.interrupted.h5 ] && [ ! -e out.h5 ] || fail "1: no checkpoint, or an output, after the interruption"
rm interrupt
[ "$(run)" = 0 ] || fail "1: the resumed stage failed"
grep -q "^resume segment of config" out.h5 || fail "1: same build did not resume: $(cat out.h5)"
[ ! -e out.interrupted.h5 ] && [ ! -e out.h5.resume-key ] || fail "1: checkpoint or key left behind"

rm -f out.h5; touch interrupt; run > /dev/null; rm interrupt
touch -d '2 minutes ago' granbeam-fake  # another build: other mtime
[ "$(run)" = 2 ] || fail "2: the stage with another build's checkpoint did not refuse (exit 2)"
[ "$(cat out.interrupted.h5)" = "segment of config cfg.toml" ] || fail "2: another build's checkpoint was not kept as it was"
[ ! -e out.h5 ] || fail "2: an output was written over another build's checkpoint: $(cat out.h5)"
grep -q "GRANBEAM_RESUME_ANY_BUILD=1" run.out || fail "2: no hint at GRANBEAM_RESUME_ANY_BUILD: $(cat run.out)"

touch -d '1 minute ago' granbeam-fake
rc=$(GRANBEAM_RESUME_ANY_BUILD=1 run)
[ "$rc" = 0 ] || fail "3: the stage resumed with the override failed"
grep -q "^resume segment of config" out.h5 || fail "3: the override did not resume: $(cat out.h5)"
grep -q "with another build" stage.log || fail "3: the change of build is not in the log"

rm -f out.h5; touch interrupt; run > /dev/null; rm interrupt
echo "a = 2" > cfg.toml
rc=$(GRANBEAM_RESUME_ANY_BUILD=1 run)
grep -q "^config cfg.toml" out.h5 || fail "4: a checkpoint of another config was resumed: $(cat out.h5)"

rm -f out.h5; touch kill
rc=$(GRANBEAM_CHECKPOINT_MINUTES=5 run); rm kill
[ "$rc" = 137 ] || fail "5: the killed stage exited $rc, not 137"
grep -q "periodic checkpoint out.interrupted.h5 kept" run.out || fail "5: no word of the kept checkpoint: $(cat run.out)"
[ "$(GRANBEAM_CHECKPOINT_MINUTES=5 run)" = 0 ] || fail "5: the resumed stage failed"
grep -q "^resume periodic of config cfg.toml every 5$" out.h5 || fail "5: the killed stage's checkpoint was not resumed with period 5: $(cat out.h5)"
rm -f out.h5; run > /dev/null
grep -q "every 30$" out.h5 || fail "6: the default checkpoint period is not 30 minutes: $(cat out.h5)"

# 7. A second run of the same output while the first holds its lock stops (exit 2, saying so)
# and leaves the first's files alone.
rm -f out.h5
flock out.h5.lock sleep 2 &
holder=$!
sleep 0.5
[ "$(run)" = 2 ] || fail "7: a second run of a locked output did not stop with exit 2"
grep -q "is being computed by another run" run.out || fail "7: no word of the other run: $(cat run.out)"
[ ! -e out.h5 ] || fail "7: the second run wrote an output"
wait $holder
[ "$(run)" = 0 ] || fail "7: the run after the lock was released failed"

[ $status = 0 ] && echo "run_stage resume rules: all claims hold"
exit $status
