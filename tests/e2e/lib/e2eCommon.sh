# Sourced by the tests/e2e/*.sh scripts after they set $work (their temporary directory): the check counters and
# the clean-up every script shares. The work directory is removed at exit unless a check failed or
# SPHFOAM_KEEP_E2E=1, so that a failure can be inspected.
failures=0
cleanup() {
    if [[ "${SPHFOAM_KEEP_E2E:-0}" == 1 || $failures -ne 0 ]]; then
        echo "work directory kept: $work"
    else
        rm -rf "$work"
    fi
}
trap cleanup EXIT
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
