#!/usr/bin/env bash
# One call on the GPU machine: configure and build for sm_90 (+PTX), check the machine code, run the GPU tests,
# compute-sanitizer, and the benchmarks. Usage: bash bench/gpu_run.sh [stages...]
# stages: build tests ab sanitize racecheck mpi regcap seed targets walk3d cellsplit mdbcdiag fused skin split diag scale2d scale3d tune profile forceab cells variants big   (default: build tests sanitize seed scale2d scale3d big). Logs go to $OUT (or ./gpu-out).
set -u -o pipefail
OUTDIR=${OUT:-$PWD/gpu-out}
mkdir -p "$OUTDIR"
STAGES=${*:-build tests sanitize seed scale2d scale3d big}
B=build-gpu
has() { [[ " $STAGES " == *" $1 "* ]]; }
log() { echo "=== $* ($(date +%T))"; }

nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.max.sm --format=csv | tee "$OUTDIR/gpu.txt"
# A build tree made on the CPU machine and carried here (bench/prebuild_gpu.sh; run's carry: ["build-gpu-carry"])
# replaces the build when it was built from these very sources: its ctest files get this tree's paths, the tests
# and sphBenchmark read the tree through SPHFOAM_SOURCE_DIR, and its copies of yaml-cpp 0.7 and the CUDA runtime
# come first on LD_LIBRARY_PATH. Otherwise (no carried tree, or other sources) the build stage builds as before.
prebuilt=0
if [[ -f build-gpu-carry/PREBUILT ]]; then
  want=$(awk '$1 == "hash" {print $2}' build-gpu-carry/PREBUILT)
  have=$(bash bench/sourceHash.sh)
  if [[ $want == "$have" ]]; then
    root=$(awk '$1 == "root" {print $2}' build-gpu-carry/PREBUILT)
    rm -rf $B && mv build-gpu-carry $B
    find $B \( -name 'CTestTestfile.cmake' -o -name '*_tests.cmake' -o -name '*_include.cmake' \) -print0 |
      xargs -0 sed -i "s|$root|$PWD|g"
    echo "prebuilt: the carried build tree ($(sed -n 3p $B/PREBUILT)), sources $have"
  else
    echo "prebuilt: the carried build tree is of other sources ($want, this tree $have): building here"
  fi
fi
# Also in a later gpu_run.sh of the same call, after the carried tree has become $B.
if [[ -f $B/PREBUILT ]]; then
  export SPHFOAM_SOURCE_DIR=$PWD LD_LIBRARY_PATH=$PWD/$B/prebuilt-lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  prebuilt=1
fi
if has build && ((prebuilt)); then
  log "build (carried)"
  ldd $B/applications/sphFoam $B/tests/sphGpuTests $B/tests/mpi/sphMpiTests | grep "not found" && echo "WARNING: a library is missing"
  echo "sm_90 check:"; cuobjdump --list-elf $B/libsph/libsph.so | head -3; cuobjdump --list-ptx $B/libsph/libsph.so | head -2
elif has build; then
  log build
  cmake -S . -B $B -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > "$OUTDIR/configure.log" 2>&1 || { tail -30 "$OUTDIR/configure.log"; exit 1; }
  cmake --build $B -j16 --target sph sphFoam sphSeed sphBenchmark sphGpuTests > "$OUTDIR/build.log" 2>&1 || { grep -E "error" "$OUTDIR/build.log" | head -30; exit 1; }
  if has mpi; then cmake --build $B -j16 --target sphMpiTests >> "$OUTDIR/build.log" 2>&1 || { grep -E "error" "$OUTDIR/build.log" | head -30; }; fi
  echo "sm_90 check:"; cuobjdump --list-elf $B/libsph/libsph.so | head -3; cuobjdump --list-ptx $B/libsph/libsph.so | head -2
  # registers and spills of the one-thread force kernels (the scheme variants, capped and not)
  cuobjdump --dump-resource-usage $B/libsph/libsph.so 2>/dev/null | grep -A1 "kForceThread" | grep -oE "Function [^ ]+|REG:[0-9]+|STACK:[0-9]+|LOCAL:[0-9]+" | paste - - - - | c++filt | sed -E 's/sph::cuda::|sph::|Function //g' | head -24
