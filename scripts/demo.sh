#!/usr/bin/env bash
# Installs what is missing, builds rbslam (host, Release) and runs the main demo.
#   scripts/demo.sh [arguments for the demo]
# Environment: RBSLAM_JOBS (default 2), RBSLAM_BUILD_DIR (default <repo>/build-demo),
# RBSLAM_SKIP_BOOTSTRAP=1 to skip scripts/bootstrap.sh, RBSLAM_DATA_DIR (data for demos that use it).
set -euo pipefail

# The demo: a CMake target and the path of its executable under the build directory.
DEMO_TARGET=rbslam_slam_demo
DEMO_PROGRAM=examples/slam_demo/rbslam_slam_demo

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${RBSLAM_BUILD_DIR:-$ROOT/build-demo}
JOBS=${RBSLAM_JOBS:-2}

if [ "${RBSLAM_SKIP_BOOTSTRAP:-0}" != 1 ]; then
  "$ROOT/scripts/bootstrap.sh"
fi
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S "$ROOT" -B "$BUILD_DIR" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DRBSLAM_BUILD_TESTS=OFF -DRBSLAM_BUILD_EXAMPLES=ON
fi
cmake --build "$BUILD_DIR" -j "$JOBS" --target "$DEMO_TARGET" rbslam_mono_cli rbslam_mono_synth
echo "demo.sh: running $DEMO_PROGRAM $*"
"$BUILD_DIR/$DEMO_PROGRAM" "$@"

# The monocular chain on images: frames rendered by rbslam_mono_synth (a camera sliding
# sideways while its yaw swings, EuRoC layout with an IMU), then rbslam_mono: KLT tracks ->
# the filter -> trajectory, landmarks, map.svg, ATE against the rendered ground truth.
MONO_DIR=$BUILD_DIR/demo_mono
echo
echo "== rbslam_mono on a rendered image sequence (examples/mono_cli): $MONO_DIR"
"$BUILD_DIR/examples/mono_cli/rbslam_mono_synth" --motion wobble --frames 90 --euroc --out "$MONO_DIR/frames"
"$BUILD_DIR/examples/mono_cli/rbslam_mono" --euroc "$MONO_DIR/frames" --gyro --quiet --out "$MONO_DIR/out"
echo "demo.sh: map: $MONO_DIR/out/map.svg (real images: rbslam_mono --tsukuba DIR, examples/mono_cli/README.md)"
