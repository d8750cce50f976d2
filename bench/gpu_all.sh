#!/usr/bin/env bash
# One call on the GPU machine that does, in order of importance and inside one deadline, what a session needs
# verified there: build (sm_90 + PTX), the GPU tests, compute-sanitizer over the GPU tests, then the GPU
# validation runs (damBreakWallPressure and hydrostaticTank, the damBreak2D resolution study, damBreak3D) and optionally benchmark
# stages. Everything under $OUT is packed into $OUT/all.tgz at the end, also when the deadline cuts it short.
# Usage: bash bench/gpu_all.sh [seconds] [extra gpu_run.sh stages...]   (default 560 s, no extra stages)
#        KEEP2D=1: the 2D validation runs keep their VTK states (by default -light drops them).
#        FIRST_STAGES="build tests" (default "build tests sanitize"): the gpu_run.sh stages run first ("none": none).
#        CASES2D="" / CASES3D="" / RESOLUTIONS="": skip that group of validation runs.
#        ENSEMBLES="damBreak3D:4 damBreakWallPressure:4" (default none): round-off ensembles after the validation
#        runs (validation/ensembleStudy; each damBreak3D member about 2 min on an H200).
# Then here: tar xzf all.tgz; validation/Allvalidate -collect <dir>/validation; validation/resolutionStudy -collect <dir>/resolution;
#        for each ensemble, validation/ensembleStudy -collect <dir>/ensemble <case> (before Allvalidate -collect, so
#        that the report's ensemble column shows it)
set -u -o pipefail
OUTDIR=${OUT:-$PWD/gpu-out}
mkdir -p "$OUTDIR"
limit=${1:-560}
shift || true
EXTRA="$*"
pack() { (cd "$OUTDIR" && { tar czf all.tgz --exclude all.tgz . 2> /dev/null; find . -mindepth 1 ! -name all.tgz -delete; }); }
trap pack EXIT
start=$(date +%s)
left() { echo $((limit - ($(date +%s) - start))); }
log() { echo "=== $* ($(date +%T), $(left) s left)"; }
# gpu_run.sh packs its own logs into gpu-logs.tgz; keep them under $OUT/gpurun.
mkdir -p "$OUTDIR/gpurun"
OUT="$OUTDIR/gpurun" timeout "$(left)" bash bench/gpu_run.sh ${FIRST_STAGES-build tests sanitize}
[[ -f build-gpu/PREBUILT ]] && log "utilities: carried ($(ls build-gpu/utilities 2> /dev/null | tr '\n' ' '))" || log build utilities
BUILD_TIMEOUT=$(left) source bench/carriedBuildEnv.sh "$OUTDIR/build-utilities.log"
run_stage() { # name, command...
    local name=$1; shift
    local t=$(left)
    ((t > 20)) || { echo "skipped $name: deadline"; return; }
    log "$name"
    timeout "$((t - 10))" "$@" > "$OUTDIR/$name.log" 2>&1
    echo "$name rc=$?"; tail -15 "$OUTDIR/$name.log"
}
# CASES2D / CASES3D choose the validation runs (default: the cases as committed and the resolution study).
# A name <case>-mdbc runs a copy of cases/<case> with boundaryForce type mdbc in place of dynamic (made here,
# on the machine's copy of the tree), to compare the two wall models at the GPU resolutions.
# A name <case>-dx<DX> runs a copy of cases/<case> at the spacing DX (its ./setResolution DX), e.g.
# damBreakWallPressure-dx0.0025 for H/dx = 240.
for c in ${CASES2D-damBreakWallPressure hydrostaticTank} ${CASES3D-damBreak3D}; do
    [[ $c =~ ^(.+)-dx([0-9.]+)$ && ! -d cases/$c ]] || continue
    cp -a "cases/${BASH_REMATCH[1]}" "cases/$c"
    (cd "cases/$c" && ./setResolution "${BASH_REMATCH[2]}" > /dev/null) || echo "WARNING: $c: setResolution failed"
