#!/usr/bin/env bash
# End to end: SIGTERM and SIGINT to a running sphFoam (docs/RELIABILITY.md). For each signal, on a temporary
# seeded copy of damBreakObstacle: start sphFoam in the background, send the signal after about 1.5 s, and
# check that sphFoam finishes its current chunk, writes the current time, logs the signal and exits 0; that
# every written time directory is readable (the probes utility reads them all); and that startFrom latestTime
# continues from the time written on the signal.
# Usage: reliability_signals.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work dir)
set -uo pipefail
src=${1:?usage: reliability_signals.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: reliability_signals.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
build=$(cd "$build" && pwd)
sphSeed=$build/applications/sphSeed
sphFoam=$build/applications/sphFoam
probes=$build/utilities/probes
[[ -x "$probes" ]] || probes=$build/applications/probes
. "$src/tests/e2e/lib/e2eCommon.sh" # require_apps; after $work: failures, pass, fail, clean-up
require_apps "$sphSeed" "$sphFoam" "$probes"

work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_signals.XXXXXX")

# The latest time directory holding a state file (numeric sort of the names).
latest_time() {
    (cd "$1" && for d in *; do [[ -f "$d/particles" && "$d" =~ ^[0-9.e+-]+$ ]] && echo "$d"; done) | sort -g | tail -1
}

base="$work/base"
cp -a "$src/cases/damBreakObstacle" "$base"
(cd "$base" && ./Allclean > /dev/null 2>&1)
rm -rf "$base"/[0-9]* "$base/VTK" "$base/postProcessing"
# A long run (endTime 4 s would take minutes on the CPU) that the signal interrupts; writeInterval large so
# the signal arrives between write times.
sed -i -e 's/^writeInterval:.*/writeInterval: 1.0/' "$base/system/controlDict"
if ! "$sphSeed" -case "$base" > "$work/seed.log" 2>&1; then
    fail "sphSeed on $base"
    cat "$work/seed.log"
    exit 1
fi

for sig in TERM INT; do
    c="$work/case_$sig"
    cp -a "$base" "$c"
    log="$work/foam_$sig.log"
    "$sphFoam" -case "$c" -engine cpu > "$log" 2>&1 &
    pid=$!
    # wait until the time loop runs (the VTK series of t = 0 is written just before it; the log is buffered),
    # then a little more
    for _ in $(seq 1 600); do
        [[ -s "$c/VTK/case_$sig.vtk.series" ]] && break
        kill -0 "$pid" 2> /dev/null || break
        sleep 0.05
    done
    sleep 1.5
    t0=$(date +%s.%N)
    kill -s "$sig" "$pid"
    wait "$pid"
    rc=$?
    t1=$(date +%s.%N)
    reaction=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
    if [[ $rc -eq 0 ]]; then pass "SIG$sig: exit code 0 (stopped $reaction s after the signal)"; else fail "SIG$sig: exit code $rc"; cat "$log"; continue; fi
    if grep -q "SIG$sig received: wrote time" "$log"; then pass "SIG$sig: logged"; else fail "SIG$sig: not in the log"; cat "$log"; fi
    if grep -q "^End" "$log"; then pass "SIG$sig: log ends with End"; else fail "SIG$sig: no End in the log"; fi
    if grep -q "FATAL" "$log"; then fail "SIG$sig: FATAL ERROR in the log"; fi
    t=$(latest_time "$c")
    if [[ -n "$t" && "$t" != 0 ]]; then pass "SIG$sig: wrote time $t"; else fail "SIG$sig: no time directory besides 0 (latest '$t')"; cat "$log"; continue; fi
    if grep -q "wrote time $t " "$log"; then pass "SIG$sig: the time written on the signal is the latest ($t)"; else fail "SIG$sig: latest time $t is not the one logged"; grep received "$log"; fi
    step=$(sed -n 's/.*received: wrote time [^ ]* (step \([0-9]*\)).*/\1/p' "$log" | tail -1)
    vtk="case_${sig}_${step}.vtk"
    if [[ -n "$step" && -s "$c/VTK/$vtk" ]] && grep -q "\"$vtk\"" "$c/VTK/case_$sig.vtk.series"; then
        pass "SIG$sig: VTK/$vtk written and in the series"
    else
        fail "SIG$sig: no VTK file VTK/$vtk in the series (step '$step')"
        ls "$c/VTK"
    fi
    if "$probes" -case "$c" > "$work/probes_$sig.log" 2>&1; then
        pass "SIG$sig: probes reads every time directory"
    else
        fail "SIG$sig: probes failed"
        cat "$work/probes_$sig.log"
    fi
    # continue from the time written on the signal, a few steps
    sed -i -e 's/^startFrom:.*/startFrom: latestTime/' "$c/system/controlDict"
    echo "maxSteps: 5" >> "$c/system/controlDict"
    if "$sphFoam" -case "$c" -engine cpu > "$work/restart_$sig.log" 2>&1 && grep -q "^Start *: .*/$t/particles" "$work/restart_$sig.log"; then
        pass "SIG$sig: startFrom latestTime continues from $t"
    else
        fail "SIG$sig: restart from $t"
        cat "$work/restart_$sig.log"
    fi
done

if [[ $failures -ne 0 ]]; then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all signal checks passed"
