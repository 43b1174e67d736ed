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
  "rbslam_mono|examples/mono_cli/rbslam_mono|"
  "rbslam_mono_opencv|examples/mono_opencv/rbslam_mono_opencv|"
)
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
    IFS='|' read -r label prog opts <<< "$run"
    exe=$build/$prog
    dir=$out/${label}_${res_name}
    mkdir -p "$dir"
    log=$dir/run.log
    if [[ ! -x "$exe" ]]; then
      echo "| $label | $res_name | – | – | – | – | – | not built ($exe) |"
      continue
    fi
    # shellcheck disable=SC2086  # options are split on purpose
    "$exe" --tsukuba "$tsukuba" $res_opt $opts --quiet --out "$dir" > "$log" 2>&1
    rc=$?
    # "ATE (Sim(3), N what): rmse X cm = Y % of the Z m path"
    n=$(field "$log" '^ATE \(Sim\(3\), ([0-9]+ [a-z ]+)\):.*')
    ate_cm=$(field "$log" '^ATE \(Sim\(3\).*: rmse ([0-9.]+) cm = .*')
    ate_pct=$(field "$log" '^ATE \(Sim\(3\).* cm = ([0-9.]+) % of the .*')
    rpe_t=$(field "$log" '^RPE .*trans rmse ([0-9.]+) cm.*')
    rpe_r=$(field "$log" '^RPE .*rot rmse ([0-9.]+) deg.*')
    rpe_what=$(field "$log" '^RPE \((consecutive [a-z ]+),.*')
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
    if [[ -z "$ate_pct" ]]; then
      echo "| $label | $res_name | – | – | – | – | ${ms:-–} | $rc (no ATE line, see $log) |"
      continue
    fi
    echo "| $label | $res_name | $n | $ate_pct | $ate_cm | $rpe_t / $rpe_r (${rpe_what}) | ${ms:-–} | $rc |"
    # The OpenCV baseline also prints its key frames alone (rbslam_mono writes key frames only).
    kf=$(field "$log" '^key frames only \(([0-9]+)\):.*')
    if [[ -n "$kf" ]]; then
      kf_cm=$(field "$log" '^key frames only.*ATE rmse ([0-9.]+) cm.*')
      kf_pct=$(field "$log" '^key frames only.* cm = ([0-9.]+) % of.*')
      kf_t=$(field "$log" '^key frames only.*trans rmse ([0-9.]+) cm.*')
      kf_r=$(field "$log" '^key frames only.*rot rmse ([0-9.]+) deg.*')
      echo "| $label (its key frames only) | $res_name | $kf key frames | $kf_pct | $kf_cm | $kf_t / $kf_r (consecutive key frames) | (same run) | $rc |"
    fi
  done
done
echo
echo "outputs and logs: $out"
