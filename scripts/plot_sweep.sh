#!/usr/bin/env bash
# Issue 27's figure: mean final return against its seeds' std for every cell of the H-term sweep
# (bench/mujoco_sweep.py --table --csv FILE), one panel per task, with the 95% bootstrap CIs of
# both as error bars; PPO is the black square, the K = 16 cells (issue 12's lambda = 0.01 among
# them) are joined in order of lambda.
#
#   scripts/plot_sweep.sh SWEEP.csv OUT.png
# Needs gnuplot (Debian: gnuplot-nox, installed by scripts/install-deps.sh).
set -euo pipefail
if [ "$#" -ne 2 ]; then
  echo "usage: $0 SWEEP.csv OUT.png" >&2
  exit 2
fi
csv=$1 out=$2
command -v gnuplot >/dev/null || { echo "plot_sweep.sh: gnuplot is not installed (apt-get install gnuplot-nox)" >&2; exit 1; }
[ -s "$csv" ] || { echo "plot_sweep.sh: no $csv (bench/mujoco_sweep.py --table --csv $csv first)" >&2; exit 1; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# columns: task,cell,lambda,K,mean,mean_low,mean_high,std,std_low,std_high,helps
for task in hopper halfcheetah; do
  awk -F, -v task="$task" 'NR > 1 && $1 == task && $2 == "ppo" { print $8, $5, $9, $10, $6, $7 }' "$csv" > "$scratch/$task-ppo.dat"
  awk -F, -v task="$task" 'NR > 1 && $1 == task && $4 == 16 { print $3, $8, $5, $9, $10, $6, $7 }' "$csv" |
    sort -g | cut -d' ' -f2- > "$scratch/$task-k16.dat"
  awk -F, -v task="$task" 'NR > 1 && $1 == task && $4 != "" && $4 != 16 { print $8, $5, $9, $10, $6, $7, "K=" $4 }' \
    "$csv" > "$scratch/$task-k.dat"
  awk -F, -v task="$task" 'NR > 1 && $1 == task && $4 == 16 {
      if (split($2, a, "lambda2\\^") == 2) { split(a[2], b, "-K"); label = "2^{" b[1] "}" } else label = $3  # 0.01: the study'"'"'s
      print $8, $5, label }' "$csv" > "$scratch/$task-labels.dat"
done
panel() {  # task title
  local t=$1 title=$2
  if [ ! -s "$scratch/$t-ppo.dat" ] && [ ! -s "$scratch/$t-k16.dat" ]; then  # a sweep still running
    echo "set title '$title: no cell finished yet'; plot [0:1] [0:1] NaN notitle"
    return
  fi
  local plots="'$scratch/$t-k16.dat' using 1:2:3:4:5:6 with xyerrorlines lw 2 lc rgb '#1f77b4' title 'PPO+H, K = 16 (lambda rising)', "
  plots+="'$scratch/$t-labels.dat' using 1:2:(sprintf('{/=9 %s}', stringcolumn(3))) with labels offset 3,0.8 notitle, "
  [ -s "$scratch/$t-k.dat" ] && plots+="'$scratch/$t-k.dat' using 1:2:3:4:5:6 with xyerrorbars pt 9 ps 1.5 lc rgb '#d62728' title 'PPO+H, K = 4 and 64', "
  [ -s "$scratch/$t-k.dat" ] && plots+="'$scratch/$t-k.dat' using 1:2:7 with labels offset 0,-1.2 notitle, "
  plots+="'$scratch/$t-ppo.dat' using 1:2:3:4:5:6 with xyerrorbars pt 5 ps 1.5 lc rgb 'black' title 'PPO'"
  echo "set title '$title'; plot $plots"
}
gnuplot <<EOF
set terminal pngcairo size 1200,520 enhanced font 'sans,11'
set output '$out'
set multiplot layout 1,2
set key below
set grid
set xlabel 'std of the final return over 10 seeds'
set ylabel 'mean final return'
$(panel hopper Hopper-v4)
$(panel halfcheetah HalfCheetah-v4)
unset multiplot
EOF
echo "wrote $out"
