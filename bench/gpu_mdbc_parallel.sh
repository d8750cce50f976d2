#!/usr/bin/env bash
# mDBC on CUDA ranks end to end: cases/damBreakWallPressure (mDBC walls, H/dx = 120) run serially on the CUDA
# engine and with `mpirun -np 2 sphFoam -parallel -engine cuda` (two ranks sharing the GPU, slabs along x),
# then probes and ./validate on each; the checks of both are printed side by side (issue 6: sphFoam refused
# mDBC on CUDA ranks until ParallelCuda.MdbcMatchesSerialCuda passed).
# MDBC_END=T sets endTime (default 0.8 s, t* = 3.2: the impact and the first peak). The committed 2 s take
# ~68,000 steps, which two ranks sharing one GPU did not finish in 280 s (a host round trip per exchange).
# MDBC_ENGINE=cpu checks this script on CPU ranks.
# Usage: bash bench/gpu_mdbc_parallel.sh   (from the repository root, after the build stage of gpu_run.sh;
#        bench/carriedBuildEnv.sh sets the environment). Results: $OUT/mdbcParallel/<run>/ (logs, checks).
set -u -o pipefail
source bench/carriedBuildEnv.sh
OUTDIR=${OUT:-$PWD/gpu-out}/mdbcParallel
B=$SPHFOAM_BUILD_DIR
export PATH=$B/applications:$B/utilities:$PATH SPHFOAM_VALIDATION_DATA=$PWD/validation/data
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=4
w=$(mktemp -d)
for run in serial np2; do
    d=$w/$run
    cp -a cases/damBreakWallPressure "$d"
    rm -f "$d/system/snapshotsDict"
    sed -i -E "s/^endTime: [0-9.]+/endTime: ${MDBC_END:-0.8}/" "$d/system/controlDict"
    sphSeed -case "$d" > "$d/log.sphSeed" 2>&1 || { tail -5 "$d/log.sphSeed"; continue; }
    start=$(date +%s)
    if [[ $run == serial ]]; then
        sphFoam -case "$d" -engine ${MDBC_ENGINE:-cuda} > "$d/log.sphFoam" 2>&1
    else
        printf 'numberOfSubdomains: 2\nmethod: simple\naxis: x\n' > "$d/system/decomposeParDict"
        mpirun --oversubscribe -np 2 "$B/applications/sphFoam" -case "$d" -engine ${MDBC_ENGINE:-cuda} -parallel > "$d/log.sphFoam" 2>&1
    fi
    echo "$run: sphFoam rc=$? in $(($(date +%s) - start)) s; $(grep -E '^Engine|Steps =|ExecutionTime' "$d/log.sphFoam" | tail -3 | tr '\n' ' ')"
    probes -case "$d" > "$d/log.probes" 2>&1 || tail -3 "$d/log.probes"
    (cd "$d" && ./validate > log.validate 2>&1)
    mkdir -p "$OUTDIR/$run"
    cp "$d"/log.* "$OUTDIR/$run/"
    cp -r "$d/postProcessing/validation" "$d/postProcessing/probes" "$OUTDIR/$run/" 2> /dev/null
done
paste <(cut -f1,3,4 "$OUTDIR/serial/validation/0/checks.tsv") <(cut -f3,4 "$OUTDIR/np2/validation/0/checks.tsv") |
    awk -F'\t' '{printf "%-60.60s | serial %-18s %-5s | np2 %-18s %s\n", $1, $2, $3, $4, $5}'
# The wall sensor's signal of both runs, written time by written time: the largest difference in p/(rho g H).
paste <(grep -v '^#' "$OUTDIR/serial/probes/0/pWall") <(grep -v '^#' "$OUTDIR/np2/probes/0/pWall") |
    awk '{n = NF / 2; d = $2 - $(n + 2); d = d < 0 ? -d : d; if (d > m) {m = d; t = $1}; k++}
         END {printf "wall sensor, %d written times: max |p_np2 - p_serial| = %.3g Pa (%.3g rho g H) at t = %s s\n", k, m, m / (1000 * 9.81 * 0.6), t}'
rm -rf "$w"
