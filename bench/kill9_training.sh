#!/usr/bin/env bash
# Crash safety of training (issue 26): a kspin-rl training killed with SIGKILL at KILLS random
# moments (rollouts, updates, checkpoint and log writes alike) and resumed each time ends at the
# uninterrupted run's final returns, to the last digit.
#     bash bench/kill9_training.sh [BUILD_DIR] [OUT_DIR]   (defaults build-o3, runs/kill9; from the source tree)
#     KILLS=20 SEED=1 (the moments are drawn from SEED)
# The training: PPO+H on Pendulum (bench/configs/pendulum-ppo.cfg), 2 seeds of 98304 steps on
# one thread, a checkpoint after every iteration (--checkpoint-every 0). First the uninterrupted
# run (its wall time T), then the killed one: each start is killed after a delay drawn uniformly
# in [0, 2 T / KILLS] until KILLS kills have hit a live process, then it runs to the end. The
# final JSON lines and summary.json are compared with their time fields removed; curve.csv must
# be equal byte for byte. Prints one line per kill and the verdict; exits 1 on a difference.
set -euo pipefail
build=${1:-build-o3}
out=${2:-runs/kill9}
kills=${KILLS:-20}
RANDOM=${SEED:-1}
program=$build/examples/kspin-rl
args=(train --env pendulum --algo ppo+h --steps 98304 --seeds 2 --threads 1 --config bench/configs/pendulum-ppo.cfg
      --checkpoint-every 0 --json)
rm -rf "$out"
mkdir -p "$out"
start=$(date +%s.%N)
"$program" "${args[@]}" --out "$out/reference" > "$out/reference.json" 2> "$out/reference.log"
seconds=$(echo "$(date +%s.%N) - $start" | bc -l)
echo "uninterrupted: $seconds s"
limit_ms=$(echo "2000 * $seconds / $kills" | bc -l | cut -d. -f1)
hit=0
starts=0
while [ "$hit" -lt "$kills" ]; do
  starts=$((starts + 1))
  delay_ms=$(( (RANDOM * 32768 + RANDOM) % (limit_ms + 1) ))
  "$program" "${args[@]}" --out "$out/killed" > "$out/killed.json" 2>> "$out/killed.log" &
  pid=$!
  sleep "$(echo "$delay_ms / 1000" | bc -l)"
  if kill -9 "$pid" 2> /dev/null; then
    wait "$pid" 2> /dev/null || true
    hit=$((hit + 1))
    done_iterations=$(cat "$out"/killed/seed-*/iterations.csv 2> /dev/null | grep -vc '^[a-z]' || true)
    echo "kill $hit at ${delay_ms} ms after start $starts (iteration rows logged so far: $done_iterations)"
  else
    wait "$pid" || true
    echo "start $starts finished before its kill at ${delay_ms} ms"
    break
  fi
done
"$program" "${args[@]}" --out "$out/killed" > "$out/killed.json" 2>> "$out/killed.log"
# The JSON line and summary.json without their one time field (seconds_per_seed).
strip() { grep '^{' "$1" | sed -E 's/, "seconds_per_seed": [0-9.e+-]+//'; }
status=0
if [ "$(strip "$out/reference.json")" != "$(strip "$out/killed.json")" ]; then echo "the final JSON lines differ"; status=1; fi
if [ "$(strip "$out/reference/summary.json")" != "$(strip "$out/killed/summary.json")" ]; then echo "summary.json differs"; status=1; fi
if ! cmp -s "$out/reference/curve.csv" "$out/killed/curve.csv"; then echo "curve.csv differs"; status=1; fi
if [ "$status" -eq 0 ]; then
  echo "$hit of $kills kills resumed to the uninterrupted run's final returns ($starts starts)"
else
  echo "$hit kills: a difference (see $out)"
fi
exit "$status"
