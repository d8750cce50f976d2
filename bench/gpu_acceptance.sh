#!/usr/bin/env bash
# One call on the GPU machine for the acceptance runs that need a GPU, sized to a short device budget:
# build (CUDA, sm_90 + PTX), the GPU tests, damBreakObstacle to its endTime, the wall-pressure validation case
# and the damBreak2D resolution study. Everything under $OUT is packed into $OUT/all.tgz at the end (the device
# tool returns only a few files), also when the time limit cuts the run short.
# Usage: SPHFOAM_COMMIT=<commit> bash bench/gpu_acceptance.sh [seconds]   (default 480)
set -u -o pipefail
OUTDIR=${OUT:-$PWD/gpu-out}
mkdir -p "$OUTDIR"
limit=${1:-480}
B=$PWD/build-gpu
pack() { (cd "$OUTDIR" && tar czf all.tgz --exclude all.tgz . 2> /dev/null && find . -type f ! -name all.tgz -delete); }
trap pack EXIT
timeout "$limit" bash -c '
set -u
OUTDIR=$1 B=$2
log() { echo "=== $* ($(date +%T))"; }
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv | tee "$OUTDIR/gpu.txt"
log build
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > "$OUTDIR/configure.log" 2>&1 || { tail -20 "$OUTDIR/configure.log"; exit 1; }
utils=$(bash bench/utilityTargets.sh "$B")
cmake --build "$B" -j"$(nproc)" --target sph sphSeed sphFoam sphGpuTests $utils > "$OUTDIR/build.log" 2>&1 || { grep -E "error" "$OUTDIR/build.log" | head -20; exit 1; }
cuobjdump --list-elf "$B/libsph/libsph.so" | head -2
log gpu tests
(cd "$B" && ctest -L gpu --output-on-failure > "$OUTDIR/ctest-gpu.log" 2>&1; grep -E "Passed|Failed|Skipped|tests passed|restart|RMS" "$OUTDIR/ctest-gpu.log" | head -30)
export SPHFOAM_BUILD_DIR=$B SPHFOAM_SKIP_DEPENDENCY_CHECK=1 OMP_WAIT_POLICY=PASSIVE PATH=$B/applications:$B/utilities:$PATH
log damBreakObstacle
rm -rf /tmp/dbo && cp -r cases/damBreakObstacle /tmp/dbo && /tmp/dbo/Allrun > "$OUTDIR/dbo.out" 2>&1; echo "damBreakObstacle rc=$?"
mkdir -p "$OUTDIR/dbo" && cp -r /tmp/dbo/postProcessing /tmp/dbo/log.* "$OUTDIR/dbo/"
grep -E "^ExecutionTime|particle-steps/s" /tmp/dbo/log.sphFoam | tail -2
log damBreakWallPressure
validation/Allvalidate -nobuild -light -engine cuda -work "$OUTDIR/validation" -report "$OUTDIR/validation" damBreakWallPressure 2>&1 | tail -12
log resolutionStudy
validation/resolutionStudy -nobuild -light -engine cuda -work "$OUTDIR/resolution" -report "$OUTDIR/resolution" 25 50 100 2>&1 | tail -12
log done
' _ "$OUTDIR" "$B"
echo "rc=$?"
