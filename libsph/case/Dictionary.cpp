#include "case/Dictionary.hpp"
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

namespace sph {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string_view s) {
    std::string r(s);
    for (char& c : r)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return r;
}

// What a non-scalar (or empty) value is, for "expected a number, got ..." messages.
std::string describeValue(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull())
        return "nothing";
    if (n.IsSequence())
        return "a list";
    if (n.IsMap())
        return "a mapping";
    return "'" + n.Scalar() + "'";
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v)
        s += (s.empty() ? "" : ", ") + x;
    return s;
}

enum class NumberText { ok, notNumber, notFinite, outOfRange };

// Strict: the whole scalar must be a decimal number. Hex, trailing text and YAML's .inf/.nan are refused, the
// last with their own message because NaN and Inf poison a run silently rather than failing it.
NumberText parseNumber(const std::string& s, double& x) {
    const std::string l = lower(s);
    for (const char* special : {".inf", "+.inf", "-.inf", ".nan"})
        if (l == special)
            return NumberText::notFinite;
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') {
        ++b;
        if (b != e && (*b == '-' || *b == '+'))
            return NumberText::notNumber;
    }
    auto [p, ec] = std::from_chars(b, e, x, std::chars_format::general);
    if (ec == std::errc::result_out_of_range)
        return NumberText::outOfRange;
    if (ec != std::errc() || p != e)
        return NumberText::notNumber;
    if (!std::isfinite(x))
        return NumberText::notFinite;
    return NumberText::ok;
}

} // namespace

bool Range::contains(double x) const {
    if (hasLo && (loOpen ? !(x > lo) : !(x >= lo)))
        return false;
    if (hasHi && (hiOpen ? !(x < hi) : !(x <= hi)))
        return false;
    return true;
}

std::string Range::describe() const {
    if (hasLo && hasHi)
        return fmt::format("in {}{}, {}{}", loOpen ? "(" : "[", formatNumber(lo), formatNumber(hi),
                           hiOpen ? ")" : "]");
    if (hasLo)
        return (loOpen ? "> " : ">= ") + formatNumber(lo);
    if (hasHi)
        return (hiOpen ? "< " : "<= ") + formatNumber(hi);
    return "a number";
}

std::string formatNumber(double x) {
    return fmt::format("{}", x);
}

