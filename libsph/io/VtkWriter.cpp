// Legacy VTK particle files and the ParaView file-series index.
// Format reference: "VTK File Formats", Kitware, VTK User's Guide 11th ed., ch. 19 (legacy format, version 3.0):
// binary data follows the keyword line immediately, big-endian, and a newline ends each binary block.
#include "io/VtkWriter.hpp"

#include "core/Error.hpp"
#include "io/AtomicFile.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <type_traits>

namespace sph {

namespace {

// Collects one data block either as big-endian binary or as ascii text.
class VtkBlock {
  public:
    explicit VtkBlock(bool binary) : binary_(binary) {}
    template <class T> void value(T v) {
        static_assert(sizeof(T) == 4, "legacy VTK float and int are 32 bit");
        if (binary_) {
            unsigned char b[4];
            std::memcpy(b, &v, 4);
            if constexpr (std::endian::native == std::endian::little) std::reverse(b, b + 4);
            buf_.append(reinterpret_cast<const char*>(b), 4);
        } else {
            // fmt's shortest round-trip form: a float read back is bit-identical to the one written.
            if constexpr (std::is_floating_point_v<T>) v += T(0); // -0 -> 0, so ascii shows "0"
            fmt::format_to(std::back_inserter(buf_), "{}{}", sep_, v);
            sep_ = " ";
        }
    }
    void endTuple() {
        if (!binary_) buf_ += '\n';
        sep_ = "";
    }
    void writeTo(std::ostream& os) {
        if (binary_) buf_ += '\n';
        os.write(buf_.data(), std::streamsize(buf_.size()));
        buf_.clear();
    }

  private:
    bool binary_;
    std::string buf_;
    const char* sep_ = "";
};

} // namespace

template <int D>
void writeVtk(const std::filesystem::path& file, const ParticleSet<D>& ps, const TaitParams<double>& eos,
              WriteFormat format, double time) {
    const std::size_t n = ps.size();
    // VERTICES needs 2n as a 32-bit int; ids go into an int array.
    if (n > std::size_t(std::numeric_limits<std::int32_t>::max() / 2))
        throw Error(fmt::format("cannot write {}: {} particles exceed the legacy VTK 32-bit limit", file.string(), n));
    for (std::int64_t id : ps.id)
        if (id < std::numeric_limits<std::int32_t>::min() || id > std::numeric_limits<std::int32_t>::max())
            throw Error(fmt::format("cannot write {}: particle id {} does not fit the 32-bit VTK id array",
                                    file.string(), id));
    const bool binary = format == WriteFormat::binary;

    writeFileAtomically(file, [&](std::ostream& os) {
        os << "# vtk DataFile Version 3.0\n"
           << fmt::format("sphFoam time={} dimension={} particles={}\n", time, D, n)
           << (binary ? "BINARY\n" : "ASCII\n") << "DATASET POLYDATA\n";
        VtkBlock b(binary);

        os << "POINTS " << n << " float\n";
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) b.value(k < D ? float(ps.x[k][i]) : 0.0f);
            b.endTuple();
        }
        b.writeTo(os);

        // One vertex cell per particle so that ParaView renders points without a glyph filter.
        os << "VERTICES " << n << ' ' << 2 * n << '\n';
        for (std::size_t i = 0; i < n; ++i) {
            b.value(std::int32_t(1));
            b.value(std::int32_t(i));
            b.endTuple();
        }
        b.writeTo(os);

        os << "POINT_DATA " << n << '\n' << "VECTORS velocity float\n";
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) b.value(k < D ? float(ps.v[k][i]) : 0.0f);
            b.endTuple();
        }
        b.writeTo(os);

        auto scalars = [&](const char* name, const char* type, auto&& valueOf) {
            os << "SCALARS " << name << ' ' << type << " 1\nLOOKUP_TABLE default\n";
            for (std::size_t i = 0; i < n; ++i) {
                b.value(valueOf(i));
                b.endTuple();
            }
            b.writeTo(os);
        };
        scalars("density", "float", [&](std::size_t i) { return float(ps.rho[i]); });
        scalars("pressure", "float", [&](std::size_t i) { return float(taitPressure(eos, ps.rho[i])); });
        scalars("internalEnergy", "float", [&](std::size_t i) { return float(ps.e[i]); });
        scalars("type", "int", [&](std::size_t i) { return std::int32_t(ps.kind[i]); });
        scalars("id", "int", [&](std::size_t i) { return std::int32_t(ps.id[i]); });
    });
}

template void writeVtk<2>(const std::filesystem::path&, const ParticleSet<2>&, const TaitParams<double>&,
                          WriteFormat, double);
template void writeVtk<3>(const std::filesystem::path&, const ParticleSet<3>&, const TaitParams<double>&,
                          WriteFormat, double);

// ---------------------------------------------------------------------------------------------------------
// .vtk.series: {"file-series-version": "1.0", "files": [{"name": "...", "time": t}, ...]}, the format
// ParaView 5.5+ reads (ParaView Guide, "File series"). The parser below accepts general JSON objects, arrays,
// strings and numbers, but only interprets the members this writer produces.

