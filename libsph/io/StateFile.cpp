// The binary restart file. Layout (all little-endian, no padding):
//   header   "SPHFOAM\0" | u32 version (1 or 2) | u32 dimension D | u64 count N
//            TimeState: f64 time | i64 step | f64 deltaT
//            CaseMeta:  i32 dimension | f64 dx | f64 fluidHeight | f64 floorLevel
//                       | f64 domainMin[3] | f64 domainMax[3]
//   arrays   f64 x[0..D)[N] | f64 v[0..D)[N] | f64 rho[N] | f64 e[N] | f64 m[N] | u8 kind[N] | i64 id[N]
//   carried  version 2 only: u32 carried, 0 (nothing) or 1 (the leapfrog rates of the last evaluation);
//            for 1: f64 stableDeltaT | f64 dvdt[0..D)[N] | f64 xsph[0..D)[N] | f64 drhodt[N] | f64 dedt[N]
//   trailer  u64 FNV-1a-64 of every preceding byte | "SPHFEND\0"
// The size is fully determined by (version, D, N, carried), so truncation is detected before anything is
// parsed; the checksum catches bit rot and partial overwrites; the end marker catches a file that was
// appended to or cut at a boundary that happens to keep the size.
#include "io/StateFile.hpp"

#include "core/Error.hpp"
#include "io/AtomicFile.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace sph {

namespace {

constexpr std::array<char, 8> kMagic = {'S', 'P', 'H', 'F', 'O', 'A', 'M', '\0'};
constexpr std::array<char, 8> kEndMagic = {'S', 'P', 'H', 'F', 'E', 'N', 'D', '\0'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + (8 + 8 + 8) + (4 + 3 * 8 + 6 * 8); // 124
constexpr std::size_t kTrailerBytes = 8 + 8;

constexpr std::uint64_t bytesPerParticle(int d) {
    return std::uint64_t(16 * d + 3 * 8 + 1 + 8);
}
constexpr std::uint64_t carriedBytesPerParticle(int d) {
    return std::uint64_t(16 * d + 2 * 8);
}
constexpr std::uint32_t kCarriedNone = 0, kCarriedRates = 1;

// FNV-1a, 64 bit (Fowler, Noll, Vo; offset basis and prime from the IETF draft-eastlake-fnv).
struct Fnv1a {
    std::uint64_t h = 14695981039346656037ull;
    void update(const unsigned char* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            h ^= p[i];
            h *= 1099511628211ull;
        }
    }
};

template <class T> void storeLe(unsigned char* out, T v) {
    std::memcpy(out, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        std::reverse(out, out + sizeof(T));
}
template <class T> T loadLe(const unsigned char* in) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, in, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

// Buffers little-endian values, hashes them and writes them in 1 MiB chunks.
class LeWriter {
  public:
    explicit LeWriter(std::ostream& os) : os_(os), buf_(1 << 20) {}
    template <class T> void put(T v) {
        if (used_ + sizeof(T) > buf_.size())
            flush();
        storeLe(buf_.data() + used_, v);
        used_ += sizeof(T);
    }
    void putBytes(const char* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i)
            put(static_cast<unsigned char>(p[i]));
    }
    void flush() {
        hash_.update(buf_.data(), used_);
        os_.write(reinterpret_cast<const char*>(buf_.data()), std::streamsize(used_));
        used_ = 0;
    }
    std::uint64_t checksum() {
        flush();
        return hash_.h;
    }

  private:
    std::ostream& os_;
    std::vector<unsigned char> buf_;
    std::size_t used_ = 0;
    Fnv1a hash_;
};

// Sequential reader over a buffer whose size has already been validated.
struct LeReader {
    const unsigned char* p;
    template <class T> T get() {
        T v = loadLe<T>(p);
        p += sizeof(T);
        return v;
    }
};

InputError stateError(const std::string& file, const std::string& what) {
    return InputError(file, 0, "", what);
}
InputError stateError(const std::filesystem::path& file, const std::string& what) {
    return stateError(file.string(), what);
}

// Reads at most maxBytes from offset on; also returns the file's full size.
std::vector<unsigned char> readBytes(const std::filesystem::path& file, std::uint64_t offset,
                                     std::uint64_t maxBytes, std::uint64_t& fileSize) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        throw stateError(file, "state file not found");
    if (!std::filesystem::is_regular_file(file, ec))
        throw stateError(file, "not a regular file");
    fileSize = std::filesystem::file_size(file, ec);
    if (ec)
        throw stateError(file, "cannot read: " + ec.message());
    std::ifstream is(file, std::ios::binary);
    if (!is)
        throw stateError(file, std::string("cannot open: ") + std::strerror(errno));
    const std::uint64_t avail = fileSize > offset ? fileSize - offset : 0;
    std::vector<unsigned char> data(std::size_t(std::min(maxBytes, avail)));
    if (offset > 0)
        is.seekg(std::streamoff(offset));
    is.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size()));
    if (std::uint64_t(is.gcount()) != data.size())
        throw stateError(file, "read error");
    return data;
}

