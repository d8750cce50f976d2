#!/usr/bin/env bash
# A/B of the scaling benchmark against an earlier commit on the same card, in one call on the GPU machine:
# builds sphBenchmark from a source archive of the baseline (git archive, carried with the tree: the GPU
# machine's .git may be stale) beside this tree's build-gpu, then runs both alternately at the issue-3 target
# sizes. Usage: bash bench/gpu_ab.sh base.tgz [rounds]   (after bench/gpu_run.sh build)
set -u -o pipefail
OUTDIR=${OUT:-$PWD/gpu-out}
mkdir -p "$OUTDIR"
base=${1:?usage: bench/gpu_ab.sh base.tgz [rounds]}
rounds=${2:-2}
src=$(mktemp -d)
if [[ " ${AB_VARIANTS:-base} " == *" base "* ]]; then # the baseline is built only when it runs
  tar xzf "$base" -C "$src" || exit 1
  cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > "$OUTDIR/ab-configure.log" 2>&1 || { tail -20 "$OUTDIR/ab-configure.log"; exit 1; }
  cmake --build "$src/build" -j16 --target sphBenchmark > "$OUTDIR/ab-build.log" 2>&1 || { grep error "$OUTDIR/ab-build.log" | head; exit 1; }
fi
for ((k = 0; k < rounds; ++k)); do
  # "new8": this tree with the 64-register cap (SPHFOAM_FORCE_MINBLOCKS=8); "list", "list8": with the force
  # kernel's neighbour list (SPHFOAM_NEIGHBOUR_LIST=1, bench/NOTES.md v14). AB_VARIANTS narrows the set.
  for b in ${AB_VARIANTS:-base new new8 list list8}; do
    exe=build-gpu/applications/sphBenchmark mb=1 nl=0
    [[ $b == base ]] && exe=$src/build/applications/sphBenchmark
    [[ $b == *8 ]] && mb=8
    [[ $b == list* ]] && nl=1
    echo "2D $b: $(SPHFOAM_NEIGHBOUR_LIST=$nl SPHFOAM_FORCE_MINBLOCKS=$mb $exe -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D $b: $(SPHFOAM_NEIGHBOUR_LIST=$nl SPHFOAM_FORCE_MINBLOCKS=$mb $exe -mode scaling -dim 3 -dx 0.004,0.003 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done
done 2>&1 | tee "$OUTDIR/ab.log"