fi
if has tests; then
  log tests
  (cd $B && ctest -L gpu --output-on-failure 2>&1 | tee "$OUTDIR/ctest-gpu.log" | grep -E "agreement|Passed|Failed|Skipped|tests passed|Expected|Which is|actual" | head -40)
fi
if has ab; then
  log ab
  # This tree against a baseline source archive on the same card (bench/gpu_ab.sh; AB_BASE, default base.tgz,
  # made here with git archive and carried uncommitted).
  if [[ -f ${AB_BASE:-base.tgz} ]]; then bash bench/gpu_ab.sh "${AB_BASE:-base.tgz}" "${AB_ROUNDS:-2}"; else echo "ab: no ${AB_BASE:-base.tgz}"; fi
fi
if has sanitize; then
  log sanitize
  # Two runs per tool (the engine tests, then the restart tests), so that one failing process does not hide
  # the other's result; a failing run shows the end of its log.
  # SANITIZE_TOOLS and SANITIZE_PARTS narrow it for a short call (default: every tool on both parts).
  for tool in ${SANITIZE_TOOLS:-memcheck racecheck initcheck}; do
    for part in ${SANITIZE_PARTS:-engine restart}; do
      filter='CudaNeighbours.MatchBruteForce2D:CudaEngine.AgreesWithCpuIn3D:CudaEngine.AgreesWithCpuMdbcHydrostaticTank'
      [[ $part == restart ]] && filter='CudaRestart.*:CudaCapture.*'
      compute-sanitizer --tool $tool --error-exitcode 9 --print-limit 20 $B/tests/sphGpuTests --gtest_filter="$filter" > "$OUTDIR/sanitizer-$tool-$part.log" 2>&1
      rc=$?
      echo "$tool $part rc=$rc : $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUTDIR/sanitizer-$tool-$part.log" | tail -1)"
      ((rc == 0)) || grep -vE "^=========     (Host Frame|at |by thread)" "$OUTDIR/sanitizer-$tool-$part.log" | tail -12
    done
  done
fi
if has racecheck; then
  log racecheck
  # The force kernel's lane groups (TPP lanes per particle, a shared-memory queue of hits) under racecheck,
  # one lane count at a time (SPHFOAM_TPP; 1 = one thread per particle; RACECHECK_TPP="" none), on the seed
  # case; then the restart test that died under racecheck in session 5, with its exit status (128 + signal
  # when killed).
  for tpp in ${RACECHECK_TPP-32 16 8 4 1}; do
    SPHFOAM_TPP=$tpp timeout 200 compute-sanitizer --tool racecheck --racecheck-report all --error-exitcode 9 --print-limit 20 $B/tests/sphGpuTests --gtest_filter='CudaEngine.AgreesWithCpuOnDamBreakObstacle250Steps' > "$OUTDIR/racecheck-tpp$tpp.log" 2>&1
    rc=$?
    echo "racecheck TPP=$tpp rc=$rc : $(grep -E 'RACECHECK SUMMARY' "$OUTDIR/racecheck-tpp$tpp.log" | tail -1) $(grep -cE 'OK \]' "$OUTDIR/racecheck-tpp$tpp.log") ok"
    ((rc == 0)) || grep -vE "^=========     (Host Frame|at |by thread)" "$OUTDIR/racecheck-tpp$tpp.log" | tail -8
  done
  # RACECHECK_RESTART_STEPS (default 40; 300 as committed took > 128 GiB of host memory at 32 lanes) and
  # RACECHECK_RESTART_TPP (default 32: the lane groups, the kernel racecheck has work to do on)
  SPHFOAM_TEST_RESTART_STEPS=${RACECHECK_RESTART_STEPS:-40} SPHFOAM_TPP=${RACECHECK_RESTART_TPP:-32} timeout ${RACECHECK_RESTART_S:-300} compute-sanitizer --tool racecheck --error-exitcode 9 $B/tests/sphGpuTests --gtest_filter='CudaRestart.PredictorCorrectorAgreesWithinFloatRoundOff' > "$OUTDIR/racecheck-restart.log" 2>&1
  rc=$?
  echo "racecheck restart (${RACECHECK_RESTART_STEPS:-40} steps, TPP ${RACECHECK_RESTART_TPP:-32}) rc=$rc: $(grep -E 'RACECHECK SUMMARY' "$OUTDIR/racecheck-restart.log" | tail -1); free memory after: $(free -g | awk '/Mem/{print $7}') GiB"
  grep -vE "^=========     (Host Frame|at |by thread)" "$OUTDIR/racecheck-restart.log" | tail -8
  dmesg 2>/dev/null | grep -iE "killed process|out of memory" | tail -3
