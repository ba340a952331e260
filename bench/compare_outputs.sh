#!/usr/bin/env bash
# compare_outputs.sh: show that two wavebuoy builds behave byte for byte the same.
#
# Usage:
#   bench/compare_outputs.sh [--quick] [--peers] OLD_WAVEBUOY NEW_WAVEBUOY [WORKDIR]
#
#   OLD_WAVEBUOY, NEW_WAVEBUOY  the two programs (e.g. /work/base/build/apps/wavebuoy/wavebuoy
#                               and build/apps/wavebuoy/wavebuoy); OLD vs OLD checks that the
#                               battery itself is deterministic.
#   WORKDIR                     default: a new `mktemp -d`. It gets inputs/ (copies of the
#                               repository's examples/, tests/data/ and data/, plus a generated
#                               elevation record), old/ and new/ (one folder per build: every
#                               output file, and _cmd/NAME.{stdout,stderr,rc} per command),
#                               norm/ (normalised copies, see below) and meta/ (expected exit
#                               codes and the time of each command). A WORKDIR of an earlier run of
#                               this script is reused (its folders are replaced); any other
#                               non-empty folder is refused.
#   --quick                     leave out `study paper` with the 86,756-case joint grid (the
#                               longest command: 20-35 s per build on this 2-core VM while other
#                               builds were running); everything else still runs.
#   --peers                     also run the NumPy peer on NEW: `bench/peers.py --quick`, which
#                               must report "bit-identical 8/8" (about 15 s).
#
# The script can be run from any directory: the repository (for the example and data files and
# bench/peers.py) is the parent of the folder this script is in. Exit status: 0 when every compared
# file is the same (and nothing unexpected happened), 1 otherwise, 2 for a usage error.
#
# What it does:
#   1. Runs the same battery of commands, with the same arguments and the same relative file
#      names, once with each build, in WORKDIR/old and WORKDIR/new as the current folder
#      (sequentially, so that both builds get the same machine). argv[0] is set to "wavebuoy"
#      (`exec -a`) so that --help and error texts do not depend on where a build lives; inputs are
#      referred to as ../inputs/..., so no output contains WORKDIR. Every command's stdout,
#      stderr and exit code are kept. Every command must exit 0 on OLD except the intended error
#      cases (which must exit non-zero); anything else is reported as UNEXPECTED and fails.
#   2. Compares old/ and new/ file by file (cmp), captured streams and exit codes included, after
#      the normalisations below, and prints one line per file (`same` / `DIFFERS`, or that a
#      file exists on one side only), a diff excerpt for a differing text file, then a few
#      checks inside each build (the same CSV for 1 and 2 threads, an interrupted-and-resumed
#      sweep equal to an uninterrupted one), then `N passed, M failed`.
#
# The battery (124 commands; measured 46-84 s per build on this 2-core VM at load average 3-6
# from other builds, plus ~10 s for the comparison; --quick saves the full study):
#   --version, --help of the program and of every command (the CLI's text is behaviour too);
#   simulate: default text, --json, --scheme rk4 (text, and --dt 0.01 --json), --rtol/--atol,
#     --duration/--window, --set, hydro.drag_model=relative, each examples/*.toml (text + json),
#     a PM sea by --set, a measured elevation record (wave.type = record), --timeseries
#     (adaptive with --output-dt 0.05, and rk4), --plot PNG and SVG, a configuration written by
#     `config -o` and run again;
#   config: plain, --plain, --config, --config + --set, -o FILE;
#   bench: text, --json, rectifier single, policies threshold_upstroke and always, rk4, --timeseries,
#     --plot PNG/SVG (--plot-cycles), --tension-input (the bench's own time series);
#   calibrate: text, --json, --experiments FILE, a 3-parameter fit on one experiment (the
#     identifiability warning on stderr); validate: text and --json;
#   sweep: a 2-D grid (CSV + manifest), an adaptive 1-D sweep, another 2-D grid with --threads 1
#     and --threads 2 (and checked equal), --resume of a finished sweep (with --plot), a sweep
#     interrupted by SIGKILL and resumed (made deterministic, below), --plot 1-D / 2-D curves with
#     two --plot-y / heat map, a sweep over wave.seed of a JONSWAP sea;
#   optimize: nlopt (text with --history, and --json), grid (--json --history), a --constraint
#     (COBYLA), CRS2 + Nelder-Mead with --seed, min:KEY, --objective aep (tiny budget, --history);
#   pareto: -o + --plot PNG, --json + --plot SVG, a --constraint, --threads 1 (front checked equal);
#   study paper: --no-joint --max-evals 40 (text, then rerun in the same folder: the resumable
#     sweeps), --format png --json; and the full study (joint grid) with --json unless --quick;
#   matrix: 2 x 2 bins, 1 seed, 120 s (CSV, JSON, runs CSV, --plot PNG), --resume of it, 2 seeds
#     with --json and --plot SVG, a PM sea;
#   aep: on that matrix (text, --json, --period dpd), without a matrix (simulating the occupied
#     bins, 60 s), --schedule-threshold with a tiny budget (and with the paper's joint optimum);
#   error cases (stderr and exit code compared): unknown key in a file, misspelled --set key, bad
#     value (--dt 1, negative inertia), buoy too heavy, a bench-only policy in simulate, missing
#     configuration / NDBC / matrix / experiments files, an unwritable output (exit 4), a bad plot
#     extension, an unknown option, no subcommand, sweep without --vary, a journal of another
#     sweep, grid method without steps, a bad NSGA-II population, a swden file given as stdmet.
#   Figures are skipped (on both sides alike) when gnuplot is not on PATH.
#
# The interrupted sweep: a 200-case sweep runs on one thread (rows reach the journal in index
# order) and is killed with SIGKILL as soon as its journal FILE.partial holds more than K = 4
# rows; the journal is then cut back to its first K rows, which is what a kill at that instant
# would have left, so the resumed run (and its "computed now" count and manifest) is the same on
# every run. The cut journal is kept (sweep_int.journal_at_kill) and compared too.
#
# Normalised (and only this; printed with counts at the end): values that are wall-clock times.
#   wall_s        the value of every JSON key "wall_s" (sweep/matrix manifests, optimize/pareto/
#                 study JSON), in *.json files and captured stdout: sed
#                 's/("wall_s": *)NUMBER/\1"<wall_s>"/g'. sed rather than jq, because jq re-prints
#                 every number (200.0 becomes 200) and would hide real differences.
#   seconds       timing phrases on captured stdout: "N evaluations in 0.02 s" (optimize, pareto),
#                 "from the journal) in 0.02 s" (sweep), "computed now) in 0.1 s" (matrix).
#   Everything else must be identical, e.g. "computed_this_run", "threads" and "fingerprint" of
#   the manifests (so OLD and NEW must run on the same machine: "threads" records the cores).
#
# The NumPy peer (bench/peers.py, Debian's /usr/bin/python3 with NumPy and SciPy): a port of the
# rk4 path that must match `wavebuoy sweep --scheme rk4` bit for bit. Quick check (2 x 2 x 2 grid,
# ~15 s; run by --peers):
#   /usr/bin/python3 bench/peers.py --quick --wavebuoy NEW_WAVEBUOY
#     -> "NumPy rk4 vs wavebuoy rk4 CSV, 8 cases: max 0.00e+00, ..., bit-identical 8/8"
# The full 86,756-case comparison is `/usr/bin/python3 bench/peers.py --wavebuoy NEW_WAVEBUOY`
# (4-5 minutes; `--numpy-cases N` runs NumPy on N random grid points only, but wavebuoy still
# sweeps the whole grid).
set -euo pipefail
shopt -s extglob

