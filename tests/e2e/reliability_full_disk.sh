#!/usr/bin/env bash
# End to end: a full disk (docs/RELIABILITY.md). The case lives on a tiny tmpfs (needs root and mount; skipped
# with exit code 77 otherwise) that holds 0/ and about two more time directories. sphFoam must stop with exit
# code 1 and one FATAL ERROR naming the file that could not be written and the reason, leave no temporary
# behind, and every time directory written before must stay readable (checked on a copy: probes and a restart).
# Usage: reliability_full_disk.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work dir)
set -uo pipefail
src=${1:?usage: reliability_full_disk.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: reliability_full_disk.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
build=$(cd "$build" && pwd)
sphSeed=$build/applications/sphSeed
sphFoam=$build/applications/sphFoam
probes=$build/utilities/probes
. "$src/tests/e2e/lib/e2eCommon.sh" # require_apps; after $work: failures, pass, fail, clean-up
require_apps "$sphSeed" "$sphFoam" "$probes"

work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_full_disk.XXXXXX")
disk="$work/disk"
mkdir -p "$disk"
if [[ $(id -u) -ne 0 ]] || ! mount -t tmpfs -o size=2600k tmpfs "$disk" 2> /dev/null; then
    echo "SKIP: mounting a tmpfs needs root and mount permission"
    rm -rf "$work"
    work=
    exit 77
fi
e2e_before_cleanup() { umount "$disk" 2> /dev/null; }

c="$disk/case"
cp -a "$src/cases/damBreakObstacle" "$c"
rm -rf "$c"/[0-9]* "$c/VTK" "$c/postProcessing"
sed -i -e 's/^writeInterval:.*/writeInterval: 0.002/' "$c/system/controlDict"
echo "maxSteps: 200" >> "$c/system/controlDict"
if ! "$sphSeed" -case "$c" > "$work/seed.log" 2>&1; then
    fail "sphSeed on the tmpfs"
    cat "$work/seed.log"
    exit 1
fi
"$sphFoam" -case "$c" -engine cpu > "$work/foam.out" 2> "$work/foam.err"
rc=$?
if [[ $rc -eq 1 ]]; then pass "exit code 1 on a full disk"; else fail "exit code $rc (expected 1)"; tail -5 "$work/foam.out"; fi
if [[ $(grep -c "FATAL ERROR" "$work/foam.err") -eq 1 ]]; then pass "one FATAL ERROR"; else fail "FATAL ERROR count"; fi
if grep -q "No space left on device" "$work/foam.err"; then pass "reason given: $(tr '\n' ' ' < "$work/foam.err" | sed 's/  */ /g')"; else fail "no reason on stderr"; cat "$work/foam.err"; fi
left=$(find "$c" -name '*.tmp.*' | wc -l)
if [[ $left -eq 0 ]]; then pass "no temporary left behind"; else fail "$left temporaries left"; find "$c" -name '*.tmp.*'; fi

copy="$work/copy"
cp -a "$c" "$copy"
umount "$disk"
n=$(cd "$copy" && for d in *; do [[ -f "$d/particles" && "$d" =~ ^[0-9.e+-]+$ ]] && echo "$d"; done | wc -l)
if [[ $n -ge 2 ]]; then pass "$n time directories written before the disk filled"; else fail "only $n time directories"; fi
if "$probes" -case "$copy" > "$work/probes.log" 2>&1; then pass "every time directory readable"; else fail "probes"; cat "$work/probes.log"; fi
sed -i -e 's/^startFrom:.*/startFrom: latestTime/' -e 's/^maxSteps:.*/maxSteps: 3/' "$copy/system/controlDict"
if "$sphFoam" -case "$copy" -engine cpu > "$work/restart.log" 2>&1; then pass "restart from the latest time written"; else fail "restart"; tail -5 "$work/restart.log"; fi

if [[ $failures -ne 0 ]]; then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all full-disk checks passed"
