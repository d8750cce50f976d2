// Write-to-temporary-then-rename. rename(2) within one directory is atomic on POSIX file systems, so readers
// (and a restart after a crash) see either the old complete file or the new complete file, never a mix.
#include "io/AtomicFile.hpp"

#include "core/Error.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

namespace sph {

namespace {

std::string errnoText(int err) { return err != 0 ? std::strerror(err) : "I/O error"; }

[[noreturn]] void fail(const std::filesystem::path& target, const std::filesystem::path& tmp,
                       const std::string& why) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec); // best effort; the original failure is what matters
    throw Error("cannot write " + target.string() + ": " + why);
}

// fsync so that the data is on disk before the rename makes it visible under the final name; without it a
// power loss after the rename can leave an empty file (the classic ext4 delayed-allocation problem).
bool syncPath(const std::filesystem::path& p, int flags) {
    int fd = ::open(p.c_str(), flags);
    if (fd < 0) return false;
    bool ok = ::fsync(fd) == 0;
    ::close(fd);
    return ok;
}

} // namespace

void writeFileAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write,
                         bool binary) {
    namespace fs = std::filesystem;
    const fs::path parent = target.parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        fs::create_directories(parent, ec);
        if (ec) throw Error("cannot write " + target.string() + ": cannot create directory " + parent.string() +
                            ": " + ec.message());
    }
    // The pid keeps two processes writing the same target (e.g. a solver and a post-processor) apart.
    const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid());

    std::ofstream os;
    os.open(tmp, binary ? std::ios::out | std::ios::trunc | std::ios::binary : std::ios::out | std::ios::trunc);
    if (!os) fail(target, tmp, errnoText(errno));

    errno = 0;
    try {
        write(os);
    } catch (...) {
        // The writer's own exception says more than we could; just do not leave the temporary behind.
        os.close();
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
    // A write(2) that failed while the writer filled the stream (a full disk, usually) left failbit and its
    // errno: report that, before the flush below can overwrite errno.
    if (!os) fail(target, tmp, errnoText(errno));
    errno = 0;
    os.flush();
    if (!os) fail(target, tmp, errnoText(errno));
    os.close();
    if (os.fail()) fail(target, tmp, errnoText(errno)); // close flushes again: a full disk shows up here
    if (!syncPath(tmp, O_RDONLY)) fail(target, tmp, errnoText(errno));

    if (::rename(tmp.c_str(), target.c_str()) != 0) fail(target, tmp, errnoText(errno));
    // Persist the directory entry too; failure here is not worth an error (the data itself is safe).
    syncPath(parent.empty() ? fs::path(".") : parent, O_RDONLY | O_DIRECTORY);
}

} // namespace sph
