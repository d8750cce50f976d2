// Time directory names and discovery, following OpenFOAM's Time::timeName (general format, no trailing zeros).
#include "io/TimeDirectories.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>

namespace sph {

namespace {

std::string formatG(int precision, double t) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*g", precision, t);
    return buf;
}

// A name is a time only if it is entirely a plain decimal number: strtod alone would also accept leading
// blanks, hex ("0x1") and "inf"/"nan", none of which OpenFOAM would write.
bool parseTime(const std::string& s, double& t) {
    if (s.empty()) return false;
    for (char c : s)
        if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' ||
              c == 'E'))
            return false;
    char* end = nullptr;
    t = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(t);
}

} // namespace

std::string timeName(double t) {
    if (t == 0) return "0"; // also turns -0 into "0"
    const double tol = 1e-12 * std::max(1.0, std::fabs(t));
    int p = 1;
    std::string s;
    for (; p <= 15; ++p) {
        s = formatG(p, t);
        if (std::fabs(std::strtod(s.c_str(), nullptr) - t) <= tol) break;
    }
    if (p > 15) return formatG(17, t); // not representable to 1e-12 in 15 digits: exact round trip instead
    // %g switches to exponent notation once the decimal exponent reaches the precision ("1e+01" for 10 at
    // p = 1). OpenFOAM's default precision (6) writes "10", "100"; widen the precision to the number of
    // integer digits so whole seconds stay plain. Small times keep the exponent ("1e-05"), as in OpenFOAM.
    const auto ePos = s.find('e');
    if (ePos != std::string::npos) {
        const int exponent = std::atoi(s.c_str() + ePos + 1);
        if (exponent >= p && exponent < 15) s = formatG(exponent + 1, t);
    }
    return s;
}

std::vector<TimeDirectory> listTimeDirectories(const std::filesystem::path& caseDir) {
    namespace fs = std::filesystem;
    std::vector<TimeDirectory> out;
    std::error_code ec;
    for (fs::directory_iterator it(caseDir, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code ec2;
        if (!it->is_directory(ec2)) continue;
        double t = 0;
        if (!parseTime(it->path().filename().string(), t)) continue;
        // A directory without the state file is an interrupted write or a user's folder; skip it.
        if (!fs::is_regular_file(it->path() / kStateFileName, ec2)) continue;
        out.push_back({t, it->path()});
    }
    std::sort(out.begin(), out.end(), [](const TimeDirectory& a, const TimeDirectory& b) {
        return a.time < b.time || (a.time == b.time && a.path < b.path);
    });
    return out;
}

} // namespace sph