int editDistance(std::string_view a0, std::string_view b0) {
    const std::string a = lower(a0), b = lower(b0);
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = static_cast<int>(i);
    for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = static_cast<int>(j);
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string nearestKey(std::string_view key, const std::vector<std::string>& candidates) {
    std::string best;
    int bestD = 1 << 30;
    for (const auto& c : candidates) {
        const int d = editDistance(key, c);
        // Short names tolerate one slip, longer ones more; never suggest a name that shares nothing with key.
        const int len = static_cast<int>(std::max(key.size(), c.size()));
        const int allowed = len <= 3 ? 1 : (len <= 6 ? 2 : 3);
        if (d <= allowed && d < len && d < bestD) {
            best = c;
            bestD = d;
        }
    }
    return best;
}

Dictionary::Dictionary(std::string file, YAML::Node map, int line, std::string prefix)
    : file_(std::move(file)), line_(line), prefix_(std::move(prefix)) {
    if (!map.IsDefined() || map.IsNull())
        return;
    if (!map.IsMap())
        throw errorAt(lineOf(map, line_), "", "expected 'key: value' entries");
    for (auto it = map.begin(); it != map.end(); ++it) {
        const int keyLine = lineOf(it->first, line_);
        if (!it->first.IsScalar())
            throw errorAt(keyLine, "", "keys must be plain names");
        if (const Entry* dup = entry(it->first.Scalar()))
            throw errorAt(keyLine, it->first.Scalar(),
                          "duplicate key (first given on line " + std::to_string(dup->line) + ")");
        entries_.push_back({it->first.Scalar(), keyLine, it->second});
    }
}

int Dictionary::lineOf(const YAML::Node& node, int fallback) {
    try {
        const YAML::Mark m = node.Mark();
        return m.line >= 0 ? m.line + 1 : fallback;
    } catch (const YAML::Exception&) {
        return fallback;
    }
}

int Dictionary::lineOf(const std::string& key) const {
    const Entry* e = entry(key);
    return e ? e->line : line_;
}

InputError Dictionary::errorAt(int line, const std::string& key, const std::string& what) const {
    std::string full = prefix_ + key;
    if (key.empty() && !full.empty() && full.back() == '.')
        full.pop_back();
    return InputError(file_, line, full, what);
}

InputError Dictionary::error(const std::string& key, const std::string& what) const {
    return errorAt(lineOf(key), key, what);
}

const Dictionary::Entry* Dictionary::entry(const std::string& key) const {
    for (const auto& e : entries_)
        if (e.key == key)
            return &e;
    return nullptr;
}

void Dictionary::allowKeys(std::initializer_list<std::string_view> keys) {
    for (std::string_view k : keys) {
        declared_.emplace(k);
        if (std::find(known_.begin(), known_.end(), k) == known_.end())
            known_.emplace_back(k);
    }
    for (const auto& e : entries_)
        if (!declared_.count(e.key))
            throw unknownKey(e);
}

bool Dictionary::has(const std::string& key) {
    if (std::find(known_.begin(), known_.end(), key) == known_.end())
        known_.push_back(key);
    return entry(key) != nullptr;
}

const Dictionary::Entry& Dictionary::required(const std::string& key) {
    if (!has(key))
        throw errorAt(line_, key, "missing required key");
    consumed_.insert(key);
    return *entry(key);
}

YAML::Node Dictionary::value(const std::string& key) {
    return required(key).value;
}

std::optional<YAML::Node> Dictionary::find(const std::string& key) {
    if (!has(key))
        return std::nullopt;
    return value(key);
}

std::string Dictionary::scalarText(const Entry& e, const char* expected) const {
    if (!e.value.IsScalar())
        throw errorAt(e.line, e.key, std::string("expected ") + expected + ", got " + describeValue(e.value));
    return e.value.Scalar();
}

double Dictionary::toNumber(const YAML::Node& node, const std::string& key, int line) const {
    if (!node.IsScalar())
        throw errorAt(line, key, "expected a number, got " + describeValue(node));
    double x = 0;
    switch (parseNumber(node.Scalar(), x)) {
    case NumberText::ok:
        return x;
    case NumberText::notNumber:
        throw errorAt(line, key, "expected a number, got '" + node.Scalar() + "'");
    case NumberText::outOfRange:
        throw errorAt(line, key, "number out of range of a double, got '" + node.Scalar() + "'");
    case NumberText::notFinite:
        break;
    }
    throw errorAt(line, key,
                  "must be a finite number (NaN and Inf are not allowed), got '" + node.Scalar() + "'");
}

double Dictionary::checked(const Entry& e, double x, Range range) const {
    if (!range.contains(x))
        throw errorAt(e.line, e.key, "must be " + range.describe() + ", got " + formatNumber(x));
    return x;
}

double Dictionary::number(const std::string& key, Range range) {
    const Entry& e = required(key);
    return checked(e, toNumber(e.value, e.key, e.line), range);
}

double Dictionary::number(const std::string& key, double fallback, Range range) {
    return has(key) ? number(key, range) : fallback;
}

std::optional<double> Dictionary::optionalNumber(const std::string& key, Range range) {
    if (!has(key))
        return std::nullopt;
    return number(key, range);
}

long Dictionary::toInteger(const Entry& e, Range range) const {
    const std::string s = scalarText(e, "an integer");
    double x = 0;
    // The bound keeps the cast inside long's range; no integer input in a case gets anywhere near it.
    if (parseNumber(s, x) != NumberText::ok || x != std::floor(x) || std::fabs(x) > 4.6e18)
        throw errorAt(e.line, e.key, "expected an integer, got '" + s + "'");
    checked(e, x, range);
    return static_cast<long>(x);
}

long Dictionary::integer(const std::string& key, Range range) {
    return toInteger(required(key), range);
}

long Dictionary::integer(const std::string& key, long fallback, Range range) {
    return has(key) ? integer(key, range) : fallback;
}

std::optional<long> Dictionary::optionalInteger(const std::string& key, Range range) {
    if (!has(key))
        return std::nullopt;
    return integer(key, range);
}

bool Dictionary::boolean(const std::string& key) {
    const Entry& e = required(key);
    const std::string s = lower(scalarText(e, "yes or no"));
    if (s == "yes" || s == "true" || s == "on")
        return true;
    if (s == "no" || s == "false" || s == "off")
        return false;
    throw errorAt(e.line, e.key,
                  "expected yes or no (or true/false, on/off), got '" + e.value.Scalar() + "'");
}

bool Dictionary::boolean(const std::string& key, bool fallback) {
    return has(key) ? boolean(key) : fallback;
}

std::string Dictionary::word(const std::string& key) {
    const Entry& e = required(key);
    std::string s = scalarText(e, "a name");
    if (s.empty())
        throw errorAt(e.line, e.key, "must not be empty");
    return s;
}

std::string Dictionary::word(const std::string& key, const std::string& fallback) {
    return has(key) ? word(key) : fallback;
}

std::size_t Dictionary::choiceIndex(const Entry& e, const std::vector<const char*>& names) const {
    const std::string s = scalarText(e, "a name");
    for (std::size_t i = 0; i < names.size(); ++i)
        if (s == names[i])
            return i;
    const std::vector<std::string> allowed(names.begin(), names.end());
    const std::string near = nearestKey(s, allowed);
    throw errorAt(e.line, e.key,
                  "unknown value '" + s + "'" + (near.empty() ? "" : ", did you mean '" + near + "'?") +
                      " (allowed: " + joined(allowed) + ")");
}

Point3 Dictionary::toPoint(const YAML::Node& node, const std::string& key, int line, int dimension) const {
    const std::string want = dimension == 0 ? "2 or 3" : std::to_string(dimension);
    if (!node.IsSequence())
        throw errorAt(line, key, "expected a list of " + want + " numbers, got " + describeValue(node));
    const std::size_t n = node.size();
    const bool sizeOk = dimension == 0 ? (n == 2 || n == 3) : n == static_cast<std::size_t>(dimension);
    if (!sizeOk)
        throw errorAt(line, key,
                      "expected " + want + " components" +
                          (dimension == 0 ? "" : " (dimension " + std::to_string(dimension) + ")") +
                          ", got " + std::to_string(n));
    Point3 p{0, 0, 0};
    for (std::size_t k = 0; k < n; ++k)
        p[k] = toNumber(node[k], key, lineOf(node[k], line));
    return p;
}

Point3 Dictionary::point(const std::string& key, int dimension) {
    const Entry& e = required(key);
    return toPoint(e.value, e.key, e.line, dimension);
}

std::vector<YAML::Node> Dictionary::sequence(const std::string& key) {
    std::vector<YAML::Node> items;
    if (!has(key))
        return items;
    const Entry& e = required(key);
    if (e.value.IsNull())
        return items;
    if (!e.value.IsSequence())
        throw errorAt(e.line, e.key, "expected a list, got " + describeValue(e.value));
    for (std::size_t i = 0; i < e.value.size(); ++i)
        items.push_back(e.value[i]);
    return items;
}

std::vector<Point3> Dictionary::pointList(const std::string& key, int dimension) {
    std::vector<Point3> points;
    const auto items = sequence(key);
    for (std::size_t i = 0; i < items.size(); ++i)
        points.push_back(
            toPoint(items[i], key + "[" + std::to_string(i) + "]", lineOf(items[i], lineOf(key)), dimension));
    return points;
}

Dictionary Dictionary::subDict(const std::string& key) {
    if (!has(key))
        return Dictionary(file_, YAML::Node(), line_, prefix_ + key + ".");
    const Entry& e = required(key);
    if (!e.value.IsNull() && !e.value.IsMap())
        throw errorAt(e.line, e.key, "expected 'key: value' entries, got " + describeValue(e.value));
    return Dictionary(file_, e.value, e.line, prefix_ + key + ".");
}

std::vector<Dictionary> Dictionary::dictList(const std::string& key) {
    std::vector<Dictionary> dicts;
    const auto items = sequence(key);
    for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string name = key + "[" + std::to_string(i) + "]";
        const int line = lineOf(items[i], lineOf(key));
        if (!items[i].IsMap())
            throw errorAt(line, name, "expected 'key: value' entries, got " + describeValue(items[i]));
        dicts.emplace_back(file_, items[i], line, prefix_ + name + ".");
    }
    return dicts;
}

InputError Dictionary::unknownKey(const Entry& e) const {
    const std::string near = nearestKey(e.key, known_);
    if (!near.empty())
        return errorAt(e.line, e.key, "unknown key, did you mean '" + near + "'?");
    if (known_.empty())
        return errorAt(e.line, e.key, "unknown key; no entries are expected here");
    return errorAt(e.line, e.key, "unknown key; valid keys: " + joined(known_));
}

void Dictionary::finish() const {
    for (const auto& e : entries_) {
        if (consumed_.count(e.key))
            continue;
        if (declared_.count(e.key))
            throw errorAt(e.line, e.key, "not used here");
        throw unknownKey(e);
    }
}

} // namespace sph
