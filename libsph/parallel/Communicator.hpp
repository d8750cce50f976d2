#pragma once
// The MPI operations of the domain decomposition behind a small interface, so that only Communicator.cpp
// includes <mpi.h> and the decomposition code stays plain C++. Every call is collective over MPI_COMM_WORLD
// unless said otherwise. Records (trivially copyable structs) travel as bytes: the ranks of one run are the
// same program on one kind of machine.
#include "core/Error.hpp"
#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace sph {

// MPI_Init_thread (funneled: only the main thread calls MPI; OpenMP threads compute) for the lifetime of the
// object, MPI_Finalize after. Nothing is done when MPI is already initialised (the MPI test main does it).
class MpiSession {
  public:
    MpiSession();
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

  private:
    bool owns_ = false;
};

// Ends every rank at once with exit code 1 (MPI_Abort): for an error only some ranks saw, where the others
// would wait in a collective forever.
[[noreturn]] void abortAllRanks(int code);

class Communicator {
  public:
    Communicator(); // MPI_COMM_WORLD; MPI must be initialised
    int rank() const { return rank_; }
    int size() const { return size_; }
    // This rank's index among the ranks on its node (MPI_COMM_TYPE_SHARED): which GPU it takes. Collective.
    int localRank() const;

    double min(double x) const;
    double max(double x) const;
    long long sum(long long x) const;
    void sumInPlace(double* x, int n) const;
    void sumInPlace(long long* x, int n) const;
    void minInPlace(double* x, int n) const;
    void maxInPlace(double* x, int n) const;
    std::vector<double> allgather(double x) const; // one value per rank, in rank order
    std::vector<long long> allgather(long long x) const;
    void broadcast(std::string& s, int root) const;

    // sendTo[k] goes to rank k (sendTo[rank()] is delivered to this rank too); returns what every rank sent
    // here, in rank order.
    template <class T> std::vector<T> exchange(const std::vector<std::vector<T>>& sendTo) const {
        static_assert(std::is_trivially_copyable_v<T>);
        std::vector<long long> counts(size_);
        std::vector<unsigned char> flat;
        for (int k = 0; k < size_; ++k)
            counts[k] = (long long)sendTo[k].size();
        std::size_t total = 0;
        for (const auto& v : sendTo)
            total += v.size();
        flat.resize(total * sizeof(T));
        std::size_t at = 0;
        for (const auto& v : sendTo) {
            if (!v.empty())
                std::memcpy(flat.data() + at, v.data(), v.size() * sizeof(T));
            at += v.size() * sizeof(T);
        }
        std::vector<unsigned char> in = exchangeRecords(flat.data(), counts, sizeof(T));
        std::vector<T> out(in.size() / sizeof(T));
        if (!out.empty())
            std::memcpy(out.data(), in.data(), in.size());
        return out;
    }

    // Every rank's records on rank 0, in rank order; other ranks get an empty vector.
    template <class T> std::vector<T> gatherToRoot(const std::vector<T>& mine) const {
        static_assert(std::is_trivially_copyable_v<T>);
        std::vector<unsigned char> in = gatherRecords(mine.data(), (long long)mine.size(), sizeof(T));
        std::vector<T> out(in.size() / sizeof(T));
        if (!out.empty())
            std::memcpy(out.data(), in.data(), in.size());
        return out;
    }

  private:
    std::vector<unsigned char> exchangeRecords(const void* send, const std::vector<long long>& counts,
                                               std::size_t recordBytes) const;
    std::vector<unsigned char> gatherRecords(const void* send, long long count,
                                             std::size_t recordBytes) const;
    int rank_ = 0, size_ = 1;
};

// An error every rank throws together (the same message), after which the ranks end normally; main prints it
// once, from rank 0.
class CollectiveError : public Error {
  public:
    explicit CollectiveError(const std::string& what) : Error(what) {}
};

// Runs f on every rank; if it throws on any, every rank throws CollectiveError with the message of the lowest
// failing rank, so that no rank is left waiting in a collective for one that gave up.
template <class F> void collectively(const Communicator& comm, F&& f) {
    std::string message;
    bool failed = false;
    try {
        f();
    } catch (const std::exception& e) {
        message = e.what();
        failed = true;
    }
    const double first = comm.min(failed ? double(comm.rank()) : 1e300);
    if (first < 1e300) {
        comm.broadcast(message, int(first));
        throw CollectiveError(message);
    }
}

} // namespace sph
