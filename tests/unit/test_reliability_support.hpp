#pragma once
// The fixture of the reliability tests (tests/unit/test_reliability.cpp,
// tests/long/test_reliability_long.cpp): a temporary copy of damBreakObstacle's dictionaries, seeded in
// memory into 0/, run through runSolver.
#include "core/Error.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "run/CaseSetup.hpp"
#include "run/Solver.hpp"

#include "../common/CaseFixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <unistd.h>

namespace sph::test {

namespace fs = std::filesystem;

inline std::string readText(const fs::path& f) {
    std::ifstream is(f, std::ios::binary);
    std::stringstream ss;
    ss << is.rdbuf();
    return ss.str();
}

inline void writeText(const fs::path& f, const std::string& s) {
    std::ofstream os(f, std::ios::binary | std::ios::trunc);
    os << s;
}

// A fresh copy of damBreakObstacle's dictionaries in a temporary directory, seeded into 0/ (in memory, as
// sphSeed does; a hook may modify the seeded particles first).
class ReliabilityCase : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string(info->test_suite_name()) + "_" + info->name();
        std::replace(name.begin(), name.end(), '/', '_'); // parameterized tests: "Prefix/Suite", "Test/0"
        dir_ = fs::temp_directory_path() / ("sphfoam_rel_" + std::to_string(::getpid()) + "_" + name);
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const fs::path src = test::sourceDir() / "cases" / "damBreakObstacle";
        fs::copy(src / "constant", dir_ / "constant", fs::copy_options::recursive);
        fs::copy(src / "system", dir_ / "system", fs::copy_options::recursive);
    }
    void TearDown() override {
        if (!HasFailure())
            fs::remove_all(dir_);
    }

    // Rewrites controlDict: the keys given replace the defaults below (engine cpu, short write interval).
    void control(const std::map<std::string, std::string>& keys) {
        std::map<std::string, std::string> k = {{"engine", "cpu"},         {"startFrom", "startTime"},
                                                {"endTime", "4.0"},        {"deltaT", "1.0e-4"},
                                                {"adjustTimeStep", "yes"}, {"maxCo", "0.2"},
                                                {"maxDeltaT", "1.0e-3"},   {"writeInterval", "0.002"}};
        for (const auto& [key, value] : keys)
            k[key] = value;
        std::string s;
        for (const auto& [key, value] : k)
            if (!value.empty())
                s += key + ": " + value + "\n";
        writeText(dir_ / "system" / "controlDict", s);
    }

    void seed(const std::function<void(ParticleSet<2>&, const CaseMeta&)>& modify = {}) {
        SeededCase<2> c = seedCaseInMemory<2>(dir_);
        if (modify)
            modify(c.particles, c.meta);
        TimeState ts;
        ts.deltaT = c.dicts.control.deltaT;
        writeState<2>(dir_ / "0" / kStateFileName, c.particles, ts, c.meta);
    }

    // Runs sphFoam's time loop; returns the log.
    std::string run(long chunkSteps = 50) {
        SolverOptions opt;
        opt.caseDir = dir_;
        opt.chunkSteps = chunkSteps;
        std::ostringstream log;
        try {
            runSolver(opt, log);
        } catch (...) {
            lastLog_ = log.str();
            throw;
        }
        lastLog_ = log.str();
        return lastLog_;
    }

    // Removes every time directory after 0/, for a second run from the same start.
    void removeLaterTimes() const {
        for (const auto& t : listTimeDirectories(dir_))
            if (t.time > 0)
                fs::remove_all(t.path);
    }

    struct State {
        ParticleSet<2> ps;
        TimeState ts;
        CaseMeta meta;
    };
    State latest() const {
        auto times = listTimeDirectories(dir_);
        EXPECT_FALSE(times.empty());
        return read(times.back().path / kStateFileName);
    }

    // The interrupted run: every time written after 0 removed, `first` steps from 0 (one step a chunk), then
    // the remaining n - first from latestTime in chunks of 7 (so the chunking differs from the straight
    // run's). Returns the last state written.
    State restartAfter(long first, long n) {
        for (const auto& t : listTimeDirectories(dir_))
            if (t.time > 0)
                fs::remove_all(t.path);
        control({{"maxSteps", std::to_string(first)}});
        run(1);
        EXPECT_EQ(latest().ts.step, first);
        control({{"maxSteps", std::to_string(n - first)}, {"startFrom", "latestTime"}});
        run(7);
        return latest();
    }
    static State read(const fs::path& f) {
        State s;
        readState<2>(f, s.ps, s.ts, s.meta);
        return s;
    }

    fs::path dir_;
    std::string lastLog_;
};

// An OpenFOAM probes file (postProcessing/probes/<t>/p, .../runTimeProbes/<t>/p): the times and each time's
// values, '#' lines skipped.
struct ProbesFile {
    std::vector<double> times;
    std::vector<std::vector<double>> rows;
};
inline ProbesFile readProbesFile(const fs::path& f) {
    std::ifstream is(f);
    EXPECT_TRUE(is) << f;
    ProbesFile t;
    std::string line;
    while (std::getline(is, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream ls(line);
        double time, v;
        ls >> time;
        std::vector<double> row;
        while (ls >> v)
            row.push_back(v);
        t.times.push_back(time);
        t.rows.push_back(row);
    }
    return t;
}

inline void expectIdentical(const ParticleSet<2>& a, const ParticleSet<2>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(a.x[k], b.x[k]) << "x" << k;
        EXPECT_EQ(a.v[k], b.v[k]) << "v" << k;
    }
    EXPECT_EQ(a.rho, b.rho);
    EXPECT_EQ(a.e, b.e);
    EXPECT_EQ(a.m, b.m);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.id, b.id);
}

inline void expectIdentical(const TimeState& a, const TimeState& b) {
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.deltaT, b.deltaT);
}

} // namespace sph::test
