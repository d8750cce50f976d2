#!/usr/bin/env bash
# End to end: the validate scripts of cases/damBreakWallPressure and cases/damBreak3D on fabricated results,
# so their extraction of the checked quantities and their PASS/FAIL logic are tested without a long run.
#  - the reference signal itself (Buchner 2002; MARIN heights and pressures) as the "simulation": every check
#    must PASS (exit 0);
#  - the same signal delayed, scaled, with lost mass or cut short: the matching checks must FAIL (exit 1);
#  - with -quick, the loose bounds and the reduced 3D check list.
# Also: the committed seedDicts are the output of setResolution at the acceptance spacings.
# The probes files are written in the layout of the probes utility, the logs with the lines validate reads.
# Usage: validate_scripts_logic.sh SOURCE_DIR BUILD_DIR   (ctest runs it; the build directory is not needed;
#        SPHFOAM_KEEP_E2E=1 keeps the work directory)
set -uo pipefail
src=${1:?usage: validate_scripts_logic.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
export SPHFOAM_VALIDATION_DATA=$src/validation/data
work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_validate_logic.XXXXXX")
failures=0
cleanup() { if [[ "${SPHFOAM_KEEP_E2E:-0}" == 1 || $failures -ne 0 ]]; then echo "work directory kept: $work"; else rm -rf "$work"; fi; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# result CASE_DIR CHECK_PATTERN: the result column of the row whose check matches.
result() { awk -F'\t' -v p="$2" '!/^#/ && $1 ~ p {print $4; exit}' "$1/postProcessing/validation/0/checks.tsv"; }
expect() { # expect CASE_DIR EXIT_CODE WANTED_EXIT PATTERN=RESULT...
    local dir=$1 rc=$2 want=$3
    shift 3
    ((rc == want)) || fail "$(basename "$dir"): validate exit code $rc, expected $want"
    local kv
    for kv; do
        local got
        got=$(result "$dir" "${kv%%=*}")
        [[ "$got" == "${kv##*=}" ]] || fail "$(basename "$dir"): check '${kv%%=*}' is '$got', expected ${kv##*=}"
    done
}

# --- the committed seedDicts are what setResolution writes for the acceptance spacings (the one dx key).
for c in damBreakWallPressure:0.005 damBreak3D:0.01; do
    d=$work/dict_${c%%:*}
    cp -r "$src/cases/${c%%:*}" "$d"
    "$d/setResolution" "${c##*:}" > /dev/null
    cmp -s "$src/cases/${c%%:*}/system/seedDict" "$d/system/seedDict" ||
        fail "cases/${c%%:*}/system/seedDict is not what ./setResolution ${c##*:} writes"
done

# --- damBreakWallPressure: pWall from the jax-sph digitisation of Buchner, t = t* sqrt(H/g), p = p* rho g H.
wall() { # wall NAME TSHIFT PSCALE MASS [VALIDATE OPTIONS]
    local d=$work/$1
    cp -r "$src/cases/damBreakWallPressure" "$d"
    "$d/setResolution" 0.02 > /dev/null # the spacing of the fabricated log's 1800 fluid particles
    mkdir -p "$d/postProcessing/probes/0"
    {
        echo "# pWall (Pa): fabricated from Buchner 2002 (jax-sph digitisation)"
        echo "# Probe 0 (3.22 0.12 0)"
        echo "#           Time               0"
        awk -F, -v s="$2" -v k="$3" '!/^#/ && $1 == "jax-sph" {print ($2 + s) * sqrt(0.6 / 9.81), $3 * k * 1000 * 9.81 * 0.6}' \
            "$SPHFOAM_VALIDATION_DATA/buchner_2002_2d_dambreak_wall_pressure.csv" | sort -g
    } > "$d/postProcessing/probes/0/pWall"
    printf 'Particles  : 1800 fluid, 1542 boundary, 3342 total\nmass = 720  E = 1 J\nmass = %s  E = 1 J\n' "$4" \
        > "$d/log.sphFoam"
    "$d/validate" "${@:5}" > "$d/validate.out" 2>&1
}
wall same 0 1 720
expect "$work/same" $? 0 "^plateau=PASS" "^first peak=PASS" "^impact time=PASS" "^fluid mass=PASS"
wall late 0.3 1 720
expect "$work/late" $? 1 "^plateau=PASS" "^first peak=PASS" "^impact time=FAIL" "^fluid mass=PASS"
wall strong 0 1.3 720
expect "$work/strong" $? 1 "^plateau=FAIL" "^first peak=FAIL" "^fluid mass=PASS"
wall leaky 0 1 719
expect "$work/leaky" $? 1 "^plateau=PASS" "^fluid mass=FAIL"
# -quick: impact within 0.15, first peak within 50 %, plateau within 60 %.
wall strongQuick 0.12 1.3 720 -quick
expect "$work/strongQuick" $? 0 "^plateau=PASS" "^first peak=PASS" "^impact time=PASS"
wall doubleQuick 0.3 2 720 -quick
expect "$work/doubleQuick" $? 1 "^plateau=FAIL" "^first peak=FAIL" "^impact time=FAIL"

# --- damBreak3D: height from the MARIN gauges (reordered to H1-H4), pWall from the MARIN pressures.
spheric() { # spheric NAME TSHIFT HSCALE TMAX [VALIDATE OPTIONS]
    local d=$work/$1
    cp -r "$src/cases/damBreak3D" "$d"
    rm -rf "$d/postProcessing" "$d"/log.* # results of a run in the source tree's case must not leak in
    "$d/setResolution" 0.04 > /dev/null # the spacing of the fabricated log's 10850 fluid particles
    mkdir -p "$d/postProcessing/probes/0"
    {
        for i in 0 1 2 3; do echo "# Probe $i (0 0 0.5)"; done
        echo "#           Time               0               1               2               3"
        awk -F, -v s="$2" -v k="$3" -v T="$4" '!/^#/ && $1 != "t_s" && $1 + s <= T {print $1 + s, $4, $3, $2, $5 * k}' \
            "$SPHFOAM_VALIDATION_DATA/spheric_test2_marin_water_heights_0to2p1s.csv"
    } > "$d/postProcessing/probes/0/height"
    {
        for i in 0 1 2 3 4 5 6 7; do echo "# Probe $i (0.8245 0.1 0.471)"; done
        echo "#           Time               0               1               2               3               4               5               6               7"
        awk -F, '!/^#/ && $1 != "t_s" {print $1, $2, $3, $4, $5, $6, $7, $8, $9}' \
            "$SPHFOAM_VALIDATION_DATA/spheric_test2_marin_pressure_impact_window.csv"
    } > "$d/postProcessing/probes/0/pWall"
    printf 'Particles  : 10850 fluid, 33142 boundary, 43992 total\nmass = 694.4  E = 1 J\n' > "$d/log.sphFoam"
    if [[ -n ${RUNTIME:-} ]]; then # the fabricated records as run-time samples; dry gauges at the written times
        mkdir -p "$d/postProcessing/runTimeProbes/0"
        cp "$d/postProcessing/probes/0/"* "$d/postProcessing/runTimeProbes/0/"
        awk '/^#/ {print; next} {print $1, 0, 0, 0, 0}' "$d/postProcessing/runTimeProbes/0/height" > "$d/postProcessing/probes/0/height"
    fi
    "$d/validate" "${@:5}" > "$d/validate.out" 2>&1
}
spheric same3d 0 1 2.2
expect "$work/same3d" $? 0 "^arrival time H1=PASS" "^arrival time H2=PASS" "^arrival time H3=PASS" \
    "^P1 mean=PASS" "^P4 mean=PASS" "^reservoir=PASS" "^fluid mass=PASS"
# Run-time samples (postProcessing/runTimeProbes) are read in place of the written times' readings.
RUNTIME=1 spheric runtime3d 0 1 2.2
expect "$work/runtime3d" $? 0 "^arrival time H1=PASS" "^reservoir=PASS" "^P1 mean=PASS"
grep -q "probes from run-time samples" "$work/runtime3d/validate.out" || fail "runtime3d: validate did not say it read the run-time samples"
# A restart (startFrom latestTime) adds runTimeProbes/<its start time>/: the directories are joined in time
# order, the first one's rows up to the second one's start. Split runtime3d's samples at 0.5 s, shifting the
# rows of the first part that come after it (they must be dropped), and check that the verdicts stay.
d=$work/runtime3d
for f in height pWall; do
    mkdir -p "$d/postProcessing/runTimeProbes/0.5"
    awk '/^#/ || $1 + 0 >= 0.5' "$d/postProcessing/runTimeProbes/0/$f" > "$d/postProcessing/runTimeProbes/0.5/$f"
    awk '/^#/ {print; next} $1 + 0 < 0.5 {print; next} {$2 = 99; $3 = 99; $4 = 99; $5 = 99; print}' \
        "$d/postProcessing/runTimeProbes/0/$f" > "$d/tmp.$f" && mv "$d/tmp.$f" "$d/postProcessing/runTimeProbes/0/$f"
done
"$d/validate" > "$d/validate.out" 2>&1
expect "$d" $? 0 "^arrival time H1=PASS" "^reservoir=PASS" "^P1 mean=PASS" "^P4 mean=PASS"
spheric late3d 0.05 1 2.2
expect "$work/late3d" $? 1 "^arrival time H1=FAIL" "^arrival time H3=FAIL" "^P1 mean=PASS"
spheric low3d 0 0.85 2.2
expect "$work/low3d" $? 1 "^arrival time H2=PASS" "^reservoir=FAIL"
spheric short3d 0 1 0.7
expect "$work/short3d" $? 1 "^arrival time H1=FAIL" "^reservoir=FAIL" "^arrival time H3=PASS"
# -quick (a 30-step smoke test): only the reservoir over the run's span and the mass.
spheric short3dQuick 0 1 0.05 -quick
expect "$work/short3dQuick" $? 0 "^reservoir=PASS" "^fluid mass=PASS" "^arrival time H3="
spheric low3dQuick 0 0.85 0.05 -quick
expect "$work/low3dQuick" $? 1 "^reservoir=FAIL"

if ((failures)); then
    echo "$failures failures"
    for f in "$work"/*/validate.out; do echo "== $f"; cat "$f"; done
    exit 1
fi
echo "PASS: validate scripts of damBreakWallPressure and damBreak3D"
