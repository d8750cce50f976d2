// libFuzzer target: the restart-file reader (libsph/io/StateFile: parseState, which readState uses after
// reading the file) on any bytes, also with the checksum fixed up so mutations reach the parsing behind it.
#include "FuzzTargets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    sph::fuzz::feedStateFile(data, size);
    return 0;
}
