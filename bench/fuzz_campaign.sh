#!/usr/bin/env bash
# A fuzzing campaign over kspin's readers (tests/fuzz/targets.hpp), in the background:
#     bash bench/fuzz_campaign.sh [--seconds 1800] [--runs 10000000] [--targets gset,qubo_coo,...] [--out runs/fuzz]
# Builds build-fuzz/ with clang (-DKSPIN_FUZZ=ON: libFuzzer + AddressSanitizer + UBSan), then runs
# each target for --seconds (default 1800) or --runs executions (default 10^7), whichever ends
# first, on its corpus OUT/corpus/<target>, seeded from tests/fuzz/corpus/<target> and kept
# between runs, so a second run resumes from what the first found. Crashes, check failures and
# sanitizer reports land in OUT/findings/<target>/; each target's libFuzzer log in
# OUT/logs/<target>.log; the table (target, executions, seconds, coverage edges, findings) in
# OUT/table.md. A target whose log already ends its run ("Done") is
# skipped; an interrupted one runs again from its corpus.
# A finding is fixed by saving its input under tests/fuzz/corpus/<target>/, which ctest replays, and
# its outcome in tests/fuzz/expected.txt (kspin_fuzz_replay --print TARGET FILE gives the line).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=1800
runs=10000000
targets="gset,edge_list,partition,qubo_orlib,qubo_mqlib,qubo_qbsolv,qubo_coo,assignment,einsum,cotengra_json,rlsolver,linear_path,ssa_path,qsim,npy,sliced_plan,rl_config_ppo,rl_config_ddpg,rl_checkpoint_ppo,rl_checkpoint_ddpg,rl_evaluations,rl_result,mujoco_task_choice,mujoco_config"
out=runs/fuzz
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --targets) targets="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    *) echo "fuzz_campaign.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DKSPIN_FUZZ=ON \
  -DKSPIN_BUILD_EXAMPLES=OFF -DKSPIN_BUILD_BENCHMARKS=OFF -DKSPIN_PACKAGE_TESTS=OFF > /dev/null
cmake --build build-fuzz --target kspin_fuzz
mkdir -p "$out/logs" "$out/corpus" "$out/findings"
for target in ${targets//,/ }; do
  log="$out/logs/$target.log"
  # Done (runs or time reached), not an interrupted run, which also prints its final stats.
  if [ -f "$log" ] && grep -q "^Done [0-9]* runs in" "$log"; then continue; fi
  mkdir -p "$out/corpus/$target" "$out/findings/$target"
  cp -n tests/fuzz/corpus/"$target"/* "$out/corpus/$target/" 2>/dev/null || true
  echo "== $target for $seconds s"
  KSPIN_FUZZ_TARGET="$target" build-fuzz/tests/fuzz/kspin_fuzz "$out/corpus/$target" -max_total_time="$seconds" -runs="$runs" \
    -artifact_prefix="$out/findings/$target/" -print_final_stats=1 -max_len=65536 > "$log" 2>&1 || true
done
{
  echo "| target | executions | seconds | coverage edges | findings |"
  echo "|---|---|---|---|---|"
  for target in ${targets//,/ }; do
    log="$out/logs/$target.log"
    [ -f "$log" ] || continue
    runs=$(grep -o "stat::number_of_executed_units: *[0-9]*" "$log" | grep -o "[0-9]*$" | tail -1)
    time=$(grep -o "^Done [0-9]* runs in [0-9]* second" "$log" | grep -o "in [0-9]*" | grep -o "[0-9]*" | tail -1 || true)
    edges=$(grep -o "cov: [0-9]*" "$log" | tail -1 | grep -o "[0-9]*" || true)
    findings=$(find "$out/findings/$target" -type f | wc -l)
    echo "| $target | ${runs:-?} | ${time:-?} | ${edges:-?} | $findings |"
  done
} > "$out/table.md"
cat "$out/table.md"
