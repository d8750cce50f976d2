#!/usr/bin/env bash
# End to end: the snapshots utility on a tiny damBreak2D (8 particles across the column, 10 ms of flow, written
# every 5 ms): sphSeed, sphFoam, then snapshots. Checks the PNG files exist where OpenFOAM users expect them
# (postProcessing/snapshots/<time>/<field>.png), decode (signature, IHDR, chunk CRCs, zlib stream, row filters:
# tests/e2e/check_png.py, python3's standard library only), are coloured, that the log names each picture, and
# that a time that was not written, a misspelt key and an unknown -field fail with a clear message.
# Usage: snapshots_png.sh SOURCE_DIR BUILD_DIR   (ctest runs it; exit 77 = skipped where snapshots was not built,
# i.e. without libpng; SPHFOAM_KEEP_E2E=1 keeps the work directory)
set -uo pipefail
src=${1:?usage: snapshots_png.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: snapshots_png.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
build=$(cd "$build" && pwd)
snapshots=$build/utilities/snapshots
if [[ ! -x "$snapshots" ]]; then
    echo "SKIP: $snapshots not built (libpng not found at configure time)"
    exit 77
fi
for app in "$build/applications/sphSeed" "$build/applications/sphFoam"; do
    if [[ ! -x "$app" ]]; then
        echo "FAIL: $app not found; build the project first (cmake --build $build)" >&2
        exit 1
    fi
done

work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_snapshots.XXXXXX")
. "$src/tests/e2e/lib/e2eCommon.sh" # failures, pass, fail, clean-up of $work
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}

c="$work/damBreak2D"
cp -a "$src/cases/damBreak2D" "$c"
(cd "$c" && ./Allclean > /dev/null && ./setResolution 8 > /dev/null) || { fail "setResolution 8"; exit 1; }
sed -i -E 's/^endTime:( *)[^ #]+/endTime:\10.01/; s/^writeInterval:( *)[^ #]+/writeInterval:\10.005/' \
    "$c/system/controlDict"
cat > "$c/system/snapshotsDict" << 'EOF'
times: [0, 0.01]           # s
fields: [pressure, speed]  # pressure (Pa) | speed (m/s) | density (kg/m^3)
width: 400                 # px
EOF
if ! "$build/applications/sphSeed" -case "$c" > "$work/seed.log" 2>&1 ||
    ! "$build/applications/sphFoam" -case "$c" -engine cpu > "$work/foam.log" 2>&1; then
    fail "could not run the tiny case"
    tail -n 20 "$work/seed.log" "$work/foam.log"
    exit 1
fi

if "$snapshots" -case "$c" > "$work/snap.log" 2>&1; then pass "snapshots exit code 0"; else
    fail "snapshots failed"
    cat "$work/snap.log"
fi
for t in 0 0.01; do
    for f in pressure speed; do
        png="$c/postProcessing/snapshots/$t/$f.png"
        if [[ -s "$png" ]]; then pass "$t/$f.png written"; else fail "$t/$f.png missing"; continue; fi
        if grep -qF "snapshots/$t/$f.png (400 x " "$work/snap.log"; then pass "log line for $t/$f.png"; else
            fail "no log line for $t/$f.png"
        fi
        if command -v file > /dev/null 2>&1; then
            if file "$png" | grep -q "PNG image data, 400 x"; then pass "file(1): $(file -b "$png")"; else
                fail "file(1) does not see a 400 px wide PNG: $(file -b "$png")"
            fi
        fi
        if command -v python3 > /dev/null 2>&1; then
            if out=$(python3 "$src/tests/e2e/check_png.py" "$png" 400 2>&1); then pass "decodes: $out"; else
                fail "$t/$f.png: $out"
            fi
        fi
    done
done
if find "$c/postProcessing" -name '*.tmp.*' | grep -q .; then fail "temporary files left"; else
    pass "no temporary files left"
fi

# expect_error NAME PATTERN ARGS...: snapshots ARGS must fail with PATTERN on stderr.
expect_error() {
    local name=$1 pattern=$2
    shift 2
    if "$snapshots" -case "$c" "$@" > "$work/err.out" 2> "$work/err.err"; then
        fail "$name: exit code 0"
    elif grep -qF -- "$pattern" "$work/err.err" && grep -qF "FATAL ERROR" "$work/err.err"; then
        pass "$name: $(head -n 1 "$work/err.err")"
    else
        fail "$name: stderr lacks '$pattern':"
        cat "$work/err.err"
    fi
}
expect_error "a time not written" "-time 0.5: 0.5 s was not written" -time 0.5
expect_error "an unknown -field" "unknown field 'vorticity'" -field vorticity
echo "widht: 300" >> "$c/system/snapshotsDict"
expect_error "a misspelt key" "snapshotsDict:4: widht: unknown key, did you mean 'width'?"

echo "$failures failure(s)"
((failures == 0))
