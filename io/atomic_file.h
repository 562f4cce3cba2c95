// Files written whole or not at all. A file is written under a temporary name in its own folder
// and then renamed over the target (std::filesystem::rename, atomic on POSIX file systems), so a
// reader, or a run killed at any moment, finds either the previous file or the complete new one,
// never a truncated one. What this does not cover: a power loss before the system has flushed
// its caches (no fsync is done; the outputs are results, not a database).
#pragma once

#include <filesystem>
#include <string>

namespace ncslam::io {

// A temporary name for `path` in the same folder with the same extension (encoders such as
// cv::imwrite choose the format by it): ".NAME.partial-PID.EXT".
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);
// Renames `temporary` over `path`. Throws std::runtime_error naming `path` when it cannot (the
// temporary is removed then).
void CommitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& path);
// Writes `bytes` to a temporary and commits it. Throws std::runtime_error naming `path` when
// the file cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);

}  // namespace ncslam::io
