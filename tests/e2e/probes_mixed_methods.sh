#!/usr/bin/env bash
# End to end: a probesDict whose wall sensors mix the three methods (per-sensor `method`, the rest taking
# wallPressureMethod). Each column of postProcessing/probes/0/pWall must be, to the printed digit, what the
# same sensor gives alone in a probesDict whose wallPressureMethod is that method: the per-sensor method and
# the column order are kept however the methods are mixed. The values must also be hydrostatic within 2 %:
# the seeded tank at rest (hydrostaticTank, t = 0, H = 0.5 m) has p = rho0 g (H - y), read at the face by
# extrapolated and boundaryForce, and at the sampling points 2.6 dx = 0.026 m inside the fluid by shepard
# (so the floor sensors differ by 5 %, which the bound tells apart).
# Usage: probes_mixed_methods.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work dir)
set -uo pipefail
src=$(cd "${1:?usage: probes_mixed_methods.sh SOURCE_DIR BUILD_DIR}" && pwd)
build=$(cd "${2:?usage: probes_mixed_methods.sh SOURCE_DIR BUILD_DIR}" && pwd)
sphSeed=$build/applications/sphSeed
probes=$build/utilities/probes
. "$src/tests/e2e/lib/e2eCommon.sh" # require_apps; after $work: failures, pass, fail, clean-up
require_apps "$sphSeed" "$probes"
work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_probes_mixed.XXXXXX")

c="$work/tank"
cp -a "$src/cases/hydrostaticTank" "$c"
(cd "$c" && ./Allclean > /dev/null 2>&1)
"$sphSeed" -case "$c" > "$work/seed.log" 2>&1 || { fail "sphSeed (see $work/seed.log)"; exit 1; }

# name | position | normal | method ('' = wallPressureMethod: shepard) | expected p = rho0 g (H - y) in Pa
sensors=(
    "side_default|[0, 0.1]|[1, 0]||3924"
    "floor_extrapolated|[0.5, 0]|[0, 1]|extrapolated|4905"
    "side_boundaryForce|[0, 0.1]|[1, 0]|boundaryForce|3924"
    "floor_shepard|[0.5, 0]|[0, 1]|shepard|4650"
    "side_extrapolated|[0, 0.1]|[1, 0]|extrapolated|3924"
)
# writeDict FILE DEFAULT_METHOD ENTRY...: a probesDict with these sensors, no time window.
writeDict() {
    local file=$1 method=$2 e name pos normal m
    shift 2
    {
        echo "wallPressureMethod: $method"
        echo "wallPressureProbes:"
        for e in "$@"; do
            IFS='|' read -r name pos normal m _ <<< "$e"
            echo "  - {name: $name, position: $pos, normal: $normal, radius: 0.01${m:+, method: $m}}"
        done
        echo "timeWindow: 0"
    } > "$file"
}
# values: the t = 0 row of pWall, one value a sensor.
values() { awk '!/^#/ {for (i = 2; i <= NF; ++i) print $i; exit}' "$1/postProcessing/probes/0/pWall"; }

writeDict "$c/system/probesDict" shepard "${sensors[@]}"
if ! "$probes" -case "$c" > "$work/probes-mixed.log" 2>&1; then
    fail "probes on the mixed probesDict (see $work/probes-mixed.log)"
    exit 1
fi
mapfile -t mixed < <(values "$c")
((${#mixed[@]} == ${#sensors[@]})) && pass "pWall has one column a sensor (${#mixed[@]})" ||
    fail "pWall has ${#mixed[@]} columns, expected ${#sensors[@]}"
mv "$c/postProcessing" "$work/postProcessing-mixed"

for n in "${!sensors[@]}"; do
    IFS='|' read -r name _ _ m expect <<< "${sensors[n]}"
    writeDict "$c/system/probesDict" "${m:-shepard}" "$(echo "${sensors[n]}" | awk -F'|' -v OFS='|' '{$4 = ""; print}')"
    rm -rf "$c/postProcessing"
    if ! "$probes" -case "$c" > "$work/probes-$name.log" 2>&1; then
        fail "probes with $name alone (see $work/probes-$name.log)"
        continue
    fi
    alone=$(values "$c")
    [[ "${mixed[n]:-}" == "$alone" ]] && pass "$name: column $n = the sensor alone (${alone} Pa)" ||
        fail "$name: column $n reads '${mixed[n]:-}', the sensor alone '$alone'"
    awk -v p="$alone" -v e="$expect" 'BEGIN {exit !(p > 0.98 * e && p < 1.02 * e)}' &&
        pass "$name: hydrostatic within 2 % ($alone against $expect Pa)" ||
        fail "$name: $alone Pa, hydrostatic $expect Pa (bound 2 %)"
done

((failures == 0)) && echo "all mixed-method probe checks passed" || echo "$failures check(s) failed"
((failures == 0))