usage() {
  sed -n '4,5p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

QUICK=0
PEERS=0
pos=()
while [ $# -gt 0 ]; do
  case $1 in
    --quick) QUICK=1 ;;
    --peers) PEERS=1 ;;
    -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "compare_outputs.sh: unknown option $1" >&2; usage ;;
    *) pos+=("$1") ;;
  esac
  shift
done
if [ ${#pos[@]} -lt 2 ] || [ ${#pos[@]} -gt 3 ]; then usage; fi

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)

resolve_bin() {
  local b=$1
  if [[ $b != */* ]]; then b=$(command -v "$b" || true); fi
  if [ -z "$b" ] || [ ! -x "$b" ] || [ -d "$b" ]; then
    echo "compare_outputs.sh: not an executable: $1" >&2
    exit 2
  fi
  readlink -f "$b"
}
OLD_BIN=$(resolve_bin "${pos[0]}")
NEW_BIN=$(resolve_bin "${pos[1]}")

MARKER=.compare_outputs_workdir
if [ ${#pos[@]} -eq 3 ]; then
  WORKDIR=${pos[2]}
  mkdir -p "$WORKDIR"
  WORKDIR=$(cd "$WORKDIR" && pwd -P)
  if [ -e "$WORKDIR/$MARKER" ]; then
    rm -rf "${WORKDIR:?}/old" "${WORKDIR:?}/new" "${WORKDIR:?}/norm" "${WORKDIR:?}/inputs" \
      "${WORKDIR:?}/meta"
  elif [ -n "$(ls -A "$WORKDIR")" ]; then
    echo "compare_outputs.sh: $WORKDIR is not empty (and not a WORKDIR of this script)" >&2
    exit 2
  fi
else
  WORKDIR=$(mktemp -d "${TMPDIR:-/tmp}/compare_outputs.XXXXXX")
fi
touch "$WORKDIR/$MARKER"
mkdir -p "$WORKDIR/meta"

# The same environment for both builds (gnuplot and the C library see the same locale and zone).
export LC_ALL=C TZ=UTC
HAVE_GNUPLOT=0
command -v gnuplot > /dev/null 2>&1 && HAVE_GNUPLOT=1

# ---------------------------------------------------------------------------------------------
# Inputs, shared by both builds (read-only by convention), at ../inputs from each build's folder.
IN="$WORKDIR/inputs"
mkdir -p "$IN/tests"
cp -R "$REPO/examples" "$IN/examples"
cp -R "$REPO/tests/data" "$IN/tests/data"
cp -R "$REPO/data" "$IN/data"
# A measured-looking elevation record (CSV t,eta; 300 s at 4 Hz) for wave.type = record.
awk 'BEGIN { print "t,eta"; pi = 3.141592653589793
  for (i = 0; i <= 1200; i++) { t = i * 0.25
    printf "%.2f,%.6f\n", t, 0.8 * sin(2 * pi * 0.15 * t) + 0.3 * sin(2 * pi * 0.31 * t + 1) } }' \
  > "$IN/record.csv"
EX=../inputs/examples
DATA=../inputs/tests/data
NDBC=../inputs/tests/data/ndbc

# ---------------------------------------------------------------------------------------------
# Running one command. Globals while a battery runs: DIR (the build's folder), BIN, TAG.
now() { echo "${EPOCHREALTIME/,/.}"; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f", b - a }'; }

# run EXPECT NAME ARGS...: EXPECT is ok (must exit 0 on OLD) or err (must exit non-zero).
run() {
  local expect=$1 name=$2 rc=0 t0
  shift 2
  t0=$(now)
  (cd "$DIR" && exec -a wavebuoy "$BIN" "$@") \
    > "$DIR/_cmd/$name.stdout" 2> "$DIR/_cmd/$name.stderr" || rc=$?
  echo "$rc" > "$DIR/_cmd/$name.rc"
  echo "$name $expect $rc $(since "$t0")" >> "$WORKDIR/meta/$TAG.commands"
}
ok() { run ok "$@"; }
err() { run err "$@"; }
plot() { # a command that draws: run only when gnuplot is there (the same on both sides)
  if [ $HAVE_GNUPLOT = 1 ]; then run ok "$@"; fi
}

# The interrupted sweep (see the header): kill -9 once the journal has more than K rows, then
# cut the journal to its first K rows and resume.
interrupted_sweep() {
  local K=4 pid rc=0 lines=0 i
  local grid=(sweep --vary pto.inertia=0.05:0.5:0.05 --vary pto.gear_ratio=0.5:2.4:0.1
    --duration 200)
  local args=("${grid[@]}" --threads 1 --out sweep_int.csv)
  # monitor mode: the job gets its own process group (pgid = pid), so that the kill also reaches
  # the real program when the build given is a wrapper script
  set -m
  (cd "$DIR" && exec -a wavebuoy "$BIN" "${args[@]}") \
    > "$DIR/_cmd/sweep_int_killed.stdout" 2> "$DIR/_cmd/sweep_int_killed.stderr" &
  pid=$!
  set +m
  for ((i = 0; i < 6000; i++)); do # at most 60 s
    if [ -f "$DIR/sweep_int.csv.partial" ]; then
      lines=$(wc -l < "$DIR/sweep_int.csv.partial")
      [ "$lines" -gt $((K + 2)) ] && break # magic line + CSV header + more than K rows
    fi
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.01
  done
  kill -9 -- "-$pid" 2> /dev/null || true
  { wait "$pid"; } 2> /dev/null || rc=$?
  echo "$rc" > "$DIR/_cmd/sweep_int_killed.rc" # 137 if killed; 0 would mean it finished first
  echo "sweep_int_killed killed $rc -" >> "$WORKDIR/meta/$TAG.commands"
  if [ -f "$DIR/sweep_int.csv.partial" ]; then
    head -n $((K + 2)) "$DIR/sweep_int.csv.partial" > "$DIR/sweep_int.journal_at_kill"
    cp "$DIR/sweep_int.journal_at_kill" "$DIR/sweep_int.csv.partial"
  fi
  ok sweep_int_resumed "${args[@]}" --resume
  # the reference: the same sweep, uninterrupted (and on all cores)
  ok sweep_int_reference "${grid[@]}" --out sweep_int_ref.csv
}

P3=(--param pto.inertia=0.05:0.5 --param pto.gear_ratio=0.5:5 --param control.threshold_rpm=0:200)
P2=(--param pto.inertia=0.05:0.5 --param pto.gear_ratio=0.5:5)

battery() {
  # --- help and version
  ok version --version
  ok help --help
  local c
  for c in simulate config bench calibrate validate sweep optimize pareto study matrix aep; do
    ok "help_$c" "$c" --help
  done
  ok help_study_paper study paper --help

  # --- simulate
  ok sim_text simulate
  ok sim_json simulate --json
  ok sim_rk4 simulate --scheme rk4
  ok sim_rk4_dt_json simulate --scheme rk4 --dt 0.01 --json
  ok sim_tol_json simulate --rtol 1e-9 --atol 1e-11 --json
  ok sim_window_json simulate --duration 120 --window 60:120 --json
  ok sim_set simulate --set pto.gear_ratio=2.2 --set control.threshold_rpm=190
  ok sim_relative_drag_json simulate --set hydro.drag_model=relative --json
  local f n
  for f in "$IN"/examples/*.toml; do
    n=$(basename "$f" .toml)
    ok "sim_ex_${n}" simulate --config "$EX/$n.toml"
    ok "sim_ex_${n}_json" simulate --config "$EX/$n.toml" --json
  done
  ok sim_pm_json simulate --scheme rk4 --duration 300 --set wave.type=pm --set wave.hs=2 \
    --set wave.tp=9 --set wave.seed=4 --json
  ok sim_record simulate --scheme rk4 --duration 120 --set wave.type=record \
    --set wave.record_file=../inputs/record.csv
  ok sim_record_json simulate --scheme rk4 --duration 120 --set wave.type=record \
    --set wave.record_file=../inputs/record.csv --json
  ok sim_timeseries simulate --timeseries ts.csv --output-dt 0.05
  ok sim_timeseries_rk4 simulate --scheme rk4 --set control.threshold_rpm=100 \
    --timeseries ts_rk4.csv
  plot sim_plot_png simulate --plot run.png
  plot sim_plot_svg simulate --config "$EX/paper_joint_optimum.toml" --plot run.svg

  # --- config
  ok config_default config
  ok config_plain config --plain
  ok config_file config --config "$EX/paper_joint_optimum.toml"
  ok config_file_set config --config "$DATA/config/case.toml" --set pto.inertia=0.25
  ok config_out config --set pto.inertia=0.25 --set sim.scheme=rk4 -o case_out.toml
  ok sim_config_out_json simulate --config case_out.toml --json

  # --- bench, calibrate, validate
  ok bench_text bench
  ok bench_json bench --json
  ok bench_single_json bench --rectifier single --json
  ok bench_upstroke_json bench --policy threshold_upstroke --set control.threshold_rpm=100 --json
  ok bench_always bench --policy always
  ok bench_rk4_json bench --scheme rk4 --amplitude 0.12 --frequency 0.3 --json
  ok bench_timeseries bench --timeseries bench_ts.csv
  ok bench_tension_json bench --tension-input bench_ts.csv --json
  plot bench_plot_png bench --plot bench.png
  plot bench_plot_svg bench --rectifier single --plot bench.svg --plot-cycles 2
  ok calibrate_text calibrate
  ok calibrate_json calibrate --json
  ok calibrate_experiments_json calibrate --experiments ../inputs/data/prototype_measurements.csv \
    --use a10cm_I0.10,a12cm_I0.10 --json
  ok calibrate_fit3 calibrate --fit transmission,generator.power_constant,pto.friction \
    --use a10cm_I0.10
  ok validate_text validate
  ok validate_json validate --json

  # --- sweep
  # shellcheck disable=SC2054  # the commas are part of the values
  local G2=(--scheme rk4 --vary pto.inertia=0.1:0.3:0.1 --vary pto.gear_ratio=1,2)
  ok sweep_2d sweep "${G2[@]}" --out sweep.csv
  ok sweep_adaptive sweep --vary control.threshold_rpm=0:200:50 --out sweep_adaptive.csv
  local GT=(--scheme rk4 --vary pto.inertia=0.05:0.5:0.05 --vary control.threshold_rpm=0:200:50)
  ok sweep_threads1 sweep "${GT[@]}" --threads 1 --out sweep_t1.csv
  ok sweep_threads2 sweep "${GT[@]}" --threads 2 --out sweep_t2.csv
  ok sweep_resume_done sweep "${G2[@]}" --out sweep.csv --resume
  plot sweep_resume_done_plot sweep "${G2[@]}" --out sweep.csv --resume --plot sweep_resumed.png
  interrupted_sweep
  plot sweep_plot_1d sweep --scheme rk4 --vary pto.inertia=0.05:0.5:0.05 --out sweep_1d.csv \
    --plot sweep_1d.png
  plot sweep_plot_curves sweep "${G2[@]}" --out sweep_curves.csv --plot sweep_curves.svg \
    --plot-y mean_electrical_power_w --plot-y peak_tension_n
  plot sweep_plot_heatmap sweep --scheme rk4 --vary pto.inertia=0.05:0.5:0.05 \
    --vary control.threshold_rpm=0:200:10 --out sweep_heat.csv --plot sweep_heat.png
  ok sweep_seeds sweep --vary wave.seed=0:2:1 --set wave.type=jonswap --set wave.hs=1.5 \
    --set wave.te=7 --scheme rk4 --duration 120 -o seeds.csv

  # --- optimize
  ok opt_nlopt optimize --scheme rk4 "${P3[@]}" --max-evals 60 --history opt_hist.csv
  ok opt_nlopt_json optimize --scheme rk4 "${P3[@]}" --max-evals 60 --json
  ok opt_grid_json optimize --scheme rk4 --method grid --param pto.inertia=0.1:0.5:0.1 \
    --param pto.gear_ratio=0.5:2:0.5 --json --history opt_grid_hist.csv
  ok opt_constraint_json optimize --scheme rk4 "${P3[@]}" --constraint 'peak_tension<=2500' \
    --max-evals 60 --json --history opt_constraint_hist.csv
  ok opt_crs2 optimize --scheme rk4 "${P2[@]}" --global crs2 --seed 3 --local neldermead \
    --max-evals 50
  ok opt_min_tension optimize --scheme rk4 "${P2[@]}" --objective min:peak_tension_n \
    --constraint 'mean_power>=400' --max-evals 40
  ok opt_aep_json optimize --objective aep --ndbc "$NDBC/41009h2021.txt" \
    --param pto.gear_ratio=0.5:3 --scheme rk4 --max-evals 3 --aep-duration 30 --json \
    --history opt_aep_hist.csv

  # --- pareto
  local PP=(--scheme rk4 "${P2[@]}" --population 8 --generations 3)
  plot pareto_text pareto "${PP[@]}" -o front.csv --plot front.png
  ok pareto_json pareto "${PP[@]}" --json
  plot pareto_json_svg pareto "${PP[@]}" --json --plot front.svg -o front_json.csv
  ok pareto_constraint pareto "${PP[@]}" --constraint 'peak_tension<=3000' \
    --objective max:mean_power --objective min:mean_tension -o front_constraint.csv
  ok pareto_threads1 pareto "${PP[@]}" --threads 1 -o front_t1.csv

  # --- study paper
  ok study_short study paper --out-dir study_short --no-joint --max-evals 40
  ok study_short_rerun study paper --out-dir study_short --no-joint --max-evals 40
  ok study_png_json study paper --out-dir study_png --no-joint --max-evals 40 --format png --json
  if [ $QUICK = 0 ]; then
    ok study_full_json study paper --out-dir study_full --json
  fi

  # --- matrix, aep
  # shellcheck disable=SC2054
  local M=(--hs 0.75,1.25 --te 5.5,6.5 --seeds 1 --duration 120)
  if [ $HAVE_GNUPLOT = 1 ]; then
    ok matrix_text matrix "${M[@]}" --out matrix.csv --plot matrix.png
  else
    ok matrix_text matrix "${M[@]}" --out matrix.csv
  fi
  ok matrix_resume matrix "${M[@]}" --out matrix.csv --resume
  plot matrix_json matrix --hs 0.75:1.25:0.5 --te 5.5:6.5:1 --seeds 2 --duration 60 \
    --out matrix2.csv --json --plot matrix2.svg
  ok matrix_pm matrix --hs 1.25 --te 5.5,7.5 --seeds 1 --duration 60 --set wave.te=7 \
    --set wave.type=pm \
    --out matrix_pm.csv
  ok aep_matrix aep --ndbc "$NDBC/41009h2021.txt" --matrix matrix.csv
  ok aep_matrix_json aep --ndbc "$NDBC/41009h2021.txt" --matrix matrix.csv --json
  ok aep_matrix_dpd aep --ndbc "$NDBC/41009h2021.txt" --matrix matrix.csv --period dpd
  ok aep_simulated_json aep --ndbc "$NDBC/41009h2021.txt" --seeds 1 --duration 60 --json
  ok aep_schedule aep --ndbc "$NDBC/41009h2021.txt" --duration 20 --schedule-threshold 0,100
  ok aep_schedule_joint_json aep --ndbc "$NDBC/41009h2021.txt" \
    --config "$EX/paper_joint_optimum.toml" --duration 20 --schedule-threshold 0:200:100 --json

  # --- error cases: message and exit code must match too
  err err_no_subcommand
  err err_unknown_option simulate --bogus
  err err_typo_file simulate --config "$DATA/config/typo.toml"
  err err_typo_set simulate --set pto.gear_ratoi=2
  err err_bad_dt simulate --dt 1
  err err_negative simulate --set pto.inertia=-1
  err err_bad_type simulate --set pto.inertia=true
  err err_heavy simulate --set buoy.mass=1000
  err err_bench_policy simulate --set control.policy=always
  err err_missing_config simulate --config nope.toml
  err err_unwritable simulate --timeseries nodir/ts.csv
  err err_plot_ext simulate --plot run.pdf
  err err_bench_tension_file bench --tension-input nope.csv
  err err_calibrate_experiments calibrate --experiments nope.csv
  err err_sweep_no_vary sweep
  err err_sweep_bad_key sweep --vary pto.inertai=0.1,0.2 --out bad_key.csv
  printf 'not a journal\n' > "$DIR/other.csv.partial"
  err err_sweep_other_journal sweep "${G2[@]}" --out other.csv --resume
  err err_grid_no_step optimize --method grid --param pto.inertia=0.1:0.5
  err err_pareto_population pareto "${P2[@]}" --population 6
  err err_aep_missing_ndbc aep --ndbc nope.txt
  err err_aep_swden aep --ndbc "$NDBC/41010w2019_first48.txt" --matrix matrix.csv
  err err_aep_missing_matrix aep --ndbc "$NDBC/41009h2021.txt" --matrix nope.csv
}

run_battery() { # TAG BIN
  TAG=$1
  BIN=$2
  DIR="$WORKDIR/$TAG"
  mkdir -p "$DIR/_cmd"
  : > "$WORKDIR/meta/$TAG.commands"
  local t0
  t0=$(now)
  battery
  since "$t0" > "$WORKDIR/meta/$TAG.seconds"
}

echo "compare_outputs: OLD $OLD_BIN"
echo "                 NEW $NEW_BIN"
echo "                 WORKDIR $WORKDIR (repository $REPO)"
[ $HAVE_GNUPLOT = 1 ] || echo "                 gnuplot not found: the --plot commands are skipped"
[ $QUICK = 0 ] || echo "                 --quick: the full study paper (joint grid) is skipped"
run_battery old "$OLD_BIN"
run_battery new "$NEW_BIN"
printf 'battery: %d commands; wall time OLD %.1f s, NEW %.1f s\n\n' \
  "$(wc -l < "$WORKDIR/meta/old.commands")" "$(cat "$WORKDIR/meta/old.seconds")" \
  "$(cat "$WORKDIR/meta/new.seconds")"

# ---------------------------------------------------------------------------------------------
# Normalisation rules: NAME, the files it applies to (a bash pattern on the relative path), the
# sed -E expression.
RULE_NAME=(wall_s seconds seconds seconds)
RULE_FILES=('@(*.json|_cmd/*.stdout)' '_cmd/*.stdout' '_cmd/*.stdout' '_cmd/*.stdout')
RULE_MATCH=('("wall_s": *)-?[0-9][-+.eE0-9]*'
  '( evaluations in )[0-9]+\.[0-9]+( s)'
  '( from the journal\) in )[0-9]+\.[0-9]+( s)'
  '( computed now\) in )[0-9]+\.[0-9]+( s)')
RULE_REPL=('\1"<wall_s>"' '\1<seconds>\2' '\1<seconds>\2' '\1<seconds>\2')
declare -A RULE_COUNT=() RULE_FILECOUNT=()

declare -A APPLIED=() # "old/REL" or "new/REL" -> the rules applied to that file

# Applies the rules to both sides: for each rule, the files it covers that contain its pattern
# are copied to norm/SIDE/REL (once) and edited there with sed -E; the raw outputs stay as they are.
normalise_all() {
  local side i rel k cnt
  local -a cand hits
  for side in old new; do
    for i in "${!RULE_NAME[@]}"; do
      cand=()
      for rel in "${FILES[@]}"; do
        # shellcheck disable=SC2053
        [[ $rel == ${RULE_FILES[$i]} ]] && [ -e "$WORKDIR/$side/$rel" ] && cand+=("$rel")
      done
      [ ${#cand[@]} -gt 0 ] || continue
      mapfile -t hits < <(cd "$WORKDIR/$side" && { grep -lE -- "${RULE_MATCH[$i]}" "${cand[@]}" || true; })
      [ ${#hits[@]} -gt 0 ] || continue
      k=${RULE_NAME[$i]}
      cnt=$(cd "$WORKDIR/$side" && grep -ohE -- "${RULE_MATCH[$i]}" "${hits[@]}" | wc -l)
      RULE_COUNT[$k]=$((${RULE_COUNT[$k]:-0} + cnt))
      RULE_FILECOUNT[$k]=$((${RULE_FILECOUNT[$k]:-0} + ${#hits[@]}))
      for rel in "${hits[@]}"; do
        if [ ! -e "$WORKDIR/norm/$side/$rel" ]; then
          mkdir -p "$(dirname "$WORKDIR/norm/$side/$rel")"
          cp "$WORKDIR/$side/$rel" "$WORKDIR/norm/$side/$rel"
        fi
        sed -E -i "s/${RULE_MATCH[$i]}/${RULE_REPL[$i]}/g" "$WORKDIR/norm/$side/$rel"
        [[ " ${APPLIED[$side/$rel]:-} " == *" $k "* ]] ||
          APPLIED[$side/$rel]="${APPLIED[$side/$rel]:+${APPLIED[$side/$rel]} }$k"
      done
    done
  done
}

is_text() { [ ! -s "$1" ] || [ "$(tr -d '\000' < "$1" | wc -c)" = "$(stat -c %s "$1")" ]; }

PASS=0
FAIL=0
pass() { PASS=$((PASS + 1)); }
fail() { FAIL=$((FAIL + 1)); }

# Unexpected exit codes on OLD (every command must succeed except the intended errors).
while read -r name expect rc _; do
  case $expect in
    ok) [ "$rc" = 0 ] && continue ;;
    err) [ "$rc" != 0 ] && continue ;;
    killed) [ "$rc" = 137 ] && continue ;;
  esac
  echo "UNEXPECTED on OLD: $name exited $rc (expected: $expect); see $WORKDIR/old/_cmd/$name.stderr"
  fail
done < "$WORKDIR/meta/old.commands"

echo "file by file (old/ vs new/):"
mapfile -t FILES < <(cd "$WORKDIR" && { (cd old && find . -type f); (cd new && find . -type f); } |
  sed 's|^\./||' | LC_ALL=C sort -u)
normalise_all
for rel in "${FILES[@]}"; do
  o="$WORKDIR/old/$rel"
  n="$WORKDIR/new/$rel"
  if [ ! -e "$o" ] || [ ! -e "$n" ]; then
    side=new
    [ -e "$o" ] && side=old
    printf '%-8s %s   (only in %s/)\n' DIFFERS "$rel" "$side"
    fail
    continue
  fi
  co=$o cn=$n note=""
  [ -z "${APPLIED[old/$rel]:-}" ] || co="$WORKDIR/norm/old/$rel"
  [ -z "${APPLIED[new/$rel]:-}" ] || cn="$WORKDIR/norm/new/$rel"
  if [ -n "${APPLIED[old/$rel]:-}${APPLIED[new/$rel]:-}" ]; then
    note="   (normalised: old ${APPLIED[old/$rel]:-none}; new ${APPLIED[new/$rel]:-none})"
  fi
  if cmp -s "$co" "$cn"; then
    printf '%-8s %s%s\n' same "$rel" "$note"
    pass
  else
    printf '%-8s %s%s\n' DIFFERS "$rel" "$note"
    fail
    if is_text "$co" && is_text "$cn"; then
      diff -u --label "old/$rel" --label "new/$rel" "$co" "$cn" | head -n 30 | sed 's/^/    /' || true
    else
      printf '    binary: %s bytes vs %s bytes; %s\n' "$(stat -c %s "$co")" "$(stat -c %s "$cn")" \
        "$(cmp "$co" "$cn" 2>&1 | head -n 1 || true)"
    fi
  fi
done

# Checks inside each build: outputs that must not depend on the thread count or on an
# interruption.
echo
echo "inside each build:"
check_same() { # TAG A B WHAT
  local d="$WORKDIR/$1"
  if [ -e "$d/$2" ] && [ -e "$d/$3" ] && cmp -s "$d/$2" "$d/$3"; then
    printf '%-8s %s: %s = %s (%s)\n' same "$1" "$2" "$3" "$4"
    pass
  else
    printf '%-8s %s: %s vs %s (%s)\n' DIFFERS "$1" "$2" "$3" "$4"
    fail
  fi
}
for tag in old new; do
  check_same $tag sweep_t1.csv sweep_t2.csv "sweep, 1 vs 2 threads"
  check_same $tag sweep_int.csv sweep_int_ref.csv "killed and resumed vs uninterrupted"
  [ $HAVE_GNUPLOT = 0 ] || check_same $tag front.csv front_t1.csv "pareto, all cores vs 1 thread"
  # the journal cut at the kill holds rows 0..K-1 in order (one thread)
  if [ -e "$WORKDIR/$tag/sweep_int.journal_at_kill" ] &&
    [ "$(tail -n +3 "$WORKDIR/$tag/sweep_int.journal_at_kill" | cut -d, -f1 | paste -sd' ' -)" = \
      "0 1 2 3" ]; then
    printf '%-8s %s: %s\n' same $tag "sweep_int.journal_at_kill holds rows 0 1 2 3"
    pass
  else
    printf '%-8s %s: %s\n' DIFFERS $tag "sweep_int.journal_at_kill does not hold rows 0 1 2 3"
    fail
  fi
done

if [ $PEERS = 1 ]; then
  echo
  echo "NumPy peer: /usr/bin/python3 $REPO/bench/peers.py --quick --wavebuoy $NEW_BIN"
  if /usr/bin/python3 "$REPO/bench/peers.py" --quick --wavebuoy "$NEW_BIN" \
    > "$WORKDIR/meta/peers.txt" 2>&1; then
    line=$(grep 'NumPy rk4 vs wavebuoy rk4 CSV' "$WORKDIR/meta/peers.txt" || true)
    if [[ $line =~ bit-identical\ ([0-9]+)/([0-9]+) ]] &&
      [ "${BASH_REMATCH[1]}" = "${BASH_REMATCH[2]}" ]; then
      printf '%-8s %s\n' same "NumPy peer:${line#*:}"
      pass
    else
      printf '%-8s %s\n' DIFFERS "NumPy peer: ${line:-no result} (see $WORKDIR/meta/peers.txt)"
      fail
    fi
  else
    printf '%-8s %s\n' DIFFERS "NumPy peer failed (see $WORKDIR/meta/peers.txt)"
    fail
  fi
fi

echo
echo "normalisations applied (both sides; nothing else was changed):"
for k in wall_s seconds; do
  case $k in
    wall_s) what='JSON key "wall_s" (value -> "<wall_s>")' ;;
    seconds) what='stdout timing "evaluations in X s" / "from the journal) in X s" / "computed now) in X s" (X -> <seconds>)' ;;
  esac
  printf '  %-8s %s: %d occurrences in %d files\n' "$k" "$what" "${RULE_COUNT[$k]:-0}" \
    "${RULE_FILECOUNT[$k]:-0}"
done
echo
echo "$PASS passed, $FAIL failed   (outputs in $WORKDIR)"
[ "$FAIL" = 0 ]
