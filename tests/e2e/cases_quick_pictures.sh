#!/usr/bin/env bash
# End to end: the Allrun -quick of cases/hydrostaticTank and cases/damBreak3D (each a few seconds on 2 cores),
# on copies, then their ./validate -quick. Each Allrun must leave its snapshots (issue 4: every case's Allrun
# leaves a few pictures): postProcessing/snapshots/<time>/{pressure,speed}.png of the times of its
# system/snapshotsDict (damBreak3D -quick: t = 0 only, its 30 steps write no later time), decoding as coloured
# PNGs of the dictionary's width (tests/e2e/check_png.py). The committed snapshotsDicts must ask only for
# times the full runs write (multiples of writeInterval up to endTime), so ./Allrun never fails on them, and
# validate must copy them into postProcessing/validation/0 (t<T>_<field>.png), where the report finds them.
# Where the snapshots utility was not built (no libpng) the picture checks are skipped with a message.
# Usage: cases_quick_pictures.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work directory)
set -uo pipefail
src=$(cd "${1:?usage: cases_quick_pictures.sh SOURCE_DIR BUILD_DIR}" && pwd)
build=$(cd "${2:?usage: cases_quick_pictures.sh SOURCE_DIR BUILD_DIR}" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_cases_quick_pictures.XXXXXX")
# shellcheck source=lib/e2eCommon.sh
source "$src/tests/e2e/lib/e2eCommon.sh"
require_apps "$build/applications/sphSeed" "$build/applications/sphFoam" "$build/utilities/probes"
case_env
pictures=1
[[ -x $build/utilities/snapshots ]] || { pictures=0; echo "SKIP (pictures): $build/utilities/snapshots not built (no libpng)"; }

# times FILE: the times list of a snapshotsDict, one per line
times() { sed -nE 's/^times: *\[([^]]*)\].*/\1/p' "$1" | tr ',' '\n' | tr -d ' '; }
for c in hydrostaticTank damBreak3D; do
    cd_=$src/cases/$c
    read -r endT wi < <(awk '$1 == "endTime:" {e = $2} $1 == "writeInterval:" {w = $2} END {print e, w}' "$cd_/system/controlDict")
    bad=$(times "$cd_/system/snapshotsDict" | awk -v e="$endT" -v w="$wi" '{k = $1 / w; if ($1 > e + 1e-9 || (k - int(k + 0.5)) ^ 2 > 1e-12) print $1}')
    check "$c: the snapshotsDict times are written times of the full run (every $wi s to $endT s)${bad:+, not: $bad}" \
        test -n "$(times "$cd_/system/snapshotsDict")" -a -z "$bad"

    d=$work/$c
    cp -a "$cd_" "$d"
    (cd "$d" && ./Allclean > /dev/null && ./Allrun -quick) > "$work/$c.allrun" 2>&1
    rc=$?
    check "$c: ./Allrun -quick exits 0 (got $rc)" test "$rc" -eq 0
    ((rc == 0)) || tail -n 20 "$work/$c.allrun"
    (cd "$d" && ./validate -quick) > "$work/$c.validate" 2>&1
    check "$c: ./validate -quick passes" test $? -eq 0
    ((pictures)) || continue
    check "$c: log.snapshots written" test -s "$d/log.snapshots"
    want=$(times "$d/system/snapshotsDict" | tr '\n' ' ')
    [[ $c == damBreak3D ]] && check "damBreak3D -quick draws t = 0 only (times: $want)" test "$want" = "0 "
    width=$(awk '$1 == "width:" {print $2}' "$d/system/snapshotsDict")
    for t in $want; do
        name=$(awk -v t="$t" 'BEGIN {printf "%g", t}')
        for f in pressure speed; do
            png=$d/postProcessing/snapshots/$name/$f.png
            if out=$(python3 "$src/tests/e2e/check_png.py" "$png" "$width" 2>&1); then
                pass "$c: postProcessing/snapshots/$name/$f.png decodes: $out"
            else
                fail "$c: postProcessing/snapshots/$name/$f.png: $out"
            fi
        done
    done
    # validate copies them into postProcessing/validation/0 for the report (pressure; hydrostaticTank speed too)
    copies="t0_pressure.png"
    [[ $c == hydrostaticTank ]] && copies+=" t4_pressure.png t0_speed.png t4_speed.png"
    for f in $copies; do
        t=${f%%_*}
        check "$c: validate copied snapshots/${t#t}/${f#*_} to validation/0/$f for the report" \
            cmp -s "$d/postProcessing/validation/0/$f" "$d/postProcessing/snapshots/${t#t}/${f#*_}"
    done
done
echo "$failures failure(s)"
((failures == 0))
