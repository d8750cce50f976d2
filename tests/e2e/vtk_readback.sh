#!/usr/bin/env bash
# Legacy VTK read-back: writes a known particle set with tests/tools/writeVtkSample (built by the normal
# build) in binary and ascii, and reads it back with VTK's own reader (python3-vtk9) to check the files are
# valid for ParaView. Usage: vtk_readback.sh SOURCE_DIR BUILD_DIR. Exit 77 (skip) without python3-vtk9.
set -euo pipefail
src=${1:?usage: vtk_readback.sh SOURCE_DIR BUILD_DIR}
build=${2:?usage: vtk_readback.sh SOURCE_DIR BUILD_DIR}

tool="$build/tests/writeVtkSample"
if [[ ! -x "$tool" ]]; then
    echo "FAIL: $tool not found; build the project first (cmake --build $build)" >&2
    exit 1
fi
if [[ ! -x /usr/bin/python3 ]]; then
    echo "SKIP: python3-vtk9 not installed"
    exit 77
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/sphfoam_vtk_readback.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$tool" "$work"
set +e
/usr/bin/python3 "$src/tests/e2e/read_vtk.py" "$work"
rc=$?
set -e
exit $rc
