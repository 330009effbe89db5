#!/usr/bin/env bash
# Reproduces the figures of the ICRA 2010 humanoid experiment on TALOS (docs/paper-reproduction.md):
# runs the offline runner hqp-paper (the paper scenario with per-stage costs and the
# equality-only comparison, and the self-collision variant with self-collision above and below
# reaching), then draws with gnuplot:
#   docs/figures/fig1_stage_costs.png    cost per stack stage: from scratch / stage to stage / warm start (+ cascade)
#   docs/figures/fig2_cost_over_time.png cost over time, active inequalities
#   docs/figures/fig3_joints.png         normalised hip, chest and arm joints (limits at -1 and 1)
#   docs/figures/fig4_task_errors.png    task errors over time (log scale)
#   docs/figures/fig5_self_collision.png minimum arm distance and hand error, self-collision above / below reaching
# and docs/figures/paper_numbers.json (the runs' summaries).
#
#   bash launch_scripts/paper_plots.sh [--build-dir DIR] [--data-dir DIR] [--plots-only] [--steps N]
#                                      [--self-collision-only]
#
# --build-dir: where hqp-paper is (built if missing; default build). --data-dir: the runs' CSV
# (default BUILD_DIR/paper). --plots-only: redraw from existing runs. --steps: shorten the paper run.
# --self-collision-only: only the self-collision runs (~10 s), fig5 and their entries of
# paper_numbers.json (the paper run with stage costs takes minutes).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=$ROOT/build
DATA_DIR=
PLOTS_ONLY=0
STEPS=
SC_ONLY=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) BUILD_DIR=$(cd "$2" && pwd); shift 2 ;;
    --data-dir) DATA_DIR=$2; shift 2 ;;
    --plots-only) PLOTS_ONLY=1; shift ;;
    --steps) STEPS=$2; shift 2 ;;
    --self-collision-only) SC_ONLY=1; shift ;;
    -h|--help) sed -n 2,20p "$0"; exit 0 ;;
    *) echo "paper_plots: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
DATA_DIR=${DATA_DIR:-$BUILD_DIR/paper}
FIG=$ROOT/docs/figures
CFG=$ROOT/components/config
mkdir -p "$FIG" "$DATA_DIR"
command -v gnuplot >/dev/null || { echo "paper_plots: gnuplot missing (bash launch_scripts/install_deps.sh installs gnuplot-nox)" >&2; exit 1; }

if [ $PLOTS_ONLY -eq 0 ]; then
  RUNNER=$BUILD_DIR/bin/hqp-paper
  if [ ! -x "$RUNNER" ]; then
    [ -f "$BUILD_DIR/CMakeCache.txt" ] || cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
    cmake --build "$BUILD_DIR" --target hqp-paper -j"$(nproc)"
  fi
  extra=()
  [ -n "$STEPS" ] && extra=(--steps "$STEPS")
  if [ $SC_ONLY -eq 0 ]; then
    echo "paper_plots: paper scenario (warm start, per-stage costs, equality-only comparison)"
    "$RUNNER" --scenario "$CFG/paper_scenario.json" --out "$DATA_DIR/main" --stage-costs --equality-costs --quiet "${extra[@]}"
  fi
  echo "paper_plots: self-collision variant, above and below reaching"
  "$RUNNER" --scenario "$CFG/paper_selfcollision_scenario.json" --out "$DATA_DIR/coll_above" --quiet
  "$RUNNER" --scenario "$CFG/paper_selfcollision_below_scenario.json" --out "$DATA_DIR/coll_below" --quiet
fi

M=$DATA_DIR/main/steps.csv
A=$DATA_DIR/coll_above/steps.csv
B=$DATA_DIR/coll_below/steps.csv
# Column number of a header name in a CSV.
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
need() { local c; c=$(col "$1" "$2"); [ -n "$c" ] || { echo "paper_plots: no column $2 in $1" >&2; exit 1; }; echo "$c"; }
DS=$(jq '.self_collision.d_s' "$CFG/paper_selfcollision_scenario.json")
common="set terminal pngcairo size 900,480 font 'Sans,10'; set datafile separator ','; set grid; set key top right"

