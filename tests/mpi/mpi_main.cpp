// The main of sphMpiTests: every rank runs every test (the tests are collective); rank 0 prints gtest's
// report, the other ranks print only their failures, marked with the rank. The exit code is the worst of all
// ranks', so mpirun fails when any rank failed.
#include "parallel/Communicator.hpp"
#include <gtest/gtest.h>
#include <iostream>

namespace {

class RankFailurePrinter : public testing::EmptyTestEventListener {
  public:
    explicit RankFailurePrinter(int rank) : rank_(rank) {}
    void OnTestPartResult(const testing::TestPartResult& r) override {
        if (r.failed())
            std::cerr << "[rank " << rank_ << "] " << (r.file_name() ? r.file_name() : "?") << ":"
                      << r.line_number() << ": failure\n"
                      << r.summary() << std::endl;
    }

  private:
    int rank_;
};

} // namespace

int main(int argc, char** argv) {
    testing::InitGoogleTest(&argc, argv);
    sph::MpiSession session;
    const sph::Communicator comm;
    if (comm.rank() != 0) {
        auto& listeners = testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
        listeners.Append(new RankFailurePrinter(comm.rank()));
    }
    const int rc = RUN_ALL_TESTS();
    return int(comm.max(double(rc)));
}