done
for c in ${CASES2D-damBreakWallPressure hydrostaticTank} ${CASES3D-damBreak3D}; do
    [[ $c == *-mdbc && ! -d cases/$c ]] || continue
    cp -a "cases/${c%-mdbc}" "cases/$c"
    sed -i -E 's/^  type: dynamic( .*)?$/  type: mdbc                     # mDBC (English et al. 2022): variant made by bench\/gpu_all.sh/' "cases/$c/system/sphSchemes"
    grep -q "type: mdbc" "cases/$c/system/sphSchemes" || echo "WARNING: $c: no boundaryForce type dynamic to replace"
    # Beside each wall sensor, the same sensor read by the extrapolated method (meant for mDBC walls,
    # cases/damBreakWallPressure/README.md), appended after the case's own sensors (which validate reads):
    # damBreak3D's P1-P8 are one-line mappings; damBreakWallPressure's one sensor is written out.
    pd=cases/$c/system/probesDict
    extra=$(awk '/^  - \{name: / {l = $0; sub(/ *#.*$/, "", l); sub(/name: [^,]*/, "&_extrapolated", l)
        sub(/\} *$/, ", method: extrapolated}", l); print l}' "$pd")
    [[ ${c%-mdbc} == damBreakWallPressure* ]] &&
        extra="  - {name: buchner_0.2H_extrapolated, position: [3.22, 0.12], normal: [-1, 0], radius: 0.01, method: extrapolated}"
    if [[ -n "$extra" ]]; then
        awk -v extra="$extra" '/^timeWindow:/ {print extra} {print}' "$pd" > "$pd.new" && mv "$pd.new" "$pd"
    fi
    if grep -q "^wallPressureProbes:" "$pd" && ! grep -q "_extrapolated, .*method: extrapolated" "$pd"; then
        echo "WARNING: $c: no extrapolated copies of the wall sensors were added to $pd"
    fi
done
# A name <case>-compensated (<case>-float) runs a copy of cases/<case> whose Allrun exports
# SPHFOAM_COMPENSATED_POSITIONS=1 (0), which overrides the case's gpu.positions: the float positions with (without)
# their low parts, bench/NOTES.md v16, beside the case as committed on the same card.
for c in ${CASES2D-damBreakWallPressure hydrostaticTank} ${CASES3D-damBreak3D}; do
    [[ $c =~ ^(.+)-(compensated|float)$ && ! -d cases/$c ]] || continue
    flag=1
    [[ ${BASH_REMATCH[2]} == float ]] && flag=0
    cp -a "cases/${BASH_REMATCH[1]}" "cases/$c"
    sed -i "0,/^set -uo pipefail\$/s//set -uo pipefail\nexport SPHFOAM_COMPENSATED_POSITIONS=$flag # variant made by bench\/gpu_all.sh/" "cases/$c/Allrun"
    grep -q "^export SPHFOAM_COMPENSATED_POSITIONS=$flag" "cases/$c/Allrun" || echo "WARNING: $c: no 'set -uo pipefail' line in Allrun"
done
# KEEP2D=1: the 2D validation runs keep their VTK states (Allvalidate without -light), e.g. to see which
# particles of hydrostaticTank move (bench/NOTES.md, "Outcome of v16"); they come back in all.tgz.
light2d=-light
[[ ${KEEP2D:-0} == 1 ]] && light2d=
# shellcheck disable=SC2086
[[ ${CASES2D-damBreakWallPressure hydrostaticTank} ]] && run_stage validation2d validation/Allvalidate -nobuild $light2d -engine cuda -work "$OUTDIR/validation" -report "$OUTDIR/validation" ${CASES2D-damBreakWallPressure hydrostaticTank}
[[ ${RESOLUTIONS-25 50 100} ]] && run_stage resolution validation/resolutionStudy -nobuild -light -engine cuda -work "$OUTDIR/resolution" -report "$OUTDIR/resolution" ${RESOLUTIONS-25 50 100}
# shellcheck disable=SC2086
[[ ${CASES3D-damBreak3D} ]] && run_stage damBreak3D validation/Allvalidate -nobuild -light -engine cuda -work "$OUTDIR/validation3d" -report "$OUTDIR/validation3d" ${CASES3D-damBreak3D}
for e in ${ENSEMBLES:-}; do
    run_stage "ensemble-${e%%:*}" validation/ensembleStudy -nobuild -light -engine cuda -work "$OUTDIR/ensemble" \
        -report "$OUTDIR/ensemble" "${e%%:*}" "${e#*:}"
done
for s in $EXTRA; do
    run_stage "bench-$s" bash -c "OUT=$OUTDIR/bench-$s bash bench/gpu_run.sh $s"
done
log done