if [ $SC_ONLY -eq 0 ]; then
SWITCH=$(jq '[.targets[].step | select(. > 0)] | min // 0' "$CFG/paper_scenario.json")
K=$(head -1 "$M" | tr ',' '\n' | grep -c '^c_warm_' || true)

# Fig. 1: cost per stack stage.
gnuplot <<EOF
$common
set output '$FIG/fig1_stage_costs.png'
set title 'Fig. 1 - computation cost per stack stage (TALOS, median over $(($(wc -l < "$M") - 1)) control steps)'
set datafile separator ' '
set ylabel 'time per stage (ms, log scale)'
set xlabel 'stack stage'
set logscale y
set yrange [0.001:20]
set termoption noenhanced
set xrange [0.4:$K.6]
set xtics 1
set style fill solid 0.8 border -1
set boxwidth 0.18
set key top left
z(x) = x > 0 ? x : 1/0
plot '$DATA_DIR/main/fig1.dat' using (\$1-0.3):(z(\$7)) with boxes lc rgb '#999999' title 'cascade baseline (dense QP per level)', \
     '' using (\$1-0.1):(z(\$3)) with boxes lc rgb '#d62728' title 'from scratch (HCOD, no warm start)', \
     '' using (\$1+0.1):(z(\$4)) with boxes lc rgb '#ff7f0e' title 'stage to stage (level warm start)', \
     '' using (\$1+0.3):(z(\$5+\$6)) with boxes lc rgb '#2ca02c' title 'warm start (level + time): descent', \
     '' using (\$1+0.3):(z(\$5)) with boxes lc rgb '#1f5f1f' title 'warm start: applying the previous active set', \
     '' using 1:(1):xticlabels(2) with points ps 0 notitle
EOF

# Fig. 2: cost over time.
T=$(need "$M" t); TOT=$(need "$M" total_us); WS=$(need "$M" warm_start_us); NA=$(need "$M" active_ineq)
SC=$(need "$M" "c_scratch_$K")
gnuplot <<EOF
$common
set output '$FIG/fig2_cost_over_time.png'
set title 'Fig. 2 - computation cost over time (full stack; target moved at t = $(awk "BEGIN{print $SWITCH*0.001}") s)'
set xlabel 'time (s)'
set ylabel 'solve time (ms)'
set y2label 'active inequalities'
set y2tics
set ytics nomirror
set logscale y
plot '$M' every ::1 using $T:(\$$SC/1000) with lines lc rgb '#d62728' lw 0.6 title 'from scratch', \
     '' every ::1 using $T:(\$$TOT/1000) with lines lc rgb '#2ca02c' lw 0.6 title 'warm start: solver', \
     '' every ::1 using $T:(\$$WS > 0 ? \$$WS/1000 : 1/0) with lines lc rgb '#1f5f1f' lw 0.6 title 'warm start: its warm-start part', \
     '' every ::1 using $T:$NA axes x1y2 with steps lc rgb '#1f77b4' lw 1.2 title 'active inequalities (right axis)'
EOF

# Fig. 3: normalised joints.
cols3=""
for j in leg_right_1_joint leg_right_2_joint leg_right_3_joint torso_1_joint torso_2_joint \
         arm_right_1_joint arm_right_2_joint arm_right_3_joint arm_right_4_joint arm_right_5_joint arm_right_6_joint arm_right_7_joint; do
  c=$(need "$M" "qn_$j")
  short=${j%_joint}
  cols3+="'$M' every ::1 using $T:$c with lines lw 1.3 title '${short//_/\\\\_}', "
done
gnuplot <<EOF
$common
set output '$FIG/fig3_joints.png'
set title 'Fig. 3 - normalised joint trajectories (hip, chest, right arm): -1 and 1 are the limits'
set xlabel 'time (s)'
set ylabel 'normalised position'
set yrange [-1.1:1.1]
set key outside right
set arrow from graph 0, first 1 to graph 1, first 1 nohead lc rgb 'black' lw 2
set arrow from graph 0, first -1 to graph 1, first -1 nohead lc rgb 'black' lw 2
set arrow from $(awk "BEGIN{print $SWITCH*0.001}"), graph 0 to $(awk "BEGIN{print $SWITCH*0.001}"), graph 1 nohead dt 2 lc rgb 'gray'
plot ${cols3%, }
EOF

