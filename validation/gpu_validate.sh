#!/usr/bin/env bash
# One call on the GPU machine (no gnuplot, nothing persists): build the CUDA engine, run the validation cases and
# the damBreak2D resolution study, and leave only the small outputs under $OUT (system/, constant/, log.*,
# postProcessing/ of each copy: -light). Then, back on a machine with gnuplot:
#   validation/Allvalidate -collect <returned>/validation         # validation/REPORT.md, validation/figures/
#   validation/resolutionStudy -collect <returned>/resolution     # validation/resolutionStudy.md, figures
# Usage: SPHFOAM_COMMIT=<commit> bash validation/gpu_validate.sh [cases ...]   (default: damBreak2D hydrostaticTank damBreakWallPressure
#        damBreak3D). RESOLUTIONS="25 50 100" (default) sets the study's N; RESOLUTIONS="" skips it.
set -u -o pipefail
OUTDIR=${OUT:-$PWD/gpu-out}
mkdir -p "$OUTDIR"
B=$PWD/build-gpu
log() { echo "=== $* ($(date +%T))"; }

nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv | tee "$OUTDIR/gpu.txt"
log build
export PATH=/usr/local/cuda/bin:$PATH
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > "$OUTDIR/configure.log" 2>&1 ||
    { tail -30 "$OUTDIR/configure.log"; exit 1; }
grep -q "CUDA engine ON" "$OUTDIR/configure.log" || echo "WARNING: the CUDA engine is not built (see configure.log)"
# The applications and every utility (a case's Allrun may use any of them), not the tests.
targets="sphSeed sphFoam $(bash bench/utilityTargets.sh "$B")"
cmake --build "$B" -j"$(nproc)" --target $targets > "$OUTDIR/build.log" 2>&1 ||
    { grep -E "error" "$OUTDIR/build.log" | head -30; exit 1; }

export SPHFOAM_BUILD_DIR=$B SPHFOAM_SKIP_DEPENDENCY_CHECK=1 OMP_WAIT_POLICY=PASSIVE
log Allvalidate
validation/Allvalidate -nobuild -light -engine cuda -work "$OUTDIR/validation" -report "$OUTDIR/validation" "$@" 2>&1 |
    tee "$OUTDIR/allvalidate.log"
if [[ -n "${RESOLUTIONS-25 50 100}" ]]; then
    log resolutionStudy
    # shellcheck disable=SC2086
    validation/resolutionStudy -nobuild -light -engine cuda -work "$OUTDIR/resolution" -report "$OUTDIR/resolution" \
        ${RESOLUTIONS-25 50 100} 2>&1 | tee "$OUTDIR/resolution.log"
fi
log done
du -sh "$OUTDIR"
