#pragma once
// The one error type the library throws. It carries where the problem is (file, line, key) so that main can
// print a single OpenFOAM-style message and exit non-zero; nothing below main ever exits.
#include <stdexcept>
#include <string>

namespace sph {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// "file:line: key: what is wrong" — the format every dictionary and input error uses.
class InputError : public Error {
  public:
    InputError(const std::string& file, int line, const std::string& key, const std::string& what)
        : Error(format(file, line, key, what)), file_(file), line_(line), key_(key) {}
    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& key() const { return key_; }

  private:
    static std::string format(const std::string& file, int line, const std::string& key,
                              const std::string& what) {
        std::string s = file;
        if (line > 0) s += ":" + std::to_string(line);
        s += ": ";
        if (!key.empty()) s += key + ": ";
        return s + what;
    }
    std::string file_;
    int line_;
    std::string key_;
};

} // namespace sph
