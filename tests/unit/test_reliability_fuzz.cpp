// The fuzz targets' contract replayed in the normal build (tests/fuzz, docs/RELIABILITY.md): every crash
// input the fuzzers found (tests/fuzz/regressions/) gives a clean sph::Error or reads, never another
// exception or a crash; the seed corpus reads successfully, so the seeds stay valid inputs as the formats
// evolve.
#include "../common/CaseFixture.hpp"
#include "../fuzz/FuzzTargets.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph;

namespace {

std::vector<fs::path> filesIn(const fs::path& dir) {
    std::vector<fs::path> out;
    std::error_code ec;
    if (fs::is_directory(dir, ec))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.is_regular_file())
                out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::uint8_t> bytesOf(const fs::path& f) {
    std::ifstream is(f, std::ios::binary);
    return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}

const fs::path& fuzzDir() {
    static const fs::path d = test::sourceDir() / "tests" / "fuzz";
    return d;
}

class ReliabilityFuzz : public ::testing::Test {
  protected:
    void SetUp() override {
        scratch_ = fs::temp_directory_path() / ("sphfoam_fuzz_replay_" + std::to_string(::getpid()));
        fs::remove_all(scratch_);
    }
    void TearDown() override { fs::remove_all(scratch_); }
    fs::path scratch_;
};

} // namespace

TEST_F(ReliabilityFuzz, RegressionInputsGiveCleanErrors) {
    const auto dictionaries = filesIn(fuzzDir() / "regressions" / "dictionary");
    const auto states = filesIn(fuzzDir() / "regressions" / "state");
    EXPECT_FALSE(dictionaries.empty() && states.empty()) << "no regression inputs in " << fuzzDir();
    for (const auto& f : dictionaries) {
        const auto b = bytesOf(f);
        EXPECT_NO_THROW(fuzz::feedDictionary(b.data(), b.size(), scratch_)) << f;
    }
    for (const auto& f : states) {
        const auto b = bytesOf(f);
        EXPECT_NO_THROW(fuzz::feedStateFile(b.data(), b.size())) << f;
    }
    std::printf("replayed %zu dictionary and %zu state-file regression inputs\n", dictionaries.size(),
                states.size());
}

TEST_F(ReliabilityFuzz, SeedCorpusIsReadCleanly) {
    const auto dictionaries = filesIn(fuzzDir() / "corpus" / "dictionary");
    ASSERT_GE(dictionaries.size(), 7u);
    for (const auto& f : dictionaries) {
        const auto b = bytesOf(f);
        EXPECT_TRUE(fuzz::feedDictionary(b.data(), b.size(), scratch_))
            << f << " is no longer a valid dictionary";
    }
    // make_state_seeds.py writes the layout independently of StateFile.cpp: its valid_* files must read, as
    // the dimension in their name, with the carried rates where the name says so.
    const auto states = filesIn(fuzzDir() / "corpus" / "state");
    ASSERT_GE(states.size(), 6u);
    for (const auto& f : states) {
        const std::string name = f.filename().string();
        if (name.rfind("valid_", 0) != 0)
            continue;
        const auto b = bytesOf(f);
        TimeState ts;
        CaseMeta meta;
        if (name.find("_3d_") != std::string::npos) {
            ParticleSet<3> ps;
            CarriedState<3> c;
            ASSERT_NO_THROW(parseState<3>(name, b.data(), b.size(), ps, ts, meta, &c)) << name;
            EXPECT_EQ(c.empty(), name.find("carried") == std::string::npos) << name;
        } else {
            ParticleSet<2> ps;
            CarriedState<2> c;
            ASSERT_NO_THROW(parseState<2>(name, b.data(), b.size(), ps, ts, meta, &c)) << name;
            EXPECT_EQ(c.empty(), name.find("carried") == std::string::npos) << name;
            if (!c.empty())
                EXPECT_EQ(c.stableDeltaT, 2.5e-3);
        }
        EXPECT_EQ(ts.step, 17) << name;
        EXPECT_EQ(fuzz::feedStateFile(b.data(), b.size()), 2)
            << name << ": readable as exactly one dimension";
    }
}
