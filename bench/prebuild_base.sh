#!/usr/bin/env bash
# Builds sphBenchmark of a baseline commit here (Release, sm_90 + PTX) and packs it into build-base-carry/, so
# that one device call can time this tree against that commit on the same card (bench/gpu_run.sh, stage
# cellsplit; the run tool's carry: ["build-gpu-carry", "build-base-carry"]).
# Usage: bash bench/prebuild_base.sh <commit> [jobs]
set -euo pipefail
cd "$(dirname "$0")/.."
commit=${1:?usage: prebuild_base.sh <commit> [jobs]}
jobs=${2:-$(nproc)}
root=$PWD
w=$(mktemp -d)
git worktree add --detach "$w" "$commit" > /dev/null
trap 'git -C "$root" worktree remove --force "$w"' EXIT
cmake -S "$w" -B "$w/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > /dev/null
cmake --build "$w/build" -j"$jobs" --target sph sphBenchmark
C=build-base-carry
rm -rf $C && mkdir -p $C/applications $C/libsph $C/prebuilt-lib
cp "$w/build/applications/sphBenchmark" $C/applications/
cp "$w/build/libsph/libsph.so" $C/libsph/
# the GPU machine has yaml-cpp 0.8 where this one links 0.7, and its CUDA runtime may sit elsewhere
for lib in libyaml-cpp.so libcudart.so; do
    path=$(ldd "$w/build/libsph/libsph.so" "$w/build/applications/sphBenchmark" | awk -v l="$lib" 'index($1, l) == 1 && $3 ~ /^\// {print $3; exit}')
    [[ -n $path ]] && cp -L "$path" $C/prebuilt-lib/
done
echo "base $(git rev-parse --short "$commit")" > $C/BASE
echo "prebuild_base: $C ($(du -sh $C | cut -f1)) of $(cat $C/BASE)"
