#pragma once
// Every output is written to "<name>.tmp.<pid>" and renamed into place only after it was flushed and closed
// without error, so an interruption or a full disk never leaves a half-written file under the final name.
#include <filesystem>
#include <functional>
#include <ostream>

namespace sph {

// Calls write(stream) on a temporary file next to target, then renames it to target. Throws sph::Error naming
// the file if opening, writing, flushing or renaming fails; the temporary is removed on failure.
void writeFileAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& write,
                         bool binary = true);

} // namespace sph