namespace {

// Out of line: GCC 12 inlines InputError's message concatenation and then warns -Wrestrict on it (a known
// false positive, GCC bug 105329); one non-inlined construction site keeps the build warning-free.
[[noreturn, gnu::noinline]] void throwSeriesError(const std::string& file, const std::string& what) {
    throw InputError(file, 0, "", what);
}

class SeriesParser {
  public:
    SeriesParser(const std::string& text, const std::string& file) : s_(text), file_(file) {}

    std::vector<std::pair<std::string, double>> parse() {
        std::vector<std::pair<std::string, double>> entries;
        expect('{');
        if (!tryConsume('}')) {
            do {
                std::string key = string();
                expect(':');
                if (key == "files") files(entries);
                else skipValue();
            } while (tryConsume(','));
            expect('}');
        }
        ws();
        if (pos_ != s_.size()) fail("unexpected text after the top-level object");
        return entries;
    }

  private:
    void files(std::vector<std::pair<std::string, double>>& entries) {
        expect('[');
        if (tryConsume(']')) return;
        do {
            std::string name;
            double time = 0;
            bool haveName = false, haveTime = false;
            expect('{');
            if (!tryConsume('}')) {
                do {
                    std::string key = string();
                    expect(':');
                    if (key == "name") name = string(), haveName = true;
                    else if (key == "time") time = number(), haveTime = true;
                    else skipValue();
                } while (tryConsume(','));
                expect('}');
            }
            if (!haveName || !haveTime) fail("an entry of \"files\" lacks \"name\" or \"time\"");
            entries.emplace_back(name, time);
        } while (tryConsume(','));
        expect(']');
    }

    void skipValue() {
        ws();
        if (pos_ >= s_.size()) fail("unexpected end of file");
        const char c = s_[pos_];
        if (c == '"') string();
        else if (c == '{' || c == '[') {
            const char close = c == '{' ? '}' : ']';
            ++pos_;
            if (tryConsume(close)) return;
            do {
                if (c == '{') {
                    string();
                    expect(':');
                }
                skipValue();
            } while (tryConsume(','));
            expect(close);
        } else if (s_.compare(pos_, 4, "true") == 0 || s_.compare(pos_, 4, "null") == 0) pos_ += 4;
        else if (s_.compare(pos_, 5, "false") == 0) pos_ += 5;
        else number();
    }

    std::string string() {
        expect('"');
        std::string out;
        while (pos_ < s_.size() && s_[pos_] != '"') {
            char c = s_[pos_++];
            if (c == '\\') {
                if (pos_ >= s_.size()) break;
                char e = s_[pos_++];
                switch (e) {
                case 'n': out += '\n'; break;
                case 't': out += '\t'; break;
                case 'r': out += '\r'; break;
                case 'b': out += '\b'; break;
                case 'f': out += '\f'; break;
                case 'u': // only the control characters our writer escapes (\u00XX)
                    if (pos_ + 4 > s_.size()) fail("bad \\u escape");
                    out += char(std::strtol(s_.substr(pos_, 4).c_str(), nullptr, 16));
                    pos_ += 4;
                    break;
                default: out += e; // \" \\ \/
                }
            } else out += c;
        }
        if (pos_ >= s_.size()) fail("unterminated string");
        ++pos_;
        return out;
    }

    double number() {
        ws();
        const char* begin = s_.c_str() + pos_;
        char* end = nullptr;
        double v = std::strtod(begin, &end);
        if (end == begin) fail("expected a number");
        pos_ += std::size_t(end - begin);
        return v;
    }

    void ws() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    bool tryConsume(char c) {
        ws();
        if (pos_ < s_.size() && s_[pos_] == c) {
            ++pos_;
            return true;
        }
        return false;
    }
    void expect(char c) {
        if (!tryConsume(c)) fail(fmt::format("expected '{}'", c));
    }
    [[noreturn]] void fail(const std::string& what) {
        throwSeriesError(file_,
                         fmt::format("malformed file series at byte {}: {} (delete the file to start a new series)",
                                     pos_, what));
    }

    const std::string& s_;
    std::string file_;
    std::size_t pos_ = 0;
};

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') (out += '\\') += c;
        else if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", int(c));
        else out += c;
    }
    return out + '"';
}

} // namespace

VtkSeries::VtkSeries(std::filesystem::path seriesFile) : path_(std::move(seriesFile)) {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) return;
    std::ifstream is(path_, std::ios::binary);
    if (!is) throwSeriesError(path_.string(), "cannot open file series");
    std::stringstream ss;
    ss << is.rdbuf();
    entries_ = SeriesParser(ss.str(), path_.string()).parse();
}

void VtkSeries::add(const std::string& fileName, double time) {
    // A restart from an earlier time overwrites the later history; the tolerance absorbs write-time rounding
    // so re-adding the same time replaces rather than duplicates it.
    std::erase_if(entries_, [&](const auto& e) { return e.second >= time - 1e-12; });
    entries_.emplace_back(fileName, time);
    write();
}

void VtkSeries::write() const {
    writeFileAtomically(path_, [&](std::ostream& os) {
        os << "{\n  \"file-series-version\": \"1.0\",\n  \"files\": [\n";
        for (std::size_t i = 0; i < entries_.size(); ++i)
            os << fmt::format("    {{\"name\": {}, \"time\": {}}}{}\n", jsonString(entries_[i].first),
                              entries_[i].second, i + 1 < entries_.size() ? "," : "");
        os << "  ]\n}\n";
    });
}

} // namespace sph
