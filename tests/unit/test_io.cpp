// The I/O layer: restart state files, time directories, legacy VTK, the ParaView series index, atomic writes.
#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "io/VtkWriter.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace sph;

namespace {

class IoTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("sphfoam_io_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

template <int D> ParticleSet<D> randomSet(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-10, 10);
    ParticleSet<D> ps;
    ps.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < D; ++k) {
            ps.x[k][i] = u(rng);
            ps.v[k][i] = u(rng) * 1e-3;
        }
        ps.rho[i] = 1000 + u(rng);
        ps.e[i] = u(rng) * 1e-7;
        ps.m[i] = 15.625 + u(rng) * 1e-9;
        ps.kind[i] = (rng() & 1) ? ParticleKind::fluid : ParticleKind::boundary;
        ps.id[i] = std::int64_t(rng() >> 1);
    }
    return ps;
}

CaseMeta metaFor(int d) {
    CaseMeta m;
    m.dimension = d;
    m.dx = 0.125;
    m.fluidHeight = 8;
    m.floorLevel = 0.0625;
    m.domainMin = {-1, -1, d == 3 ? -2.5 : 0};
    m.domainMax = {33, 24, d == 3 ? 2.5 : 0};
    return m;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
    return true;
}

template <int D> void roundTrip(const fs::path& file) {
    const auto ps = randomSet<D>(1000 + D, 42 + D);
    const TimeState ts{1.2345678901234567, 98765, 3.3e-5};
    const CaseMeta meta = metaFor(D);
    writeState<D>(file, ps, ts, meta);

    const StateHeader h = readStateHeader(file);
    EXPECT_EQ(h.dimension, D);
    EXPECT_EQ(h.count, ps.size());
    EXPECT_EQ(h.time.step, ts.step);

    ParticleSet<D> in;
    TimeState ts2;
    CaseMeta m2;
    readState<D>(file, in, ts2, m2);
    ASSERT_EQ(in.size(), ps.size());
    for (int k = 0; k < D; ++k) {
        EXPECT_TRUE(sameBits(in.x[k], ps.x[k]));
        EXPECT_TRUE(sameBits(in.v[k], ps.v[k]));
    }
    EXPECT_TRUE(sameBits(in.rho, ps.rho));
    EXPECT_TRUE(sameBits(in.e, ps.e));
    EXPECT_TRUE(sameBits(in.m, ps.m));
    EXPECT_EQ(in.kind, ps.kind);
    EXPECT_EQ(in.id, ps.id);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(ts2.time), std::bit_cast<std::uint64_t>(ts.time));
    EXPECT_EQ(ts2.step, ts.step);
    EXPECT_EQ(ts2.deltaT, ts.deltaT);
    EXPECT_EQ(m2.dimension, D);
    EXPECT_EQ(m2.dx, meta.dx);
    EXPECT_EQ(m2.fluidHeight, meta.fluidHeight);
    EXPECT_EQ(m2.floorLevel, meta.floorLevel);
    EXPECT_EQ(m2.domainMin, meta.domainMin);
    EXPECT_EQ(m2.domainMax, meta.domainMax);
}

// Runs f, expects an InputError whose message starts with the file and contains what.
template <class F> void expectInputError(F&& f, const fs::path& file, const std::string& what) {
    try {
        f();
        ADD_FAILURE() << "no error; expected: " << what;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
}

void flipByte(const fs::path& file, std::streamoff at) {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(at);
    char c = 0;
    f.get(c);
    f.seekp(at);
    f.put(char(c ^ 0x5a));
}

std::string slurp(const fs::path& file) {
    std::ifstream is(file, std::ios::binary);
    std::stringstream ss;
    ss << is.rdbuf();
    return ss.str();
}

} // namespace

TEST_F(IoTest, StateRoundTrip2DBitExact) { roundTrip<2>(dir_ / "0" / "particles"); }
TEST_F(IoTest, StateRoundTrip3DBitExact) { roundTrip<3>(dir_ / "0" / "particles"); }

TEST_F(IoTest, StateEmptySetRoundTrips) {
    const fs::path f = dir_ / "particles";
    writeState<2>(f, ParticleSet<2>{}, TimeState{}, metaFor(2));
    ParticleSet<2> in = randomSet<2>(3, 1);
    TimeState ts;
    CaseMeta m;
    readState<2>(f, in, ts, m);
    EXPECT_EQ(in.size(), 0u);
}