fi
if has mpi; then
  log mpi
  # The CUDA engine per rank (issue 6): the decomposed runs on 2 ranks sharing this GPU against the serial
  # CUDA engine, then the cost of decomposing on one GPU: damBreak3D (dx = 0.01 m) for 0.02 s, serial and
  # -parallel on 1 and 2 ranks (steps/s from the logs).
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=4
  # run as a later stage (bench/gpu_all.sh extra stages), the build stage above did not build the MPI tests
  [[ -x $B/tests/mpi/sphMpiTests ]] || cmake --build $B -j16 --target sphMpiTests >> "$OUTDIR/build.log" 2>&1 || grep -E "error" "$OUTDIR/build.log" | head -20
  timeout 300 mpirun --oversubscribe -np 2 $B/tests/mpi/sphMpiTests --gtest_filter='ParallelCuda.*' 2>&1 | tee "$OUTDIR/mpi-cuda-tests.log" | grep -E "CUDA ranks|OK|FAILED|PASSED|SKIPPED|Failure|Expected|Which is|actual" | head -30
  # MPI_TIMING=0: the tests only
  if [[ ${MPI_TIMING:-1} != 0 ]]; then
  w=$(mktemp -d); cp -a cases/damBreak3D "$w/serial"
  sed -i 's/^endTime:.*/endTime: 0.02/' "$w/serial/system/controlDict"
  $B/applications/sphSeed -case "$w/serial" > "$w/serial/log.sphSeed" 2>&1 || tail -5 "$w/serial/log.sphSeed"
  # np<N>: migration every 20 steps (the case default); np<N>m200: every 200 (the halo is chosen from the
  # current extents, so the interval changes only the balance and the halo's width, not the result)
  timeout 120 $B/applications/sphFoam -case "$w/serial" -engine cuda > "$OUTDIR/mpi-serial.log" 2>&1; echo "serial rc=$?"
  runs="serial"
  for np in 1 2; do
    for mi in 20 200; do
      r=np$np; ((mi == 20)) || r=np${np}m$mi
      cp -a "$w/serial" "$w/$r"; rm -rf "$w/$r/log.sphFoam"
      printf 'numberOfSubdomains: %s\nmethod: simple\naxis: x\nmigrationInterval: %s\n' $np $mi > "$w/$r/system/decomposeParDict"
      SPHFOAM_HALO_OVERLAP=0 timeout 120 mpirun --oversubscribe -x SPHFOAM_HALO_OVERLAP -np $np $B/applications/sphFoam -case "$w/$r" -engine cuda -parallel > "$OUTDIR/mpi-$r.log" 2>&1; echo "$r rc=$?"
      runs="$runs $r"
    done
  done
  # the halo overlap (bench/NOTES.md v15; on by default with 2 ranks or more, so off above): np<N>m200o against np<N>m200
  for np in 1 2; do
    r=np${np}m200o
    cp -a "$w/np${np}m200" "$w/$r"; rm -rf "$w/$r/log.sphFoam"
    SPHFOAM_HALO_OVERLAP=1 timeout 120 mpirun --oversubscribe -x SPHFOAM_HALO_OVERLAP -np $np $B/applications/sphFoam -case "$w/$r" -engine cuda -parallel > "$OUTDIR/mpi-$r.log" 2>&1; echo "$r rc=$?"
    runs="$runs $r"
  done
  for f in $runs; do echo "$f: $(grep -E '^Engine|^Particles' "$OUTDIR/mpi-$f.log" | tr '\n' ' ') $(grep -E 'steps/s|Migrations|ExecutionTime' "$OUTDIR/mpi-$f.log" | tail -3 | tr '\n' ' ')"; done
  rm -rf "$w"
  fi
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
  # The first force launch of a run: later launches in a graph may be halted (they return at once after a
  # re-sort request or at the target), which is what the first version of this stage measured by mistake.
  S="--section SpeedOfLight --section MemoryWorkloadAnalysis --section ComputeWorkloadAnalysis --section Occupancy --section WarpStateStats --section LaunchStats --section InstructionStats --metrics smsp__thread_inst_executed_per_inst_executed.ratio,smsp__sass_average_branch_targets_threads_uniform.pct"
  ncu $S --kernel-name regex:kForceThread --launch-skip 0 --launch-count 1 $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004 -seconds 0.1 > "$OUTDIR/ncu-3d.txt" 2>&1
  ncu $S --kernel-name regex:kForceThread --launch-skip 0 --launch-count 1 $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.000625 -seconds 0.1 > "$OUTDIR/ncu-2d.txt" 2>&1
  grep -E "thread_inst_executed_per|branch_targets|Duration|Throughput|Registers|Achieved Occupancy|Theoretical Occupancy|Stall|Warp Cycles|L1/TEX Hit|L2 Hit|Issued|Executed Ipc|Mem Busy|Max Bandwidth|Block Limit" "$OUTDIR/ncu-3d.txt" | head -40
  grep -E "Duration|Compute \(SM\) Throughput|Memory Throughput|Achieved Occupancy|L1/TEX Hit|Executed Ipc" "$OUTDIR/ncu-2d.txt" | head -10
