#pragma once
// A YAML mapping that knows which file it came from and where each entry sits, so every problem can be
// reported as one "file:line: key: what is wrong" InputError. A reader first declares the keys it knows with
// allowKeys(), which rejects any other key at once with the nearest valid one suggested (so a misspelt
// required key reads "unknown key, did you mean 'endTime'?" rather than "missing endTime"), then asks for
// values through the typed getters, and ends with finish(), which rejects anything it never asked for.
//
// yaml-cpp accepts duplicate keys and silently keeps one, so load() checks the whole document for them.
#include "case/CaseConfig.hpp"
#include "core/Error.hpp"
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace sph {

// An interval a number must lie in; describe() gives the "must be ..." wording of the error.
struct Range {
    double lo = -1e300, hi = 1e300;
    bool loOpen = false, hiOpen = false;
    bool hasLo = false, hasHi = false;

    static Range any() { return {}; }
    static Range positive() { return {0, 0, true, false, true, false}; }     // > 0
    static Range nonNegative() { return {0, 0, false, false, true, false}; } // >= 0
    static Range atLeast(double a) { return {a, 0, false, false, true, false}; }
    static Range closed(double a, double b) { return {a, b, false, false, true, true}; }
    static Range leftOpen(double a, double b) { return {a, b, true, false, true, true}; } // (a, b]
    bool contains(double x) const;
    std::string describe() const;
};

// Levenshtein distance with adjacent transpositions, case-insensitive: "endtime" and "endTmie" both point at
// "endTime".
int editDistance(std::string_view a, std::string_view b);
// The candidate closest to key if it is close enough to be a plausible typo, else "".
std::string nearestKey(std::string_view key, const std::vector<std::string>& candidates);
// Shortest round-trip text of a double, for messages.
std::string formatNumber(double x);

class Dictionary {
  public:
    // Reads and parses path; `file` in every later error is path.string(). Throws InputError for a missing
    // file, a tab in the indentation, invalid YAML, a duplicate key anywhere, or a top level that is not a
    // mapping. An empty file (or one with only comments) is an empty mapping.
    static Dictionary load(const std::filesystem::path& path);

    // A mapping node from a file already loaded; `line` locates the mapping itself (0: unknown) and `prefix`
    // is prepended to keys in errors, e.g. "boundaryForce." or "boundaries[1].".
    Dictionary(std::string file, YAML::Node map, int line, std::string prefix);

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& prefix() const { return prefix_; }

    // Declares the vocabulary of this mapping and throws for the first key present that is not in it.
    void allowKeys(std::initializer_list<std::string_view> keys);

    bool has(const std::string& key);         // adds key to the vocabulary; does not consume it
    int lineOf(const std::string& key) const; // line of the key, else of this mapping
    // Line of a node from this file (list elements), or `fallback` where yaml-cpp has no position.
    static int lineOf(const YAML::Node& node, int fallback);

    // An InputError at key's line (or at `line` if given), with the key prefixed.
    InputError error(const std::string& key, const std::string& what) const;
    InputError errorAt(int line, const std::string& key, const std::string& what) const;

    // The raw value; throws "missing required key" when absent. Marks the key consumed.
    YAML::Node value(const std::string& key);
    // The raw value, or nullopt when absent.
    std::optional<YAML::Node> find(const std::string& key);

    // Finite numbers ("expected a number, got 'abc'"; NaN and Inf rejected), checked against range.
    double number(const std::string& key, Range range = Range::any());
    double number(const std::string& key, double fallback, Range range);
    std::optional<double> optionalNumber(const std::string& key, Range range = Range::any());

    // Integers; a number with a fractional part is an error.
    long integer(const std::string& key, Range range = Range::any());
    long integer(const std::string& key, long fallback, Range range);
    std::optional<long> optionalInteger(const std::string& key, Range range = Range::any());

    // yes/no, true/false, on/off (any case).
    bool boolean(const std::string& key);
    bool boolean(const std::string& key, bool fallback);

    std::string word(const std::string& key);
    std::string word(const std::string& key, const std::string& fallback);

    // One of the named choices; otherwise an error listing the allowed names.
    template <class E>
    E choice(const std::string& key, std::initializer_list<std::pair<const char*, E>> choices);
    template <class E>
    E choice(const std::string& key, E fallback, std::initializer_list<std::pair<const char*, E>> choices);

    // A list of exactly `dimension` numbers (2 or 3; 0 accepts either); 2D points get z = 0.
    Point3 point(const std::string& key, int dimension);
    std::vector<Point3> pointList(const std::string& key, int dimension); // absent or empty value: {}

    // Elements of a list; absent or empty value: {}. A single non-list value is an error.
    std::vector<YAML::Node> sequence(const std::string& key);

    // A nested mapping; absent gives an empty one (so its getters give their defaults).
    Dictionary subDict(const std::string& key);
    // A list of mappings, each prefixed "key[i].".
    std::vector<Dictionary> dictList(const std::string& key);

    // Rejects every key present but never asked for: "unknown key, did you mean 'endTime'?" or, without a
    // close match, "unknown key; valid keys: ..."; a declared key left unread is "not used here". Call once
    // the reader has asked for all it needs.
    void finish() const;

    // Conversions of one node, for list elements: key and line locate errors.
    double toNumber(const YAML::Node& node, const std::string& key, int line) const;
    Point3 toPoint(const YAML::Node& node, const std::string& key, int line, int dimension) const;

  private:
    struct Entry {
        std::string key;
        int line;
        YAML::Node value;
    };
    const Entry* entry(const std::string& key) const;
    const Entry& required(const std::string& key);
    std::string scalarText(const Entry& e, const char* expected) const;
    double checked(const Entry& e, double x, Range range) const;
    long toInteger(const Entry& e, Range range) const;
    std::size_t choiceIndex(const Entry& e, const std::vector<const char*>& names) const;
    InputError unknownKey(const Entry& e) const;

    std::string file_;
    int line_ = 0;
    std::string prefix_;
    std::vector<Entry> entries_;
    std::vector<std::string> known_; // declared or asked-for keys, in order, for suggestions
    std::set<std::string> declared_;
    std::set<std::string> consumed_;
};

template <class E>
E Dictionary::choice(const std::string& key, std::initializer_list<std::pair<const char*, E>> choices) {
    std::vector<const char*> names;
    for (const auto& c : choices)
        names.push_back(c.first);
    return (choices.begin() + choiceIndex(required(key), names))->second;
}

template <class E>
E Dictionary::choice(const std::string& key, E fallback,
                     std::initializer_list<std::pair<const char*, E>> choices) {
    if (!has(key))
        return fallback;
    return choice(key, choices);
}

} // namespace sph
