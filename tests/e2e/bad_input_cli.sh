#!/usr/bin/env bash
# End to end: bad input through the built sphSeed and sphFoam, on temporary copies of damBreakObstacle.
# Each bad input must give a non-zero exit code and a clear message on stderr ("--> sphFoam FATAL ERROR",
# then "file:line: key: what is wrong" for dictionary errors), and a failing run must leave the 0/ and time
# directories it found (and everything else in the case) untouched.
# Covered: a misspelt key, a missing dictionary, invalid YAML, engine cuda without a GPU (skipped where a
# CUDA device is usable), a bad -engine value, an unknown option, an unseeded case, -case /nonexistent.
# Usage: bad_input_cli.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work directory)
set -uo pipefail
src=${1:?usage: bad_input_cli.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: bad_input_cli.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
build=$(cd "$build" && pwd)
sphSeed=$build/applications/sphSeed
sphFoam=$build/applications/sphFoam
. "$src/tests/e2e/lib/e2eCommon.sh" # require_apps; after $work: failures, pass, fail, clean-up
require_apps "$sphSeed" "$sphFoam"

work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_bad_input.XXXXXX")

# Every file and directory of a case with its checksum: equal before and after means untouched.
snapshot() { (cd "$1" && find . -printf '%y %p %s %T@\n' | sort && find . -type f -print0 | sort -z | xargs -0 md5sum); }

# A seeded case with a time directory besides 0/: sphSeed, then sphFoam for 5 steps (maxSteps), which writes
# the time it reached. maxSteps also keeps any run that wrongly succeeds below a second.
base="$work/base"
cp -a "$src/cases/damBreakObstacle" "$base"
(cd "$base" && ./Allclean > /dev/null)
echo "maxSteps: 5" >> "$base/system/controlDict"
if ! "$sphSeed" -case "$base" > "$work/seed.log" 2>&1 || ! "$sphFoam" -case "$base" -engine cpu > "$work/foam.log" 2>&1; then
    fail "could not prepare the seeded case"
    cat "$work/seed.log" "$work/foam.log"
    exit 1
fi
timeDirs=$(cd "$base" && find . -mindepth 1 -maxdepth 1 -type d -regex '\./[0-9.e+-]+' | sort | tr '\n' ' ')
echo "prepared $base with time directories: $timeDirs"

n=0
# expect_failure NAME CASE_DIR APP ARGS... : runs APP ARGS, expects exit code != 0, "FATAL ERROR" on stderr and
# CASE_DIR (when not "-") unchanged. The patterns of EXPECT (an array, fixed strings) must all be on stderr.
expect_failure() {
    local name=$1 dir=$2
    shift 2
    local out="$work/$((++n)).out" err="$work/$n.err" before="" after="" ok=1
    [[ "$dir" == - ]] || before=$(snapshot "$dir")
    "$@" > "$out" 2> "$err"
    local rc=$?
    if ((rc == 0)); then
        fail "$name: exit code 0, expected a failure"
        ok=0
    fi
    for pattern in "FATAL ERROR" "${EXPECT[@]}"; do
        if ! grep -qF -- "$pattern" "$err"; then
            fail "$name: stderr lacks '$pattern'"
            ok=0
        fi
    done
    if [[ "$dir" != - ]]; then
        after=$(snapshot "$dir")
        if [[ "$before" != "$after" ]]; then
            fail "$name: the case changed:"
            diff <(echo "$before") <(echo "$after") | head -n 10
            ok=0
        fi
    fi
    if ((ok)); then
        pass "$name (exit code $rc): $(grep -v '^ *$' "$err" | sed -n 2p | sed 's/^ *//')"
    else
        echo "--- stdout:"; cat "$out"; echo "--- stderr:"; cat "$err"
    fi
}
copy() { rm -rf "${work:?}/${1:?}" && cp -a "$base" "$work/$1" && echo "$work/$1"; }

# 1. A misspelt key: file:line: key, and the suggestion. Both applications read controlDict.
c=$(copy misspelt)
sed -i -E 's/^endTime:/endTim:/' "$c/system/controlDict"
line=$(grep -n '^endTim:' "$c/system/controlDict" | cut -d: -f1)
EXPECT=("system/controlDict:$line: endTim" "did you mean 'endTime'?")
expect_failure "sphFoam, misspelt key endTim" "$c" "$sphFoam" -case "$c"
expect_failure "sphSeed, misspelt key endTim" "$c" "$sphSeed" -case "$c"

# 2. A missing dictionary.
c=$(copy missing)
rm "$c/system/sphSchemes"
EXPECT=("system/sphSchemes: cannot open dictionary")
expect_failure "sphFoam, missing system/sphSchemes" "$c" "$sphFoam" -case "$c"
rm "$c/system/seedDict"
EXPECT=("system/seedDict: cannot open dictionary")
expect_failure "sphSeed, missing system/seedDict" "$c" "$sphSeed" -case "$c"

# 3. Invalid YAML: an unclosed list.
c=$(copy yaml)
sed -i -E 's/^rho0: *1000/rho0: [1000/' "$c/constant/transportProperties"
EXPECT=("constant/transportProperties:" "invalid YAML")
expect_failure "sphFoam, invalid YAML in transportProperties" "$c" "$sphFoam" -case "$c"
expect_failure "sphSeed, invalid YAML in transportProperties" "$c" "$sphSeed" -case "$c"

# 4. Engine cuda where no CUDA device is usable (from the command line and from controlDict).
if command -v nvidia-smi > /dev/null 2>&1 && nvidia-smi -L > /dev/null 2>&1; then
    echo "SKIP: engine cuda without a GPU (nvidia-smi works: a GPU is present)"
else
    c=$(copy cuda)
    if "$sphFoam" -case "$c" -engine cuda > "$work/cuda.out" 2> "$work/cuda.err" &&
        grep -qE '^Engine +: cuda' "$work/cuda.out"; then
        echo "SKIP: engine cuda without a GPU (a CUDA device is usable although nvidia-smi is not)"
    else
        rm -rf "$c" && c=$(copy cuda)
        EXPECT=("engine cuda requested but")
        expect_failure "sphFoam -engine cuda without a GPU" "$c" "$sphFoam" -case "$c" -engine cuda
        sed -i -E 's/^engine:( *)auto/engine:\1cuda/' "$c/system/controlDict"
        expect_failure "sphFoam, engine cuda in controlDict without a GPU" "$c" "$sphFoam" -case "$c"
    fi
fi

# 5. Command line: a bad -engine value, an unknown option, a missing value.
c=$(copy cli)
EXPECT=("-engine must be auto, cpu or cuda, not 'gpu'")
expect_failure "sphFoam -engine gpu" "$c" "$sphFoam" -case "$c" -engine gpu
EXPECT=("unknown option '-endTime'")
expect_failure "sphFoam -endTime 1 (unknown option)" "$c" "$sphFoam" -case "$c" -endTime 1
EXPECT=("option -case needs a value")
expect_failure "sphFoam -case (no value)" - "$sphFoam" -case

# 6. A case that was never seeded.
c="$work/unseeded"
cp -a "$src/cases/damBreakObstacle" "$c" && (cd "$c" && ./Allclean > /dev/null)
EXPECT=("run sphSeed first")
expect_failure "sphFoam on an unseeded case" "$c" "$sphFoam" -case "$c"

# 7. A case directory that does not exist.
EXPECT=("case directory /nonexistent/sphFoamCase does not exist")
expect_failure "sphFoam -case /nonexistent/sphFoamCase" - "$sphFoam" -case /nonexistent/sphFoamCase
EXPECT=("/nonexistent/sphFoamCase/system/seedDict: cannot open dictionary")
expect_failure "sphSeed -case /nonexistent/sphFoamCase" - "$sphSeed" -case /nonexistent/sphFoamCase
if [[ -e /nonexistent ]]; then fail "/nonexistent was created"; fi

echo "bad_input_cli: $failures failure(s)"
((failures == 0))