fi
if has forceab; then
  log forceab
  # The one-thread force kernel: register cap (blocks of 128 per SM) x cells per reach, with density diffusion.
  for r in 2 3; do for mb in 1 10 12; do
    echo "2D R=$r MINB=$mb: $(SPHFOAM_CELLS_PER_REACH=$r SPHFOAM_FORCE_MINBLOCKS=$mb $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D R=$r MINB=$mb: $(SPHFOAM_CELLS_PER_REACH=$r SPHFOAM_FORCE_MINBLOCKS=$mb $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done; done 2>&1 | tee "$OUTDIR/forceab.log"
fi
if has regcap; then
  log regcap
  # The one-thread force kernel uncapped (71 registers in 3D, 7 blocks per SM) and capped at 64 registers
  # (SPHFOAM_FORCE_MINBLOCKS=8: 8 blocks), at the target sizes of issue 3 (bench/NOTES.md v12).
  for mb in 1 8 1 8; do
    echo "2D minblocks=$mb: $(SPHFOAM_FORCE_MINBLOCKS=$mb $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D minblocks=$mb: $(SPHFOAM_FORCE_MINBLOCKS=$mb $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done 2>&1 | tee "$OUTDIR/regcap.log"
fi
if has cells; then
  log cells
  # Cells per reach R = 2 and 3 over the full stencil, against the default (R = 3, rows clipped to the
  # reach), at the issue's target sizes with density diffusion (bench/NOTES.md v8).
  for cfg in "2 1" "3 1" "3 0"; do set -- $cfg
    echo "2D R=$1 full=$2: $(SPHFOAM_CELLS_PER_REACH=$1 SPHFOAM_FULL_STENCIL=$2 $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D R=$1 full=$2: $(SPHFOAM_CELLS_PER_REACH=$1 SPHFOAM_FULL_STENCIL=$2 $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done 2>&1 | tee "$OUTDIR/cells.log"
