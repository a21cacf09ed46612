#!/usr/bin/env bash
# The executor's scaling on Sycamore m10 (issue 23, bench/README.md): one plan of width 24 with 4
# slices, contracted on 1 rank x 1 thread, 1 x 2 threads, 2 ranks and 4 ranks (oversubscribed).
#   bash bench/tnco_contract_scaling.sh [BUILD_DIR]   (default build-o3; run from the source tree)
set -euo pipefail
build=${1:-build-o3}
program=$build/examples/kspin-tnco
circuit=../shared/data/sycamore/circuit_n53_m10_s0_e0_pABCDCDAB.qsim
plan=$(mktemp --suffix=.plan)
trap 'rm -f "$plan"' EXIT
"$program" "$circuit" --max-width 24 --min-slices 4 --time-limit 10 --plan "$plan" --quiet
echo "== 1 rank x 1 thread"; "$program" "$circuit" --evaluate "$plan" --contract --quiet
echo "== 1 rank x 2 threads"; "$program" "$circuit" --evaluate "$plan" --contract --threads 2 --quiet
echo "== 2 ranks x 1 thread"; mpirun -n 2 --allow-run-as-root "$program" "$circuit" --evaluate "$plan" --contract --quiet
echo "== 4 ranks x 1 thread (oversubscribed)"
mpirun -n 4 --oversubscribe --allow-run-as-root "$program" "$circuit" --evaluate "$plan" --contract --quiet
