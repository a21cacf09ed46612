#!/usr/bin/env bash
# Plots the evaluation curves of `kspin-rl train --out DIR` runs like the paper's Fig. 2: mean
# deterministic return against environment steps, with a band of +- one standard deviation across
# seeds (from DIR/curve.csv), one curve per run.
#
#   scripts/plot_returns.sh OUT.png DIR [DIR ...]      (label: the directory's name)
#   scripts/plot_returns.sh OUT.png DIR=label ...
# Needs gnuplot (Debian: gnuplot-nox, installed by scripts/install-deps.sh).
set -euo pipefail
if [ "$#" -lt 2 ]; then
  echo "usage: $0 OUT.png DIR[=label] [DIR[=label] ...]" >&2
  exit 2
fi
out=$1
shift
command -v gnuplot >/dev/null || { echo "plot_returns.sh: gnuplot is not installed (apt-get install gnuplot-nox)" >&2; exit 1; }
plots=()
colors=("#1f77b4" "#d62728" "#2ca02c" "#9467bd" "#ff7f0e" "#8c564b")
i=0
for run in "$@"; do
  dir=${run%%=*}
  label=$(basename "$dir")
  [ "$run" != "$dir" ] && label=${run#*=}
  csv="$dir/curve.csv"
  [ -s "$csv" ] || { echo "plot_returns.sh: $csv is missing or empty (run kspin-rl train --out $dir first)" >&2; exit 1; }
  color=${colors[$((i % ${#colors[@]}))]}
  # columns: environment_steps,mean_return,std_return,min_return,max_return,seeds
  plots+=("'$csv' using 1:(\$2-\$3):(\$2+\$3) with filledcurves fc rgb '$color' fs transparent solid 0.2 noborder notitle")
  plots+=("'$csv' using 1:2 with linespoints lw 2 pt 7 ps 0.6 lc rgb '$color' title '${label//\'/} (mean +- std over seeds)'")
  i=$((i + 1))
done
joined=$(IFS=,; echo "${plots[*]}")
gnuplot <<EOF
set terminal pngcairo size 900,560 enhanced font 'sans,11'
set output '$out'
set datafile separator ','
set key below
set grid
set xlabel 'environment steps'
set ylabel 'return of the deterministic policy'
plot $joined
EOF
echo "wrote $out"
