#!/usr/bin/env bash
# Prints the utility targets that the configured build directory $1 has (utilities/CMakeLists.txt declares
# them with sphfoam_app; snapshots exists only where libpng was found, e.g. not on the GPU machine).
# Usage: bash bench/utilityTargets.sh BUILD_DIR
set -u
have=$(cmake --build "$1" --target help 2> /dev/null)
for t in $(sed -nE 's/^ *sphfoam_app\(([A-Za-z0-9_]+) .*/\1/p' "$(dirname "$0")/../utilities/CMakeLists.txt"); do
    grep -qE "(^|[ .])$t( |$)" <<< "$have" && printf '%s ' "$t"
done
echo