# Fig. 4: task errors.
EC=$(need "$M" e_com); EL=$(need "$M" e_left_foot); ER=$(need "$M" e_right_foot); EH=$(need "$M" e_right_hand)
EHP=$(need "$M" e_hand_pos); EHR=$(need "$M" e_hand_rot)
gnuplot <<EOF
$common
set output '$FIG/fig4_task_errors.png'
set title 'Fig. 4 - task errors over time: the hand target is out of reach until t = $(awk "BEGIN{print $SWITCH*0.001}") s'
set xlabel 'time (s)'
set ylabel '||e|| (m, rad)'
set logscale y
set format y '10^{%T}'
set yrange [1e-12:10]
set key bottom left
f(x) = x > 1e-12 ? x : 1e-12
set arrow from $(awk "BEGIN{print $SWITCH*0.001}"), graph 0 to $(awk "BEGIN{print $SWITCH*0.001}"), graph 1 nohead dt 2 lc rgb 'gray'
plot '$M' every ::1 using $T:(f(\$$EH)) with lines lw 2 lc rgb '#d62728' title 'reach (6 dof)', \
     '' every ::1 using $T:(f(\$$EHP)) with lines lw 1 dt 2 lc rgb '#d62728' title 'reach: position (m)', \
     '' every ::1 using $T:(f(\$$EHR)) with lines lw 1 dt 3 lc rgb '#9467bd' title 'reach: orientation (rad)', \
     '' every ::1 using $T:(f(\$$EL)) with lines lw 1.5 lc rgb '#2ca02c' title 'left foot', \
     '' every ::1 using $T:(f(\$$ER)) with lines lw 1.5 lc rgb '#17becf' title 'right foot', \
     '' every ::1 using $T:(f(\$$EC)) with lines lw 1.5 lc rgb '#1f77b4' title 'CoM'
EOF

fi  # SC_ONLY

# Fig. 5: self-collision variant.
TA=$(need "$A" t); DA=$(need "$A" dmin_watch); HA=$(need "$A" e_right_hand)
TB=$(need "$B" t); DB=$(need "$B" dmin_watch); HB=$(need "$B" e_right_hand)
gnuplot <<EOF
set terminal pngcairo size 900,640 font 'Sans,10'
set output '$FIG/fig5_self_collision.png'
set datafile separator ','
set grid
set multiplot layout 2,1 title 'Self-collision variant: right-hand target across the torso'
set ylabel 'min distance, right arm (m)'
set key top right
set arrow from graph 0, first $DS to graph 1, first $DS nohead lc rgb 'black' lw 2 dt 2
set label 'd_s = $DS m' at graph 0.02, first $DS offset 0,0.7
plot '$A' every ::1 using $TA:$DA with lines lw 2 lc rgb '#2ca02c' title 'self-collision above reaching', \
     '$B' every ::1 using $TB:$DB with lines lw 2 lc rgb '#d62728' title 'self-collision below reaching'
unset arrow
unset label
set xlabel 'time (s)'
set ylabel 'hand error (m)'
plot '$A' every ::1 using $TA:$HA with lines lw 2 lc rgb '#2ca02c' title 'above', \
     '$B' every ::1 using $TB:$HB with lines lw 2 lc rgb '#d62728' title 'below'
unset multiplot
EOF

if [ $SC_ONLY -eq 0 ]; then
  jq -n --slurpfile m "$DATA_DIR/main/summary.json" --slurpfile a "$DATA_DIR/coll_above/summary.json" \
        --slurpfile b "$DATA_DIR/coll_below/summary.json" \
        '{paper: $m[0], self_collision_above: $a[0], self_collision_below: $b[0]}' \
    | sed "s|$ROOT/||g" > "$FIG/paper_numbers.json"
  cp "$DATA_DIR/main/fig1.dat" "$FIG/fig1.dat"
else  # keep the paper run's entry, replace the self-collision ones
  jq --slurpfile a "$DATA_DIR/coll_above/summary.json" --slurpfile b "$DATA_DIR/coll_below/summary.json" \
     '.self_collision_above = $a[0] | .self_collision_below = $b[0]' "$FIG/paper_numbers.json" \
    | sed "s|$ROOT/||g" > "$FIG/paper_numbers.json.tmp"
  mv "$FIG/paper_numbers.json.tmp" "$FIG/paper_numbers.json"
fi
ls -l "$FIG"
