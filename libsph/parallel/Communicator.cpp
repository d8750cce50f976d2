#include "parallel/Communicator.hpp"
#include "core/Error.hpp"
#include <climits>
#include <fmt/format.h>
#include <mpi.h>

namespace sph {

namespace {

void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS)
        throw Error(fmt::format("MPI: {} failed (error code {})", what, rc));
}

// A contiguous type of recordBytes bytes, so counts and displacements are in records and stay within an
// int up to 2^31 records, not 2^31 bytes.
struct RecordType {
    MPI_Datatype type;
    explicit RecordType(std::size_t bytes) {
        check(MPI_Type_contiguous(int(bytes), MPI_BYTE, &type), "MPI_Type_contiguous");
        check(MPI_Type_commit(&type), "MPI_Type_commit");
    }
    ~RecordType() { MPI_Type_free(&type); }
};

int toInt(long long n, const char* what) {
    if (n < 0 || n > INT_MAX)
        throw Error(fmt::format("MPI: {} of {} records exceeds the MPI count limit", what, n));
    return int(n);
}

} // namespace

MpiSession::MpiSession() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised)
        return;
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    owns_ = true;
}

MpiSession::~MpiSession() {
    if (owns_)
        MPI_Finalize();
}

void abortAllRanks(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort(); // MPI_Abort does not return; this keeps [[noreturn]] honest
}

Communicator::Communicator() {
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

int Communicator::localRank() const {
    MPI_Comm node;
    check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node),
          "MPI_Comm_split_type");
    int r = 0;
    MPI_Comm_rank(node, &r);
    MPI_Comm_free(&node);
    return r;
}

double Communicator::min(double x) const {
    minInPlace(&x, 1);
    return x;
}
double Communicator::max(double x) const {
    maxInPlace(&x, 1);
    return x;
}
long long Communicator::sum(long long x) const {
    sumInPlace(&x, 1);
    return x;
}
void Communicator::sumInPlace(double* x, int n) const {
    check(MPI_Allreduce(MPI_IN_PLACE, x, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
}
void Communicator::sumInPlace(long long* x, int n) const {
    check(MPI_Allreduce(MPI_IN_PLACE, x, n, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce");
}
void Communicator::minInPlace(double* x, int n) const {
    check(MPI_Allreduce(MPI_IN_PLACE, x, n, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
}
void Communicator::maxInPlace(double* x, int n) const {
    check(MPI_Allreduce(MPI_IN_PLACE, x, n, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
}

std::vector<double> Communicator::allgather(double x) const {
    std::vector<double> out(size_);
    check(MPI_Allgather(&x, 1, MPI_DOUBLE, out.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD), "MPI_Allgather");
    return out;
}
std::vector<long long> Communicator::allgather(long long x) const {
    std::vector<long long> out(size_);
    check(MPI_Allgather(&x, 1, MPI_LONG_LONG, out.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD), "MPI_Allgather");
    return out;
}

void Communicator::broadcast(std::string& s, int root) const {
    long long n = (long long)s.size();
    check(MPI_Bcast(&n, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD), "MPI_Bcast");
    s.resize(std::size_t(n));
    check(MPI_Bcast(s.data(), toInt(n, "broadcast"), MPI_CHAR, root, MPI_COMM_WORLD), "MPI_Bcast");
}

std::vector<unsigned char> Communicator::exchangeRecords(const void* send,
                                                         const std::vector<long long>& counts,
                                                         std::size_t recordBytes) const {
    std::vector<int> sendCounts(size_), recvCounts(size_), sendDispl(size_), recvDispl(size_);
    for (int k = 0; k < size_; ++k)
        sendCounts[k] = toInt(counts[k], "a send");
    check(MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT, MPI_COMM_WORLD),
          "MPI_Alltoall");
    long long sendTotal = 0, recvTotal = 0;
    for (int k = 0; k < size_; ++k) {
        sendDispl[k] = toInt(sendTotal, "a send");
        recvDispl[k] = toInt(recvTotal, "a receive");
        sendTotal += sendCounts[k];
        recvTotal += recvCounts[k];
    }
    std::vector<unsigned char> in(std::size_t(recvTotal) * recordBytes);
    RecordType t(recordBytes);
    check(MPI_Alltoallv(send, sendCounts.data(), sendDispl.data(), t.type, in.data(), recvCounts.data(),
                        recvDispl.data(), t.type, MPI_COMM_WORLD),
          "MPI_Alltoallv");
    return in;
}

std::vector<unsigned char> Communicator::gatherRecords(const void* send, long long count,
                                                       std::size_t recordBytes) const {
    int mine = toInt(count, "a gather");
    std::vector<int> counts(size_), displ(size_);
    check(MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    long long total = 0;
    if (rank_ == 0)
        for (int k = 0; k < size_; ++k) {
            displ[k] = toInt(total, "a gather");
            total += counts[k];
        }
    std::vector<unsigned char> in(std::size_t(total) * recordBytes);
    RecordType t(recordBytes);
    check(MPI_Gatherv(send, mine, t.type, in.data(), counts.data(), displ.data(), t.type, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    return in;
}

} // namespace sph
