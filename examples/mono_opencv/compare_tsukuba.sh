#!/usr/bin/env bash
# Runs rbslam_mono and the OpenCV baseline rbslam_mono_opencv on the Tsukuba sequence at
# 640x480 and 320x240 (--half) and prints one Markdown table from their printed lines.
#
#   examples/mono_opencv/compare_tsukuba.sh BUILD_DIR DATA_DIR [OUT_DIR]
#
# DATA_DIR: the Tsukuba folder itself or a folder holding tsukuba/ (e.g. ../shared/data).
# OUT_DIR (default: a new mktemp folder): one sub-folder per run with the tool's outputs and
# its full log (run.log). A run that fails or prints no ATE line gets a row saying so.
# To add a variant, add a line to RUNS below: "label|program (relative to BUILD_DIR)|options".
set -u

if [[ $# -lt 2 || "$1" == "-h" || "$1" == "--help" ]]; then
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  [[ $# -lt 2 ]] && exit 2 || exit 0
fi
build=$1
data=$2
out=${3:-$(mktemp -d /tmp/compare_tsukuba.XXXXXX)}
if [[ -f "$data/frame_00000.jpg" ]]; then
  tsukuba=$data
elif [[ -f "$data/tsukuba/frame_00000.jpg" ]]; then
  tsukuba=$data/tsukuba
else
  echo "compare_tsukuba.sh: no frame_00000.jpg in '$data' or '$data/tsukuba'" >&2
  exit 3
fi
mkdir -p "$out" || exit 3

RUNS=(
  "rbslam_mono 20 particles, c2f|examples/mono_cli/rbslam_mono|"
  "rbslam_mono 20 particles, c2f, paper's motion proposal|examples/mono_cli/rbslam_mono|--proposal motion"
  "rbslam_mono 8 particles, c2f|examples/mono_cli/rbslam_mono|--particles 8"
  "rbslam_mono 20 particles, full grid|examples/mono_cli/rbslam_mono|--search full"
  "rbslam_mono 20 particles, RANSAC-8pt|examples/mono_cli/rbslam_mono|--search ransac"
  "rbslam_mono_opencv|examples/mono_opencv/rbslam_mono_opencv|"
)
# rbslam_mono runs once per seed (SEEDS, default "1 2 3"); the OpenCV baseline has no seed.
read -r -a SEED_LIST <<< "${SEEDS:-1 2 3}"
RESOLUTIONS=("640x480|" "320x240|--half")

# First match of an extended regex's group 1 in a file ("" if none).
# (sed's delimiter is a control character: the patterns contain '/').
field() {
  local d=$'\001'
  sed -nE "s${d}$2${d}\\1${d}p" "$1" | head -n 1
}

echo "| system | resolution | poses evaluated | ATE % of path | ATE cm | RPE trans cm / rot deg | ms CPU per frame | exit |"
echo "|---|---|---|---|---|---|---|---|"
for res in "${RESOLUTIONS[@]}"; do
  res_name=${res%%|*}
  res_opt=${res#*|}
  for run in "${RUNS[@]}"; do
    IFS='|' read -r base_label prog base_opts <<< "$run"
    seeds=("${SEED_LIST[@]}")
    [[ "$prog" == *rbslam_mono_opencv ]] && seeds=("")
    for seed in "${seeds[@]}"; do
    label=$base_label
    opts=$base_opts
    if [[ -n "$seed" ]]; then
      label="$base_label, seed $seed"
      opts="$base_opts --seed $seed"
    fi
    exe=$build/$prog
    dir=$out/$(echo "${label}_${res_name}" | tr -c 'A-Za-z0-9_.\n-' '_')
    mkdir -p "$dir"
    log=$dir/run.log
    if [[ ! -x "$exe" ]]; then
      echo "| $label | $res_name | – | – | – | – | – | not built ($exe) |"
      continue
    fi
    # shellcheck disable=SC2086  # options are split on purpose
    "$exe" --tsukuba "$tsukuba" $res_opt $opts --quiet --out "$dir" > "$log" 2>&1
    rc=$?
    # ms/frame: "X ms/frame total" (OpenCV baseline), else the sum of rbslam_mono's
    # "X ms/frame tracker" and "Y ms/frame filter".
    ms=$(field "$log" '.* ([0-9.]+) ms/frame total.*')
    if [[ -z "$ms" ]]; then
      t=$(field "$log" '.* ([0-9.]+) ms/frame tracker.*')
      f=$(field "$log" '.* ([0-9.]+) ms/frame filter.*')
      if [[ -n "$t" && -n "$f" ]]; then
        ms=$(awk -v a="$t" -v b="$f" 'BEGIN { printf "%.2f", a + b }')
      fi
    fi
    # One row per "ATE (Sim(3), N what): rmse X cm = Y % of the Z m path" line (every frame,
    # key frames, ...), with the "RPE (what, N pairs): trans rmse X cm, rot rmse Y deg" line
    # that follows it.
    rows=$(awk -v label="$label" -v res="$res_name" -v ms="${ms:--}" -v rc="$rc" '
      function num(s, re,   m) { if (match(s, re)) { m = substr(s, RSTART, RLENGTH); gsub(/[^0-9.]/, "", m); return m } return "" }
      /^ATE \(Sim\(3\), / {
        what = $0; sub(/^ATE \(Sim\(3\), /, "", what); sub(/\).*/, "", what)
        cm = num($0, "rmse [0-9.]+ cm"); pct = num($0, "= [0-9.]+ %"); pending = 1; next
      }
      /^RPE \(/ && pending {
        rw = $0; sub(/^RPE \(/, "", rw); sub(/,.*/, "", rw)
        t = num($0, "trans rmse [0-9.]+ cm"); r = num($0, "rot rmse [0-9.]+ deg")
        printf "| %s | %s | %s | %s | %s | %s / %s (%s) | %s | %s |\n", label, res, what, pct, cm, t, r, rw, (n++ ? "(same run)" : ms), rc
        pending = 0
      }' "$log")
    if [[ -z "$rows" ]]; then
      echo "| $label | $res_name | – | – | – | – | ${ms:-–} | $rc (no ATE line, see $log) |"
    else
      echo "$rows"
    fi
    done
  done
done
echo
echo "outputs and logs: $out"