std::string truncated(std::uint64_t expected, std::uint64_t found) {
    return fmt::format("truncated: expected {} bytes, found {}", expected, found);
}

// Where the carried section starts: right after the particle arrays.
std::uint64_t carriedOffset(const StateHeader& h) {
    return kHeaderBytes + h.count * bytesPerParticle(h.dimension);
}

// Validates magic, version, dimension and the particle count (data: at least the header, if the file has it).
StateHeader parseHeader(const std::string& file, const unsigned char* data, std::size_t size,
                        std::uint64_t fileSize) {
    const std::size_t magicBytes = std::min<std::size_t>(size, kMagic.size());
    // (an empty file has no bytes to compare, and memcmp must not see its null data pointer)
    if (magicBytes > 0 && std::memcmp(data, kMagic.data(), magicBytes) != 0)
        throw stateError(file, "not an sphFoam state file");
    if (size < kHeaderBytes)
        throw stateError(file, truncated(kHeaderBytes, fileSize));

    LeReader r{data + kMagic.size()};
    StateHeader h;
    h.version = r.get<std::uint32_t>();
    if (h.version != 1 && h.version != kStateFileVersion)
        throw stateError(file,
                         fmt::format("unsupported state file version {} (this build reads versions 1 and {})",
                                     h.version, kStateFileVersion));
    const auto dim = r.get<std::uint32_t>();
    if (dim != 2 && dim != 3)
        throw stateError(file, fmt::format("invalid dimension {} in header", dim));
    h.dimension = int(dim);
    h.count = r.get<std::uint64_t>();
    h.time.time = r.get<double>();
    h.time.step = r.get<std::int64_t>();
    h.time.deltaT = r.get<double>();
    h.meta.dimension = r.get<std::int32_t>();
    h.meta.dx = r.get<double>();
    h.meta.fluidHeight = r.get<double>();
    h.meta.floorLevel = r.get<double>();
    for (auto& c : h.meta.domainMin)
        c = r.get<double>();
    for (auto& c : h.meta.domainMax)
        c = r.get<double>();
    if (h.meta.dimension != h.dimension)
        throw stateError(file, fmt::format("inconsistent header: dimension {} but case metadata says {}",
                                           h.dimension, h.meta.dimension));
    // the largest file N particles can make (with carried state) must fit in 64 bits
    const std::uint64_t perParticle = bytesPerParticle(h.dimension) + carriedBytesPerParticle(h.dimension);
    const std::uint64_t maxCount =
        (std::numeric_limits<std::uint64_t>::max() - kHeaderBytes - kTrailerBytes - 16) / perParticle;
    if (h.count > maxCount)
        throw stateError(file, fmt::format("invalid particle count {}", h.count));
    return h;
}

// Checks that the file size is what the header (and, version 2, the carried word) announces. word: the u32 at
// carriedOffset(h), or null where the file ends before it.
void checkSize(const std::string& file, StateHeader& h, const unsigned char* word, std::uint64_t fileSize) {
    std::uint64_t expected = carriedOffset(h) + kTrailerBytes;
    if (h.version >= 2) {
        expected += 4;
        if (!word)
            throw stateError(file, truncated(expected, fileSize));
        const auto carried = loadLe<std::uint32_t>(word);
        if (carried != kCarriedNone && carried != kCarriedRates)
            throw stateError(file, fmt::format("invalid carried-state kind {} (expected 0 or 1)", carried));
        h.hasCarried = carried == kCarriedRates;
        if (h.hasCarried)
            expected += 8 + h.count * carriedBytesPerParticle(h.dimension);
    }
    if (fileSize < expected)
        throw stateError(file, truncated(expected, fileSize));
    if (fileSize > expected)
        throw stateError(file, fmt::format("size mismatch: expected {} bytes for {} particles, found {}",
                                           expected, h.count, fileSize));
}