TEST_F(IoTest, StateCorruptionIsReported) {
    const fs::path f = dir_ / "particles";
    const auto ps = randomSet<2>(100, 7);
    ParticleSet<2> in;
    TimeState ts;
    CaseMeta m;
    auto read = [&] { readState<2>(f, in, ts, m); };

    expectInputError(read, f, "not found");

    writeState<2>(f, ps, TimeState{}, metaFor(2));
    const auto size = fs::file_size(f);
    fs::resize_file(f, size - 5);
    expectInputError(read, f, "truncated: expected " + std::to_string(size) + " bytes, found " +
                                  std::to_string(size - 5));
    expectInputError([&] { readStateHeader(f); }, f, "truncated");
    fs::resize_file(f, 10);
    expectInputError(read, f, "truncated: expected 124 bytes, found 10");

    writeState<2>(f, ps, TimeState{}, metaFor(2));
    flipByte(f, 0);
    expectInputError(read, f, "not an sphFoam state file");
    expectInputError([&] { readStateHeader(f); }, f, "not an sphFoam state file");

    writeState<2>(f, ps, TimeState{}, metaFor(2));
    flipByte(f, 8); // version
    expectInputError(read, f, "unsupported state file version");

    writeState<2>(f, ps, TimeState{}, metaFor(2));
    flipByte(f, std::streamoff(size / 2));
    expectInputError(read, f, "checksum mismatch");

    writeState<3>(f, randomSet<3>(10, 3), TimeState{}, metaFor(3));
    expectInputError(read, f, "state is 3D but the case is 2D");

    writeState<2>(f, ps, TimeState{}, metaFor(2));
    { std::ofstream(f, std::ios::app | std::ios::binary) << "x"; }
    expectInputError(read, f, "size mismatch");
}

TEST_F(IoTest, StateWriteRejectsInconsistentInput) {
    auto ps = randomSet<2>(10, 1);
    EXPECT_THROW(writeState<2>(dir_ / "p", ps, TimeState{}, metaFor(3)), Error);
    ps.rho.pop_back();
    EXPECT_THROW(writeState<2>(dir_ / "p", ps, TimeState{}, metaFor(2)), Error);
}

TEST(TimeName, OpenFoamStyle) {
    EXPECT_EQ(timeName(0), "0");
    EXPECT_EQ(timeName(-0.0), "0");
    EXPECT_EQ(timeName(0.05), "0.05");
    EXPECT_EQ(timeName(1.25), "1.25");
    EXPECT_EQ(timeName(10), "10");
    EXPECT_EQ(timeName(100), "100");
    EXPECT_EQ(timeName(4), "4");
    EXPECT_EQ(timeName(0.1 + 0.2), "0.3");          // 0.30000000000000004
    EXPECT_EQ(timeName(20 * 0.05), "1");            // accumulated steps land within 1e-12
    EXPECT_EQ(timeName(3.0000000000001), "3");      // 1e-13 off
    EXPECT_EQ(timeName(12345.678), "12345.678");
    EXPECT_EQ(timeName(0.0025), "0.0025");
    EXPECT_EQ(timeName(1e-5), "1e-05");
    EXPECT_EQ(std::stod(timeName(0.123456789012)), 0.123456789012);
}

TEST_F(IoTest, ListTimeDirectoriesFiltersAndSorts) {
    auto makeTime = [&](const std::string& name, bool withState) {
        fs::create_directories(dir_ / name);
        if (withState) std::ofstream(dir_ / name / kStateFileName) << "x";
    };
    makeTime("0", true);
    makeTime("0.05", true);
    makeTime("1.5", true);
    makeTime("10", true);
    makeTime("0.1", false);      // no state file: an interrupted write
    makeTime("constant", true);  // not a number
    makeTime("system", false);
    makeTime("0.5x", true);      // partly numeric
    makeTime("inf", true);       // not finite
    makeTime("0x10", true);      // hex is not an OpenFOAM time
    std::ofstream(dir_ / "2") << "a file, not a directory";

    const auto times = listTimeDirectories(dir_);
    ASSERT_EQ(times.size(), 4u);
    EXPECT_EQ(times[0].time, 0.0);
    EXPECT_EQ(times[1].time, 0.05);
    EXPECT_EQ(times[2].time, 1.5);
    EXPECT_EQ(times[3].time, 10.0); // numeric, not lexicographic, order
    EXPECT_EQ(times[3].path, dir_ / "10");
    EXPECT_TRUE(listTimeDirectories(dir_ / "missing").empty());
}

