#!/usr/bin/env bash
# Usage: resume_check.sh PROGRAM CONFIG WORK STEPS ENVIRONMENT-ARGUMENTS...
# Starts a PPO run (CONFIG, a checkpoint after every iteration) on the environment the arguments name,
# kills it with SIGKILL as soon as its first checkpoint is on disk, runs it again with the same --out
# to the end, and requires the final returns and the simulation_failures count of an uninterrupted run:
# a killed run loses nothing that was checkpointed and counts a simulation event it replays once.
# The kill waits for the checkpoint instead of a fixed time, so a loaded machine (ctest -j, a
# sanitized build) only makes the test slower, never makes it fail. With SIGNAL=TERM (or INT) in
# the environment the run gets that signal instead of SIGKILL: it must stop after its iteration,
# save its checkpoint, say it was interrupted and exit with 143 (130). With MIN_FAILURES=N the
# uninterrupted run must also count at least N simulation failures (else equal counts could both
# be 0 and show nothing).
set -u
program=$1 config=$2 work=$3 steps=$4
shift 4
fail() { echo "resume_check: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"
arguments=(train "$@" --algo ppo --steps "$steps" --seeds 1 --config "$config" --checkpoint-every 0 --json)

"$program" "${arguments[@]}" --out "$work/killed" > "$work/killed.out" 2> "$work/killed.err" &
pid=$!
checkpoint=$work/killed/seed-1/checkpoint.bin
for ((tick = 0; tick < 6000; ++tick)); do  # up to 10 minutes, polled every 0.1 s
  [[ -f $checkpoint ]] && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
signal=${SIGNAL:-KILL}
case $signal in KILL) expected=137 ;; TERM) expected=143 ;; INT) expected=130 ;; *) fail "SIGNAL must be KILL, TERM or INT" ;; esac
kill -"$signal" "$pid" 2> /dev/null
{ wait "$pid"; } 2> /dev/null  # no "Killed" line from the shell
code=$?
[[ -f $checkpoint ]] || fail "no checkpoint was written (exit code $code): $(tail -5 "$work/killed.err")"
# 137 = killed by SIGKILL, 143 / 130 = stopped by SIGTERM / SIGINT; anything else means the run
# ended on its own before the signal
((code == expected)) || fail "exit code $code after SIG$signal (expected $expected): $(tail -5 "$work/killed.err")"
if [[ $signal != KILL ]]; then
  grep -q '"interrupted": true' "$work/killed.out" || fail "no \"interrupted\": true in the JSON line: $(cat "$work/killed.out")"
  grep -q "train: interrupted; 0 of 1 seeds finished" "$work/killed.err" || fail "no interrupt message: $(tail -5 "$work/killed.err")"
fi
[[ ! -f $work/killed/seed-1/result.cfg ]] || fail "the killed run has a result.cfg: it was not killed mid-run"

resumed=$("$program" "${arguments[@]}" --out "$work/killed" 2> "$work/resumed.err") ||
  fail "resuming: exit code $?: $(tail -5 "$work/resumed.err")"
grep -q "seed 1: continued from" "$work/resumed.err" || fail "the second run did not continue: $(tail -5 "$work/resumed.err")"
whole=$("$program" "${arguments[@]}" --out "$work/whole" 2> "$work/whole.err") ||
  fail "the uninterrupted run: exit code $?: $(tail -5 "$work/whole.err")"

for field in '"final_returns": \[[^]]*\]' '"simulation_failures": [0-9]*'; do
  a=$(grep -o "$field" <<< "$resumed")
  b=$(grep -o "$field" <<< "$whole")
  [[ -n $a && $a == "$b" ]] || fail "resumed run: ${a:-nothing}; uninterrupted run: ${b:-nothing}"
  echo "resumed run and uninterrupted run agree: $a"
done
failures=$(grep -o '"simulation_failures": [0-9]*' <<< "$whole" | grep -o '[0-9]*$')
((${failures:-0} >= ${MIN_FAILURES:-0})) || fail "the uninterrupted run counts ${failures:-no} simulation failures, fewer than ${MIN_FAILURES}"
