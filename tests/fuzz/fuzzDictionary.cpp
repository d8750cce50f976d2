// libFuzzer target: the case dictionary readers (libsph/case: Dictionary, CaseReaders, ReadSeedDict) on any
// bytes. Build: -DSPHFOAM_FUZZ=ON with clang++ (tests/fuzz/CMakeLists.txt); run: tests/fuzz/run_fuzzers.sh.
#include "FuzzTargets.hpp"

#include <cstdlib>
#include <unistd.h>

namespace {
namespace fs = std::filesystem;

// One scratch case directory per process: under $SPHFOAM_FUZZ_SCRATCH (run_fuzzers.sh sets it and removes
// it afterwards, since libFuzzer may end the process without running exit handlers), else in memory
// (/dev/shm) or the temporary directory, removed at a normal exit.
const fs::path& scratchCase() {
    static const fs::path dir = [] {
        std::error_code ec;
        const char* given = std::getenv("SPHFOAM_FUZZ_SCRATCH");
        fs::path base = given && *given                    ? fs::path(given)
                        : fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm")
                                                           : fs::temp_directory_path();
        fs::path d = base / ("sphfoam_fuzz_dict_" + std::to_string(::getpid()));
        fs::remove_all(d, ec);
        fs::create_directories(d);
        std::atexit([] {
            std::error_code e;
            fs::remove_all(scratchCase(), e);
        });
        return d;
    }();
    return dir;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sph::fuzz::feedDictionary(data, size, scratchCase());
    return 0;
}
