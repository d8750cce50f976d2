#!/usr/bin/env bash
# End to end: validation/ensembleStudy. Two members of damBreak2D -quick on the CPU engine (about 40 s on 2
# cores): member e1 must have c0Factor 400.0004 (1 + 1e-6) and each member its 8 checks in the table. Then a
# summary file of another case (-add, the form bench/gpu_sweep.sh writes): the mean, the sample standard deviation,
# the range and the pass count of its readings must be computed from the numbers in the cells, a member without
# checks left out, the damBreak2D section kept, and a second -add must replace that case's rows, not add to them.
# A check is matched by its place (its name may hold numbers); readings without a number stay out of the mean;
# rows of other cases, of a case whose name starts with this one and of non-member variants are ignored.
# -collect: members sorted e1 < e2 < e10, stray directories ignored, a member also in an -add file counted
# once, equal readings with a standard deviation of exactly 0. Also: bad arguments exit non-zero with a message.
# Usage: ensemble_study.sh SOURCE_DIR BUILD_DIR   (ctest runs it; SPHFOAM_KEEP_E2E=1 keeps the work directory)
set -uo pipefail
src=$(cd "${1:?usage: ensemble_study.sh SOURCE_DIR BUILD_DIR}" && pwd)
build=$(cd "${2:?usage: ensemble_study.sh SOURCE_DIR BUILD_DIR}" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_ensemble_study.XXXXXX")
# shellcheck source=lib/e2eCommon.sh
source "$src/tests/e2e/lib/e2eCommon.sh"
require_apps "$build/applications/sphSeed" "$build/applications/sphFoam" "$build/utilities/surgeFront"
export SPHFOAM_BUILD_DIR=$build SPHFOAM_SKIP_DEPENDENCY_CHECK=1 OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
study=$src/validation/ensembleStudy rep=$work/rep

"$study" -quick -nobuild -engine cpu -work "$work/run" -report "$rep" damBreak2D 2 > "$work/out" 2>&1
rc=$?
cat "$work/out"
check "ensembleStudy -quick damBreak2D 2 exits 0" test "$rc" -eq 0
check "member e1 runs with c0Factor 400.0004" grep -q '^c0Factor: *400.0004 ' "$work/run/damBreak2D-e1/constant/transportProperties"
check "member e0 keeps c0Factor 400" grep -q '^c0Factor: *400 ' "$work/run/damBreak2D-e0/constant/transportProperties"
check "both members ran on the CPU engine, as -engine asked" \
    test "$(grep -l '^Engine *: cpu (requested cpu)' "$work"/run/damBreak2D-e*/log.sphFoam | wc -l)" -eq 2
rows=$(awk -F'\t' '!/^#/ && $1 == "damBreak2D"' "$rep/ensembleStudy.tsv" 2> /dev/null | wc -l)
check "the table has 2 members x 8 checks of damBreak2D (got $rows rows)" test "$rows" -eq 16
check "the report names both members, their c0Factor and engine" grep -q 'Members: e0 (c0Factor=400, engine cpu), e1 (c0Factor=400.0004, engine cpu)' "$rep/ensembleStudy.md"
check "the mass check passed for both" grep -q '^| fluid mass drift.* | 2 of 2 |$' "$rep/ensembleStudy.md"

# fakeCase: e0 and e1 read 10 and 14; e2 has no checks; fakeCaseX, otherCase and the variant fakeCase-c100 are
# not members. The second check's name differs between the members (it holds a number), and e1's reading of it
# is not a number.
{
    printf 'fakeCase-e0\t10 Pa (+1 %%)\tPASS\tP mean\nfakeCase-e0\t0.5 s\tPASS\tarrival (n = 7)\n'
    printf 'fakeCase-e1\tZ = 14 Pa (at t = 3 s)\tFAIL\tP mean\nfakeCase-e1\tno arrival in the run\tFAIL\tarrival (n = 8)\n'
    printf 'fakeCase-e2\tNO CHECKS\tSteps = 5\t\notherCase-e0\t99 Pa\tPASS\tP mean\n'
    printf 'fakeCaseX-e0\t99 Pa\tPASS\tP mean\nfakeCase-c100\t99 Pa\tPASS\tP mean\n'
} > "$work/summary.tsv"
"$study" -report "$rep" -add "$work/summary.tsv" fakeCase > "$work/out2" 2>&1
check "ensembleStudy -add exits 0" test $? -eq 0
line=$(grep '^| P mean |' "$rep/ensembleStudy.md")
echo "$line"
check "10 and 14: mean 12, standard deviation 2.83, range 10 to 14, 1 of 2 passed" \
    test "$line" = "| P mean | 10 Pa (+1 %) / Z = 14 Pa (at t = 3 s) | 12 | 2.83 | 10 to 14 | 1 of 2 |"
line=$(grep '^| arrival (n = 7) |' "$rep/ensembleStudy.md")
check "a check is matched by its place, and a reading without a number is left out of the mean (got: $line)" \
    test "$line" = "| arrival (n = 7) | 0.5 s / no arrival in the run | 0.5 (1 of 2) | 0 | 0.5 to 0.5 | 1 of 2 |"
check "the damBreak2D section is kept" grep -q '^## damBreak2D$' "$rep/ensembleStudy.md"
check "another case's rows, a case of a longer name and a variant are not read" \
    test "$(grep -c 'otherCase\|fakeCaseX\|c100\|99 Pa' "$rep/ensembleStudy.tsv")" -eq 0
check "the member without checks is left out" test "$(awk -F'\t' '$2 == "e2"' "$rep/ensembleStudy.tsv" | wc -l)" -eq 0
printf 'fakeCase-e5\t7 Pa\tPASS\tP mean\nfakeCase-e6\t9 Pa\tPASS\tP mean\n' > "$work/summary2.tsv"
"$study" -report "$rep" -add "$work/summary2.tsv" fakeCase > "$work/out3" 2>&1
check "a second -add replaces the case's rows: mean 8 of 7 and 9, 2 of 2" \
    test "$(grep '^| P mean |' "$rep/ensembleStudy.md")" = "| P mean | 7 Pa / 9 Pa | 8 | 1.41 | 7 to 9 | 2 of 2 |"

# -collect: members e2 and e10 (sorted as numbers), three identical readings (standard deviation exactly 0), a
# stray directory that is no member; and -add of a member that -collect also found is not counted twice.
for m in e2 e10 e1 e1.old extra-e3; do
    mkdir -p "$work/col/fakeCase-$m/postProcessing/validation/0"
    printf '# check\tbound\tmeasured\tresult\nP mean\tb\t4444.73 Pa (-16.6 %%)\tFAIL\n' \
        > "$work/col/fakeCase-$m/postProcessing/validation/0/checks.tsv"
done
printf 'fakeCase-e1\t1 Pa\tPASS\tP mean\n' > "$work/dup.tsv"
"$study" -report "$rep" -collect "$work/col" -add "$work/dup.tsv" fakeCase > "$work/out4" 2>&1
check "-collect with -add exits 0" test $? -eq 0
check "members e1, e2, e10 in that order, each once, identical readings give 0 (not a rounding residue)" \
    test "$(grep '^| P mean |' "$rep/ensembleStudy.md")" = \
    "| P mean | 4444.73 Pa (-16.6 %) / 4444.73 Pa (-16.6 %) / 4444.73 Pa (-16.6 %) | 4444.73 | 0 | 4444.73 to 4444.73 | 0 of 3 |"

for args in "damBreak2D 1" "-nosuch damBreak2D" "-add $work/none.tsv fakeCase" "noSuchCase 2"; do
    # shellcheck disable=SC2086
    "$study" -nobuild -report "$work/bad" $args > "$work/bad.out" 2>&1
    rc=$?
    check "ensembleStudy $args exits non-zero with an ERROR line" test "$rc" -ne 0 -a -n "$(grep ERROR "$work/bad.out")"
done
echo "$failures failure(s)"
((failures == 0))
