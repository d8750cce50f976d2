// system/decomposeParDict: values, defaults and the errors (every rank reads its own copy of the case).
#include "core/Error.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/DecomposeParDict.hpp"
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

namespace sph::test {
namespace {

namespace fs = std::filesystem;

fs::path writeDict(const std::string& text) {
    const Communicator comm;
    const fs::path dir = fs::temp_directory_path() /
                         ("sphMpiTests_" + std::to_string(::getpid()) + "_" + std::to_string(comm.rank()));
    fs::create_directories(dir / "system");
    std::ofstream(dir / "system" / "decomposeParDict") << text;
    return dir;
}

std::string errorOf(const std::string& text, int dimension, std::optional<int> ranks) {
    const fs::path dir = writeDict(text);
    try {
        readDecomposeParDict(dir, dimension, ranks);
    } catch (const InputError& e) {
        fs::remove_all(dir);
        return e.what();
    }
    fs::remove_all(dir);
    return "";
}

TEST(DecomposeParDict, ReadsEveryKey) {
    const fs::path dir = writeDict("numberOfSubdomains: 3\nmethod: balanced\naxis: y\nmigrationInterval: 5\n"
                                   "balancedCoeffs:\n  rebalanceInterval: 50\n");
    const DecomposeParDict d = readDecomposeParDict(dir, 2, 3);
    fs::remove_all(dir);
    EXPECT_EQ(d.numberOfSubdomains, 3);
    EXPECT_EQ(d.method, DecompositionMethod::balanced);
    EXPECT_EQ(d.axis, 1);
    EXPECT_EQ(d.migrationInterval, 5);
    EXPECT_TRUE(d.migrationIntervalGiven); // kept on CUDA ranks too
    EXPECT_EQ(d.rebalanceInterval, 50);
}

TEST(DecomposeParDict, Defaults) {
    const fs::path dir = writeDict("numberOfSubdomains: 2\nmethod: simple\n");
    const DecomposeParDict d = readDecomposeParDict(dir, 3);
    fs::remove_all(dir);
    EXPECT_EQ(d.axis, 0);
    EXPECT_EQ(d.migrationInterval, 20);     // CPU ranks
    EXPECT_FALSE(d.migrationIntervalGiven); // so CUDA ranks take kGpuMigrationInterval
    EXPECT_EQ(kGpuMigrationInterval, 200);
}

TEST(DecomposeParDict, Errors) {
    EXPECT_NE(
        errorOf("numberOfSubdomains: 3\nmethod: simple\n", 2, 2)
            .find("decomposeParDict:1: numberOfSubdomains: is 3 but sphFoam -parallel runs on 2 MPI ranks"),
        std::string::npos);
    EXPECT_NE(errorOf("numberOfSubdomains: 2\nmethod: simple\nmigrationIntervall: 5\n", 2, 2)
                  .find("did you mean 'migrationInterval'"),
              std::string::npos);
    EXPECT_NE(
        errorOf("numberOfSubdomains: 2\nmethod: simple\nbalancedCoeffs:\n  rebalanceInterval: 5\n", 2, 2)
            .find("balancedCoeffs"),
        std::string::npos);
    EXPECT_NE(errorOf("numberOfSubdomains: 2\nmethod: scotch\n", 2, 2).find("method"), std::string::npos);
    EXPECT_NE(errorOf("numberOfSubdomains: 2\nmethod: simple\naxis: z\n", 2, 2)
                  .find("axis: is z but the case is 2D"),
              std::string::npos);
    EXPECT_NE(errorOf("numberOfSubdomains: 2\nmethod: simple\nmigrationInterval: 0\n", 2, 2)
                  .find("migrationInterval"),
              std::string::npos);
    EXPECT_NE(errorOf("method: simple\n", 2, 2).find("numberOfSubdomains"), std::string::npos);
}

} // namespace
} // namespace sph::test