// The carried word of a file already validated up to the header, if the data reaches it.
const unsigned char* carriedWord(const StateHeader& h, const unsigned char* data, std::size_t size) {
    const std::uint64_t at = carriedOffset(h);
    return h.version >= 2 && size >= 4 && at <= size - 4 ? data + at : nullptr;
}

} // namespace

template <int D>
void writeState(const std::filesystem::path& file, const ParticleSet<D>& ps, const TimeState& ts,
                const CaseMeta& meta, const CarriedState<D>* carried) {
    const std::size_t n = ps.size();
    bool consistent = ps.e.size() == n && ps.m.size() == n && ps.kind.size() == n && ps.id.size() == n;
    for (int k = 0; k < D; ++k)
        consistent = consistent && ps.x[k].size() == n && ps.v[k].size() == n;
    if (!consistent)
        throw Error("cannot write " + file.string() + ": particle arrays have different sizes");
    if (meta.dimension != D)
        throw Error(fmt::format("cannot write {}: case metadata says {}D for a {}D particle set",
                                file.string(), meta.dimension, D));
    const bool withCarried = carried && !carried->empty();
    if (withCarried) {
        bool ok = carried->dedt.size() == n && carried->drhodt.size() == n;
        for (int k = 0; k < D; ++k)
            ok = ok && carried->dvdt[k].size() == n && carried->xsph[k].size() == n;
        if (!ok)
            throw Error("cannot write " + file.string() + ": carried state does not match the particle set");
    }

    writeFileAtomically(file, [&](std::ostream& os) {
        LeWriter w(os);
        w.putBytes(kMagic.data(), kMagic.size());
        w.put<std::uint32_t>(kStateFileVersion);
        w.put<std::uint32_t>(D);
        w.put<std::uint64_t>(n);
        w.put(ts.time);
        w.put<std::int64_t>(ts.step);
        w.put(ts.deltaT);
        w.put<std::int32_t>(meta.dimension);
        w.put(meta.dx);
        w.put(meta.fluidHeight);
        w.put(meta.floorLevel);
        for (double c : meta.domainMin)
            w.put(c);
        for (double c : meta.domainMax)
            w.put(c);
        for (int k = 0; k < D; ++k)
            for (double c : ps.x[k])
                w.put(c);
        for (int k = 0; k < D; ++k)
            for (double c : ps.v[k])
                w.put(c);
        for (double c : ps.rho)
            w.put(c);
        for (double c : ps.e)
            w.put(c);
        for (double c : ps.m)
            w.put(c);
        for (ParticleKind c : ps.kind)
            w.put(static_cast<std::uint8_t>(c));
        for (std::int64_t c : ps.id)
            w.put(c);
        w.put<std::uint32_t>(withCarried ? kCarriedRates : kCarriedNone);
        if (withCarried) {
            w.put(carried->stableDeltaT);
            for (int k = 0; k < D; ++k)
                for (double c : carried->dvdt[k])
                    w.put(c);
            for (int k = 0; k < D; ++k)
                for (double c : carried->xsph[k])
                    w.put(c);
            for (double c : carried->drhodt)
                w.put(c);
            for (double c : carried->dedt)
                w.put(c);
        }
        const std::uint64_t sum = w.checksum();
        unsigned char trailer[kTrailerBytes];
        storeLe(trailer, sum);
        std::memcpy(trailer + 8, kEndMagic.data(), kEndMagic.size());
        os.write(reinterpret_cast<const char*>(trailer), sizeof(trailer));
    });
}

StateHeader readStateHeader(const std::filesystem::path& file) {
    std::uint64_t fileSize = 0;
    const auto data = readBytes(file, 0, kHeaderBytes, fileSize);
    StateHeader h = parseHeader(file.string(), data.data(), data.size(), fileSize);
    std::vector<unsigned char> word;
    if (h.version >= 2)
        word = readBytes(file, carriedOffset(h), 4, fileSize);
    checkSize(file.string(), h, word.size() == 4 ? word.data() : nullptr, fileSize);
    return h;
}