fi
if has variants; then
  log variants
  # The compile-time scheme variants of the force kernel against the generic kernel (bench/NOTES.md v7).
  for gen in 1 0; do for dd in fourtakas2019 none; do
    echo "2D generic=$gen diffusion=$dd: $(SPHFOAM_FORCE_GENERIC=$gen $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -diffusion $dd -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D generic=$gen diffusion=$dd: $(SPHFOAM_FORCE_GENERIC=$gen $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -diffusion $dd -seconds 0.5 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done; done 2>&1 | tee "$OUTDIR/variants.log"
fi
if has targets; then
  log targets
  # The four scaling targets of issue 3 at the defaults as committed (rounds 1 and 2: in 2D the fused leapfrog
  # and unsplit cells, in 3D the separate kernels, cells split along x and the cell walk, skin 0.05), then a
  # round with the 3D neighbour list (SPHFOAM_NEIGHBOUR_LIST=1, ~1.1 KB per particle, off by default since v20).
  # TARGET_ROUNDS="1 compensated 2 otherLayout" gives the rounds of session 19: compensated positions
  # (SPHFOAM_COMPENSATED_POSITIONS=1, the cost of v16) and the other leapfrog layout of each dimension (v18).
  for round in ${TARGET_ROUNDS:-1 2 list}; do
    c=0; [[ $round == compensated ]] && c=1
    f2=; f3=; [[ $round == otherLayout ]] && { f2=0; f3=1; }
    nl=; [[ $round == list ]] && nl=1
    [[ $round == list ]] || echo "2D round $round: $(SPHFOAM_FUSED_LEAPFROG=$f2 SPHFOAM_COMPENSATED_POSITIONS=$c $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 1.0 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D round $round: $(SPHFOAM_NEIGHBOUR_LIST=$nl SPHFOAM_FUSED_LEAPFROG=$f3 SPHFOAM_COMPENSATED_POSITIONS=$c $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -seconds 1.0 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done 2>&1 | tee "$OUTDIR/targets.log"
fi
if has walk3d; then
  log walk3d
  # The 3D cell walk (no neighbour list: issue 3's 128 B per particle) at 3.30M under the engine's knobs: the
  # skin, lanes per particle, the register cap and cells per reach.
  w3() { echo "3D walk $1: $(env SPHFOAM_NEIGHBOUR_LIST=0 $2 $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.003 -seconds 0.5 $3 | grep -E '^ +[0-9]' | tr '\n' ' ')"; }
  w3 "defaults" "" ""
  for sk in 0.02 0.03 0.04; do w3 "skin $sk" "" "-skin $sk"; done
  for t in 4 8; do w3 "TPP $t" "SPHFOAM_TPP=$t" ""; done
  for mb in 1 10; do w3 "minblocks $mb" "SPHFOAM_FORCE_MINBLOCKS=$mb" ""; done
  w3 "R 2" "SPHFOAM_CELLS_PER_REACH=2" ""