TEST_F(IoTest, VtkSeriesDropsLaterEntriesOnRestart) {
    const fs::path f = dir_ / "VTK" / "case.vtk.series";
    {
        VtkSeries s(f);
        s.add("case_0.vtk", 0);
        s.add("case_1.vtk", 0.05);
        s.add("case_2.vtk", 0.1);
        s.add("case_3.vtk", 0.15);
    }
    const std::string first = slurp(f);
    EXPECT_NE(first.find("\"file-series-version\": \"1.0\""), std::string::npos);
    EXPECT_NE(first.find("{\"name\": \"case_3.vtk\", \"time\": 0.15}"), std::string::npos) << first;

    // A restart from t = 0.1 rewrites 0.1 and forgets 0.15.
    VtkSeries restarted(f);
    restarted.add("case_2b.vtk", 0.1 + 1e-13);
    const std::string second = slurp(f);
    EXPECT_NE(second.find("case_0.vtk"), std::string::npos);
    EXPECT_NE(second.find("case_1.vtk"), std::string::npos);
    EXPECT_EQ(second.find("\"case_2.vtk\""), std::string::npos);
    EXPECT_EQ(second.find("case_3.vtk"), std::string::npos);
    EXPECT_NE(second.find("case_2b.vtk"), std::string::npos);

    // The reloaded series keeps its entries and appends.
    VtkSeries again(f);
    again.add("case_4.vtk", 0.2);
    const std::string third = slurp(f);
    EXPECT_LT(third.find("case_1.vtk"), third.find("case_2b.vtk"));
    EXPECT_LT(third.find("case_2b.vtk"), third.find("case_4.vtk"));

    std::ofstream(f) << "{\"files\": [ {\"name\": \"a.vtk\" ";
    EXPECT_THROW(VtkSeries{f}, InputError);
}

TEST_F(IoTest, AtomicWriteKeepsOldFileWhenWriterThrows) {
    const fs::path f = dir_ / "sub" / "data.txt"; // the parent is created
    writeFileAtomically(f, [](std::ostream& os) { os << "old contents\n"; }, false);
    EXPECT_EQ(slurp(f), "old contents\n");

    EXPECT_THROW(writeFileAtomically(f,
                                     [](std::ostream& os) {
                                         os << "half of the new";
                                         throw std::runtime_error("writer failed");
                                     }),
                 std::runtime_error);
    EXPECT_EQ(slurp(f), "old contents\n");
    for (const auto& e : fs::directory_iterator(dir_ / "sub"))
        EXPECT_EQ(e.path().filename(), "data.txt") << "temporary left behind: " << e.path();

    // A parent that is a file cannot be created: sph::Error naming the target.
    std::ofstream(dir_ / "blocker") << "x";
    try {
        writeFileAtomically(dir_ / "blocker" / "x.txt", [](std::ostream& os) { os << "y"; });
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot write " + (dir_ / "blocker" / "x.txt").string()),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(IoTest, VtkAsciiLayout) {
    ParticleSet<2> ps;
    ps.resize(2);
    ps.x[0] = {0.5, 1.5};
    ps.x[1] = {0.25, 0.75};
    ps.v[0] = {1, 2};
    ps.v[1] = {-1, 0};
    ps.rho = {1000, 1010};
    ps.e = {0, 0};
    ps.m = {1, 1};
    ps.kind = {ParticleKind::fluid, ParticleKind::boundary};
    ps.id = {7, 8};
    const TaitParams<double> eos{1000, 1e5, 7, 26.5};
    const fs::path f = dir_ / "a.vtk";
    writeVtk<2>(f, ps, eos, WriteFormat::ascii, 0.05);
    const std::string s = slurp(f);
    EXPECT_EQ(s.rfind("# vtk DataFile Version 3.0\nsphFoam time=0.05", 0), 0u) << s;
    for (const char* want : {"ASCII\nDATASET POLYDATA\nPOINTS 2 float\n0.5 0.25 0\n1.5 0.75 0\n",
                             "VERTICES 2 4\n1 0\n1 1\n", "POINT_DATA 2\nVECTORS velocity float\n1 -1 0\n",
                             "SCALARS pressure float 1\nLOOKUP_TABLE default\n0\n",
                             "SCALARS type int 1\nLOOKUP_TABLE default\n0\n1\n",
                             "SCALARS id int 1\nLOOKUP_TABLE default\n7\n8\n"})
        EXPECT_NE(s.find(want), std::string::npos) << want;

    ps.id[1] = std::int64_t(1) << 40;
    EXPECT_THROW(writeVtk<2>(f, ps, eos, WriteFormat::binary, 0.1), Error);
}
