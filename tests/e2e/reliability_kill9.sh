#!/usr/bin/env bash
# End to end: kill -9 loop (docs/RELIABILITY.md). sphFoam is killed with SIGKILL at a random moment (0-1 s
# after the run wrote its first new time directory) five times in a row, each run restarting from the latest
# time (startFrom latestTime), with a short writeInterval so that kills often land during a write. After every kill: each time directory with a
# state file must be readable (the probes utility reads them all), the VTK series index must be valid JSON, and
# no temporary may sit under a final name. At the end a normal run must continue from the latest time.
# About 15 s on two idle cores.
# Usage: reliability_kill9.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work dir)
set -uo pipefail
src=${1:?usage: reliability_kill9.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: reliability_kill9.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
build=$(cd "$build" && pwd)
sphSeed=$build/applications/sphSeed
sphFoam=$build/applications/sphFoam
probes=$build/utilities/probes
. "$src/tests/e2e/lib/e2eCommon.sh" # require_apps; after $work: failures, pass, fail, clean-up
require_apps "$sphSeed" "$sphFoam" "$probes"

work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_kill9.XXXXXX")

latest_time() {
    (cd "$1" && for d in *; do [[ -f "$d/particles" && "$d" =~ ^[0-9.e+-]+$ ]] && echo "$d"; done) | sort -g | tail -1
}

c="$work/case"
cp -a "$src/cases/damBreakObstacle" "$c"
rm -rf "$c"/[0-9]* "$c/VTK" "$c/postProcessing"
sed -i -e 's/^writeInterval:.*/writeInterval: 0.002/' -e 's/^startFrom:.*/startFrom: latestTime/' "$c/system/controlDict"
if ! "$sphSeed" -case "$c" > "$work/seed.log" 2>&1; then
    fail "sphSeed"
    cat "$work/seed.log"
    exit 1
fi

RANDOM=20261212 # reproducible kill times
for i in 1 2 3 4 5; do
    "$sphFoam" -case "$c" -engine cpu > "$work/foam_$i.log" 2>&1 &
    pid=$!
    # Wait for this run's first new time directory (so every run makes progress, however loaded the machine),
    # then kill at a random moment within the next second: often in the middle of the next write.
    before=$(latest_time "$c")
    for _ in $(seq 1 600); do
        [[ "$(latest_time "$c")" != "$before" ]] && break
        kill -0 "$pid" 2> /dev/null || break
        sleep 0.1
    done
    delay=$(awk -v r=$RANDOM 'BEGIN { printf "%.2f", r / 32767 }')
    sleep "$delay"
    kill -9 "$pid" 2> /dev/null
    wait "$pid" 2> /dev/null
    t=$(latest_time "$c")
    if "$probes" -case "$c" > "$work/probes_$i.log" 2>&1; then
        pass "kill $i, $delay s after a new time: every time directory readable (latest $t)"
    else
        fail "kill $i, $delay s after a new time: a time directory is unreadable"
        cat "$work/probes_$i.log"
    fi
    series=$(ls "$c"/VTK/*.vtk.series 2> /dev/null | head -1)
    if [[ -z "$series" ]] || python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$series" 2> /dev/null; then
        pass "kill $i: VTK series index valid"
    else
        fail "kill $i: $series is not valid JSON"
    fi
    # a temporary ("<name>.tmp.<pid>") may be left behind, but never a final name that is not complete: the
    # probes check above read every "particles"; here only that no final name is a temporary's leftover.
    bad=$(find "$c" -name 'particles' -size 0 | head -1)
    if [[ -z "$bad" ]]; then pass "kill $i: no empty state file"; else fail "kill $i: empty state file $bad"; fi
done

t=$(latest_time "$c")
if [[ -n "$t" && "$t" != 0 ]]; then pass "progress over the killed runs: latest time $t"; else fail "no progress (latest '$t')"; fi
echo "maxSteps: 5" >> "$c/system/controlDict"
if "$sphFoam" -case "$c" -engine cpu > "$work/final.log" 2>&1 && grep -q "^Start *: .*/$t/particles" "$work/final.log"; then
    pass "a normal run continues from $t"
else
    fail "the run after the kills did not continue from $t"
    tail -20 "$work/final.log"
fi
leftovers=$(find "$c" -name '*.tmp.*' | wc -l)
echo "note: $leftovers temporary file(s) left by the kills (ignored by every reader)"

if [[ $failures -ne 0 ]]; then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all kill -9 checks passed"
