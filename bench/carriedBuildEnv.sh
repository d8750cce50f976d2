# Sourced by the bench/gpu_*.sh scripts after gpu_run.sh's build stage: the environment that runs the build
# in build-gpu/. Where it is the tree carried from the CPU machine (bench/prebuild_gpu.sh) the utilities are
# in it, and its copies of yaml-cpp 0.7 and the CUDA runtime must come first on LD_LIBRARY_PATH; otherwise the
# applications and utilities are built here (output in $1, default /dev/null; BUILD_TIMEOUT seconds at most).
export SPHFOAM_BUILD_DIR=$PWD/build-gpu SPHFOAM_SKIP_DEPENDENCY_CHECK=1 OMP_WAIT_POLICY=PASSIVE
if [[ -f build-gpu/PREBUILT ]]; then
    export SPHFOAM_SOURCE_DIR=$PWD LD_LIBRARY_PATH=$PWD/build-gpu/prebuilt-lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
else
    timeout "${BUILD_TIMEOUT:-3600}" cmake --build build-gpu -j"$(nproc)" --target sphSeed sphFoam $(bash bench/utilityTargets.sh build-gpu) \
        > "${1:-/dev/null}" 2>&1 || tail -5 "${1:-/dev/null}"
fi