fi
if has cellsplit; then
  log cellsplit
  # v20: cells split in two along x with the 16-bit cell table (SPHFOAM_CELL_SPLIT_X=2, the default) against
  # the same tree unsplit (=1) and the baseline binary of the commit before (build-base-carry, made by
  # bench/prebuild_base.sh and carried), alternating, two rounds, at issue 3's four target sizes: 3D with the
  # cell walk (SPHFOAM_NEIGHBOUR_LIST=0, within 128 B per particle) and with the defaults, 2D with the
  # defaults (the second round: the 3D cell walk only). Then the new sort kernels under memcheck, initcheck and
  # racecheck.
  base=build-base-carry/applications/sphBenchmark
  [[ -x $base ]] || { echo "cellsplit: no $base"; base=; }
  bl() { LD_LIBRARY_PATH=$PWD/build-base-carry/prebuilt-lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} "$@"; }
  for round in 1 2; do
    cfgs='"3 0.004,0.003 0" "3 0.004,0.003 " "2 0.00125,0.000625 "'
    ((round == 2)) && cfgs='"3 0.004,0.003 0"' # the second round: the 3D cell walk only
    eval "set -- $cfgs"; all=("$@")
    for cfg in "${all[@]}"; do set -- $cfg
      list=${3-}; tag="${1}D"; [[ -n $list ]] && tag="${1}D walk"
      [[ -n $base ]] && echo "$tag base   r$round: $(bl env ${list:+SPHFOAM_NEIGHBOUR_LIST=$list} $base -mode scaling -dim $1 -dx $2 -seconds 0.7 | grep -E '^ +[0-9]' | tr '\n' ' ')"
      for sx in 1 2; do
        echo "$tag split$sx r$round: $(env ${list:+SPHFOAM_NEIGHBOUR_LIST=$list} SPHFOAM_CELL_SPLIT_X=$sx $B/applications/sphBenchmark -mode scaling -dim $1 -dx $2 -seconds 0.7 | grep -E '^ +[0-9]' | tr '\n' ' ')"
      done
    done
  done 2>&1 | tee "$OUTDIR/cellsplit.log"
  echo "3D walk skin 0.04 split2: $(SPHFOAM_NEIGHBOUR_LIST=0 $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -skin 0.04 -seconds 0.7 | grep -E '^ +[0-9]' | tr '\n' ' ')" | tee -a "$OUTDIR/cellsplit.log"
  f='CudaNeighbours.MatchBruteForce3D:CudaNeighbours.MatchBruteForceManyCells3D:CudaEngine.ParticlesPiledUp*'
  for tool in memcheck initcheck racecheck; do
    timeout 120 compute-sanitizer --tool $tool --error-exitcode 9 --print-limit 20 $B/tests/sphGpuTests --gtest_filter="$f" > "$OUTDIR/sanitizer-$tool-cellsplit.log" 2>&1
    echo "$tool cellsplit rc=$? : $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUTDIR/sanitizer-$tool-cellsplit.log" | tail -1); $(grep -cE 'OK \]' "$OUTDIR/sanitizer-$tool-cellsplit.log") ok"
  done
fi
if has mdbcdiag; then
  log mdbcdiag
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=4
  timeout 120 mpirun --oversubscribe -np 2 $B/tests/mpi/sphMpiTests --gtest_filter='ParallelCuda.MdbcMatchesSerialCuda' 2>&1 | tee "$OUTDIR/mdbcdiag.log" | grep -E "CUDA ranks|furthest|max \|dv|  id |OK|FAILED|serial, 32" | head -60
fi
if has fused; then
  log fused
  # The leapfrog corrector fused with the next drift (SPHFOAM_FUSED_LEAPFROG=1, bench/NOTES.md v18) against the
  # separate kernels, alternating, two rounds each, at the target sizes; then its bit-identity tests and
  # memcheck and racecheck over them.
  # FUSED_AB=0: the tests and the sanitizers only.
  rounds="separate fused separate fused"; [[ ${FUSED_AB:-1} == 0 ]] && rounds=
  for round in $rounds; do
    f=0; [[ $round == fused ]] && f=1
    echo "2D $round: $(SPHFOAM_FUSED_LEAPFROG=$f $B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -seconds 1.0 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D $round: $(SPHFOAM_FUSED_LEAPFROG=$f $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -seconds 1.0 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done 2>&1 | tee "$OUTDIR/fused.log"
  $B/tests/sphGpuTests --gtest_filter='CudaFusedLeapfrog.*' 2>&1 | tee "$OUTDIR/fused-tests.log" | grep -E "fused leapfrog|OK|FAILED|Expected|Which is|actual" | head -20
  # memcheck over a full identity test and the fault test; racecheck over the 2D and 3D identity tests at 40
  # steps an advance (SPHFOAM_TEST_FUSED_STEPS: its host memory grows with the launches it checks, and the
  # 400-step runs, or the fault test's 80 graphs launched at once, took the machine's 128 GiB)
  for tool in memcheck racecheck; do
    filter='CudaFusedLeapfrog.EqualsTheSeparateKernels2D:CudaFusedLeapfrog.AFault*'
    [[ $tool == racecheck ]] && filter='CudaFusedLeapfrog.EqualsTheSeparateKernels2D:CudaFusedLeapfrog.EqualsTheSeparateKernels3D'
    steps=; [[ $tool == racecheck ]] && steps=${RACECHECK_FUSED_STEPS:-40}
    SPHFOAM_TEST_FUSED_STEPS=$steps compute-sanitizer --tool $tool --error-exitcode 9 --print-limit 20 $B/tests/sphGpuTests --gtest_filter="$filter" > "$OUTDIR/sanitizer-$tool-fused.log" 2>&1
    echo "$tool fused rc=$? : $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUTDIR/sanitizer-$tool-fused.log" | tail -1); $(grep -cE 'OK \]' "$OUTDIR/sanitizer-$tool-fused.log") ok; $(grep -E 'fused leapfrog\]' "$OUTDIR/sanitizer-$tool-fused.log" | tr '\n' ' ')"
  done
