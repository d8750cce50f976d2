#!/usr/bin/env bash
# One call on the GPU machine: configure and build for sm_90 (+PTX), check the machine code, run the GPU tests,
# compute-sanitizer, and the benchmarks. Usage: bash bench/gpu_run.sh [stages...]
# stages: build tests sanitize seed scale2d scale3d big   (default: all). Logs go to $OUT (or ./gpu-out).
set -u -o pipefail
OUTDIR=${OUT:-$PWD/gpu-out}
mkdir -p "$OUTDIR"
STAGES=${*:-build tests sanitize seed scale2d scale3d big}
B=build-gpu
has() { [[ " $STAGES " == *" $1 "* ]]; }
log() { echo "=== $* ($(date +%T))"; }

nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.max.sm --format=csv | tee "$OUTDIR/gpu.txt"
if has build; then
  log build
  cmake -S . -B $B -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > "$OUTDIR/configure.log" 2>&1 || { tail -30 "$OUTDIR/configure.log"; exit 1; }
  cmake --build $B -j16 > "$OUTDIR/build.log" 2>&1 || { grep -E "error" "$OUTDIR/build.log" | head -30; exit 1; }
  echo "sm_90 check:"; cuobjdump --list-elf $B/libsph/libsph.so | head -3; cuobjdump --list-ptx $B/libsph/libsph.so | head -2
fi
if has tests; then
  log tests
  (cd $B && ctest -L gpu --output-on-failure 2>&1 | tee "$OUTDIR/ctest-gpu.log" | grep -E "agreement|Passed|Failed|Skipped|tests passed|Expected|Which is|actual" | head -40)
fi
if has sanitize; then
  log sanitize
  for tool in memcheck racecheck; do
    compute-sanitizer --tool $tool --error-exitcode 9 $B/tests/sphGpuTests --gtest_filter='CudaNeighbours.MatchBruteForce2D:CudaEngine.AgreesWithCpuIn3D' > "$OUTDIR/sanitizer-$tool.log" 2>&1
    echo "$tool rc=$? : $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUTDIR/sanitizer-$tool.log" | tail -1)"
  done
fi
if has seed; then
  log seed
  $B/applications/sphBenchmark -mode seed 2>&1 | tee "$OUTDIR/bench-seed.log"
fi
if has scale2d; then
  log scale2d
  $B/applications/sphBenchmark -mode scaling -dim 2 -seconds 1.0 2>&1 | tee "$OUTDIR/bench-2d.log"
fi
if has scale3d; then
  log scale3d
  $B/applications/sphBenchmark -mode scaling -dim 3 -seconds 1.0 2>&1 | tee "$OUTDIR/bench-3d.log"
fi
if has big; then
  log big
  $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.0011 -seconds 2 2>&1 | tee "$OUTDIR/bench-big.log"
fi
log done
