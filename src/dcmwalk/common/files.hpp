// Small file helpers for run outputs: atomic writes (a reader never sees half a summary.json) and a content hash
// (the resolved config's identity in summary.json, for reproducible runs).
#pragma once

#include <string>

namespace dcmwalk {

/// Writes `text` to `path` atomically: into `path.tmp.<pid>` in the same folder, flushed and closed, then renamed
/// over `path` (POSIX rename replaces atomically). Throws std::runtime_error naming the path when any step fails
/// (the temporary file is then removed).
void writeFileAtomic(const std::string& path, const std::string& text);

/// SHA-256 of `data` (FIPS 180-4) as 64 lowercase hex digits. A run's config identity: sha256Hex of the
/// config.yaml it writes (app::dumpConfig of the resolved config).
std::string sha256Hex(const std::string& data);

/// The dcmwalk version (CMake's PROJECT_VERSION), as summary.json records it.
inline const char* version() {
#ifdef DCMWALK_VERSION
  return DCMWALK_VERSION;
#else
  return "unknown";
#endif
}

}  // namespace dcmwalk
