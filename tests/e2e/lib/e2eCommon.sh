# Shared by the tests/e2e/*.sh scripts.
# require_apps PATH...: each must be an executable of the build, or the script fails at once (exit 1).
require_apps() {
    local app
    for app in "$@"; do
        if [[ ! -x "$app" ]]; then
            echo "FAIL: $app not found; build the project first (cmake --build ${build:-BUILD_DIR})" >&2
            exit 1
        fi
    done
}
# The check counters (pass, fail, check) and the clean-up every script shares. The work directory $work (the script's temporary
# directory, set before or after sourcing this) is removed at exit unless a check failed or SPHFOAM_KEEP_E2E=1,
# so that a failure can be inspected. A script that defines e2e_before_cleanup (e.g. to unmount a tmpfs in
# $work) has it run first.
failures=0
cleanup() {
    [[ -n ${work:-} ]] || return 0
    if declare -F e2e_before_cleanup > /dev/null; then e2e_before_cleanup; fi
    if [[ "${SPHFOAM_KEEP_E2E:-0}" == 1 || $failures -ne 0 ]]; then
        echo "work directory kept: $work"
    else
        rm -rf "$work"
    fi
}
trap cleanup EXIT
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# check "description" command...: runs the command; PASS when it succeeds, else FAIL (counted).
check() { local what=$1; shift; if "$@"; then pass "$what"; else fail "$what"; fi; }
# case_env: the environment a case's Allrun and validate need in a test (uses $src and $build): the build's
# applications and utilities on PATH, 2 OpenMP threads unless set, passive waiting, the tree's reference data.
case_env() {
    export PATH=$build/applications:$build/utilities:$PATH OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
    export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE} SPHFOAM_VALIDATION_DATA=$src/validation/data
}
