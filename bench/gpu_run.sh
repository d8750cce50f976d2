#!/usr/bin/env bash
# One call on the GPU machine: configure and build for sm_90 (+PTX), check the machine code, run the GPU tests,
# compute-sanitizer, and the benchmarks. Usage: bash bench/gpu_run.sh [stages...]
# stages: build tests sanitize seed scale2d scale3d tune profile forceab big   (default: build tests sanitize seed scale2d scale3d big). Logs go to $OUT (or ./gpu-out).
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
  cmake --build $B -j16 --target sph sphFoam sphSeed sphBenchmark sphGpuTests > "$OUTDIR/build.log" 2>&1 || { grep -E "error" "$OUTDIR/build.log" | head -30; exit 1; }
  echo "sm_90 check:"; cuobjdump --list-elf $B/libsph/libsph.so | head -3; cuobjdump --list-ptx $B/libsph/libsph.so | head -2
fi
if has tests; then
  log tests
  (cd $B && ctest -L gpu --output-on-failure 2>&1 | tee "$OUTDIR/ctest-gpu.log" | grep -E "agreement|Passed|Failed|Skipped|tests passed|Expected|Which is|actual" | head -40)
fi
if has sanitize; then
  log sanitize
  for tool in memcheck racecheck initcheck; do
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
if has tune; then
  log tune
  for tpp in ${TPPS:-1 8}; do for r in 1 2; do
    echo "2D TPP=$tpp R=$r: $(SPHFOAM_TPP=$tpp SPHFOAM_CELLS_PER_REACH=$r $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.000625 -seconds 0.5 | grep -E '^ +[0-9]')"
    echo "3D TPP=$tpp R=$r: $(SPHFOAM_TPP=$tpp SPHFOAM_CELLS_PER_REACH=$r $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004 -seconds 0.5 | grep -E '^ +[0-9]')"
  done; done 2>&1 | tee "$OUTDIR/tune.log"
fi
if has profile; then
  log profile
  M="--metrics gpu__time_duration.sum,dram__throughput.avg.pct_of_peak_sustained_elapsed,sm__throughput.avg.pct_of_peak_sustained_elapsed,l1tex__throughput.avg.pct_of_peak_sustained_elapsed,dram__bytes.sum"
  ncu $M --launch-skip 300 --launch-count 14 $B/applications/sphBenchmark -mode seed 2>&1 | grep -E "^  [a-zA-Z_]|k[A-Z][a-zA-Z]+|gpu__time|dram__|sm__|l1tex" | sed 's/(DeviceView<.*//' > "$OUTDIR/ncu-seed.txt"
  ncu $M --kernel-name regex:'kForce|kDrift|kCorrect' --launch-skip 30 --launch-count 6 $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.000625 -seconds 0.1 2>&1 | grep -E "k[A-Z][a-zA-Z]+|gpu__time|dram__|sm__|l1tex" | sed 's/(DeviceView<.*//' > "$OUTDIR/ncu-2d.txt"
  ncu $M --kernel-name regex:'kForce|kDrift|kCorrect' --launch-skip 30 --launch-count 6 $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004 -seconds 0.1 2>&1 | grep -E "k[A-Z][a-zA-Z]+|gpu__time|dram__|sm__|l1tex" | sed 's/(DeviceView<.*//' > "$OUTDIR/ncu-3d.txt"
  cat "$OUTDIR"/ncu-*.txt | cut -c1-150
fi
if has forceab; then
  log forceab
  # The one-thread force kernel: register cap (blocks of 128 per SM) x cells per reach, with density diffusion.
  for r in 2 3; do for mb in 1 10 12; do
    echo "2D R=$r MINB=$mb: $(SPHFOAM_CELLS_PER_REACH=$r SPHFOAM_FORCE_MINBLOCKS=$mb $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D R=$r MINB=$mb: $(SPHFOAM_CELLS_PER_REACH=$r SPHFOAM_FORCE_MINBLOCKS=$mb $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done; done 2>&1 | tee "$OUTDIR/forceab.log"
fi
if has big; then
  log big
  $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.0011 -seconds 2 2>&1 | tee "$OUTDIR/bench-big.log"
fi
log done
# The device tool returns only a few files: pack every log into one archive.
(cd "$OUTDIR" && tar czf gpu-logs.tgz --exclude gpu-logs.tgz . 2>/dev/null && find . -type f ! -name gpu-logs.tgz -delete)
