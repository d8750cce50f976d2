#!/usr/bin/env bash
# End to end: cases/damBreak2D/validate on fabricated results, so that its PASS/FAIL logic is tested without a run.
#  - the Martin & Moyce data themselves, the front 2 % behind, the height 0.01 below and the mass 1e-5 low
#    (negative errors inside every bound): every check PASSes. Before commit 10efd7f a negative error failed by
#    an awk syntax error (-$x with x < 0 gave --x): the GPU resolution study reported H = 0.500 (-0.000) FAIL;
#  - the front 10 % ahead, the height 0.08 above: those checks FAIL, the others still PASS.
# The files are written in the layouts of surgeFront, probes and sphFoam that validate reads.
# Usage: validate_damBreak2D_logic.sh SOURCE_DIR BUILD_DIR   (ctest runs it; the build directory is not needed)
set -uo pipefail
src=${1:?usage: validate_damBreak2D_logic.sh SOURCE_DIR BUILD_DIR}
src=$(cd "$src" && pwd)
export SPHFOAM_VALIDATION_DATA=$src/validation/data
work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_validate_db2d.XXXXXX")
# shellcheck source=lib/e2eCommon.sh
source "$src/tests/e2e/lib/e2eCommon.sh"
data=$SPHFOAM_VALIDATION_DATA

# fabricate DIR FRONT_FACTOR HEIGHT_OFFSET MASS_FACTOR
fabricate() {
    local d=$1 zf=$2 hoff=$3 mf=$4
    cp -r "$src/cases/damBreak2D" "$d"
    mkdir -p "$d/postProcessing/surgeFront/0" "$d/postProcessing/probes/0"
    local a=0.05715 g=9.81 dx=0.001143 n=2500 rho0=1000
    # surgeFront.dat: time, x_front, Z, T from the tabulated Martin & Moyce front (T = t sqrt(2g/a)), Z scaled.
    {
        echo "#           time         x_front               Z               T"
        awk -F, -v a=$a -v g=$g -v dx=$dx -v f="$zf" '$1 == "Ocellaris_Table2" {
            T = $2; Z = $3 * f; t = T / sqrt(2 * g / a); z = Z - 0.5 * dx / a
            printf "%.8g %.8g %.8g %.8g\n", t, z * a, z, T }' "$data/martin_moyce_1952_n2_2_surge_front.csv"
    } > "$d/postProcessing/surgeFront/0/surgeFront.dat"
    # probes height: the tabulated H(tau) (tau = t sqrt(g/a), H = h / 2a), offset; gauge 0 at x = 0.1 a.
    {
        echo "# height (m above the floor y = 0 m): fabricated"
        echo "# Probe 0 (0.005715 0 0)"
        echo "#           Time               0"
        awk -F, -v a=$a -v g=$g -v o="$hoff" '!/^#/ && $1 != "tau_dimless" {
            printf "%.8g %.8g\n", $1 / sqrt(g / a), ($2 + o) * 2 * a }' "$data/martin_moyce_1952_n2_2_residual_height.csv"
    } > "$d/postProcessing/probes/0/height"
    local m0
    m0=$(awk -v n=$n -v r=$rho0 -v dx=$dx 'BEGIN {printf "%.10g", n * r * dx * dx}')
    {
        echo "Particles  : $n fluid, 1068 boundary, $((n + 1068)) total"
        echo "mass = $m0  E = 1 J"
        echo "mass = $(awk -v m="$m0" -v f="$mf" 'BEGIN {printf "%.10g", m * f}')  E = 1 J"
    } > "$d/log.sphFoam"
    sed -i -E "s/^dx: [0-9.e-]+/dx: $dx/" "$d/system/seedDict"
}
result() { awk -F'\t' -v p="$2" '!/^#/ && $1 ~ p {print $4; exit}' "$1/postProcessing/validation/0/checks.tsv"; }
expect() { # expect DIR PATTERN RESULT
    local got
    got=$(result "$1" "$2")
    [[ "$got" == "$3" ]] && pass "$(basename "$1"): '$2' $3" || fail "$(basename "$1"): '$2' is '$got', expected $3"
}

fabricate "$work/inside" 0.98 -0.01 0.99999
(cd "$work/inside" && ./validate > validate.log 2>&1)
rc=$?
((rc == 0)) && pass "inside: validate exit 0" || fail "inside: validate exit $rc ($(tail -3 "$work/inside/validate.log"))"
for T in 1 2 3; do expect "$work/inside" "^front Z at T = $T " PASS; done
for tau in 1 2 3; do expect "$work/inside" "^residual height H at tau = $tau " PASS; done
expect "$work/inside" "^fluid mass drift" PASS

fabricate "$work/outside" 1.10 0.08 1
(cd "$work/outside" && ./validate > validate.log 2>&1)
rc=$?
((rc == 1)) && pass "outside: validate exit 1" || fail "outside: validate exit $rc, expected 1"
for T in 1 2 3; do expect "$work/outside" "^front Z at T = $T " FAIL; done
for tau in 1 2 3; do expect "$work/outside" "^residual height H at tau = $tau " FAIL; done
expect "$work/outside" "^fluid mass drift" PASS

echo "validate_damBreak2D_logic: $failures failure(s)"
((failures == 0))