template <int D>
void parseState(const std::string& file, const unsigned char* data, std::size_t size, ParticleSet<D>& ps,
                TimeState& ts, CaseMeta& meta, CarriedState<D>* carried) {
    StateHeader h = parseHeader(file, data, size, size);
    if (h.dimension != D)
        throw stateError(file, fmt::format("state is {}D but the case is {}D", h.dimension, D));
    checkSize(file, h, carriedWord(h, data, size), size);

    const std::size_t body = size - kTrailerBytes;
    Fnv1a hash;
    hash.update(data, body);
    const auto stored = loadLe<std::uint64_t>(data + body);
    if (stored != hash.h)
        throw stateError(file,
                         fmt::format("checksum mismatch (file corrupted): stored {:#018x}, computed {:#018x}",
                                     stored, hash.h));
    if (std::memcmp(data + body + 8, kEndMagic.data(), kEndMagic.size()) != 0)
        throw stateError(file, "end marker missing (file corrupted)");

    const std::size_t n = std::size_t(h.count);
    ParticleSet<D> in;
    in.resize(n);
    LeReader r{data + kHeaderBytes};
    for (int k = 0; k < D; ++k)
        for (auto& c : in.x[k])
            c = r.get<double>();
    for (int k = 0; k < D; ++k)
        for (auto& c : in.v[k])
            c = r.get<double>();
    for (auto& c : in.rho)
        c = r.get<double>();
    for (auto& c : in.e)
        c = r.get<double>();
    for (auto& c : in.m)
        c = r.get<double>();
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = r.get<std::uint8_t>();
        if (k > std::uint8_t(ParticleKind::boundary))
            throw stateError(file, fmt::format("invalid particle kind {} at index {}", int(k), i));
        in.kind[i] = ParticleKind(k);
    }
    for (auto& c : in.id)
        c = r.get<std::int64_t>();
    CarriedState<D> c;
    if (h.version >= 2)
        r.get<std::uint32_t>(); // the carried kind, checked by checkSize
    if (h.hasCarried) {
        c.stableDeltaT = r.get<double>();
        if (!(c.stableDeltaT > 0) || !std::isfinite(c.stableDeltaT))
            throw stateError(file, fmt::format("invalid carried stable time step {}", c.stableDeltaT));
        c.resize(n);
        for (int k = 0; k < D; ++k)
            for (auto& x : c.dvdt[k])
                x = r.get<double>();
        for (int k = 0; k < D; ++k)
            for (auto& x : c.xsph[k])
                x = r.get<double>();
        for (auto& x : c.drhodt)
            x = r.get<double>();
        for (auto& x : c.dedt)
            x = r.get<double>();
    }

    // Only touch the outputs once everything was read and validated.
    ps = std::move(in);
    ts = h.time;
    meta = h.meta;
    if (carried)
        *carried = std::move(c);
}

template <int D>
void readState(const std::filesystem::path& file, ParticleSet<D>& ps, TimeState& ts, CaseMeta& meta,
               CarriedState<D>* carried) {
    // The header first: a huge foreign file or one of the wrong dimension is rejected without reading it.
    const StateHeader h = readStateHeader(file);
    if (h.dimension != D)
        throw stateError(file, fmt::format("state is {}D but the case is {}D", h.dimension, D));
    std::uint64_t fileSize = 0;
    const auto data = readBytes(file, 0, std::numeric_limits<std::uint64_t>::max(), fileSize);
    parseState<D>(file.string(), data.data(), data.size(), ps, ts, meta,
                  carried); // the file may have changed
}

template void writeState<2>(const std::filesystem::path&, const ParticleSet<2>&, const TimeState&,
                            const CaseMeta&, const CarriedState<2>*);
template void writeState<3>(const std::filesystem::path&, const ParticleSet<3>&, const TimeState&,
                            const CaseMeta&, const CarriedState<3>*);
template void readState<2>(const std::filesystem::path&, ParticleSet<2>&, TimeState&, CaseMeta&,
                           CarriedState<2>*);
template void readState<3>(const std::filesystem::path&, ParticleSet<3>&, TimeState&, CaseMeta&,
                           CarriedState<3>*);
template void parseState<2>(const std::string&, const unsigned char*, std::size_t, ParticleSet<2>&,
                            TimeState&, CaseMeta&, CarriedState<2>*);
template void parseState<3>(const std::string&, const unsigned char*, std::size_t, ParticleSet<3>&,
                            TimeState&, CaseMeta&, CarriedState<3>*);

} // namespace sph