fi
if has skin; then
  log skin
  # The Verlet skin (a fraction of the kernel radius) at the target sizes: fewer sorts and list builds
  # against more candidates per particle (bench/NOTES.md v16).
  for sk in ${SKINS:-0.05 0.1 0.2 0.3}; do
    echo "2D skin $sk: $($B/applications/sphBenchmark -mode scaling -dim 2 -dx 0.00125,0.000625 -skin $sk -seconds 1.0 | grep -E '^ +[0-9]' | tr '\n' ' ')"
    echo "3D skin $sk: $($B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.004,0.003 -skin $sk -seconds 1.0 | grep -E '^ +[0-9]' | tr '\n' ' ')"
  done 2>&1 | tee "$OUTDIR/skin.log"
fi
if has split; then
  log split
  # Where a step's time goes at the 2D 5.14M target (and 3D 3.30M): duration and DRAM throughput of every
  # kernel of a few steps after the warm-up (graph nodes profiled one by one).
  for cfg in "2 0.000625" "3 0.003"; do set -- $cfg
    ncu --section SpeedOfLight --launch-skip 400 --launch-count 24 $B/applications/sphBenchmark -mode scaling -dim $1 -dx $2 -seconds 0.2 > "$OUTDIR/split-$1d.txt" 2>&1
    echo "${1}D dx $2:"
    awk '/^  k[A-Za-z]|^  void |^  sph::/{name=$1} /Duration/{d=$NF; u=$(NF-1)} /DRAM Throughput/{print "  " name, d, u, "DRAM", $NF "%"}' "$OUTDIR/split-$1d.txt" | sort | uniq -c | head -20
  done 2>&1 | tee "$OUTDIR/split.log"
fi
if has diag; then
  log diag
  # mDBC on serial CUDA against the CPU engine at 1, 8 and 32 lanes per particle: the float noise that the
  # decomposed mDBC test (ParallelCuda.MdbcMatchesSerialCuda) sees twice; then memcheck over the neighbour
  # list and the register-capped kernel.
  for tpp in 1 8 32; do
    echo "TPP=$tpp: $(SPHFOAM_TPP=$tpp $B/tests/sphGpuTests --gtest_filter='CudaEngine.AgreesWithCpuMdbc3D' 2>&1 | grep -E 'mdbc agreement|OK|FAILED' | tr '\n' ' ')"
  done 2>&1 | tee "$OUTDIR/diag-mdbc.log"
  compute-sanitizer --tool memcheck --error-exitcode 9 --print-limit 20 $B/tests/sphGpuTests --gtest_filter='CudaStencil.NeighbourList*:CudaStencil.RegisterCap*' > "$OUTDIR/memcheck-list.log" 2>&1
  echo "memcheck list/cap rc=$? : $(grep -E 'ERROR SUMMARY' "$OUTDIR/memcheck-list.log" | tail -1) $(grep -cE 'OK \]' "$OUTDIR/memcheck-list.log") ok"
fi
if has big; then
  log big
  $B/applications/sphBenchmark -mode scaling -dim 3 -dx 0.0011 -seconds 2 2>&1 | tee "$OUTDIR/bench-big.log"
fi
log done
# The device tool returns only a few files: pack every log into one archive.
(cd "$OUTDIR" && tar czf gpu-logs.tgz --exclude gpu-logs.tgz . 2>/dev/null && find . -type f ! -name gpu-logs.tgz -delete)
