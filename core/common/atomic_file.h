#pragma once
// Atomic file writes: every file prismcad writes goes to a temporary name in the same directory and is
// renamed over the destination only when complete, so a crash, a kill or a failed write leaves either
// the old file or the new one, never a partial file.

#include <functional>
#include <iosfwd>
#include <string>

#include "core/common/expected.h"

namespace prismcad {

/// Writes `path` atomically. `write` receives an open binary stream on a temporary file beside `path`;
/// it returns an error to abort. On any failure the temporary file is removed and `path` is untouched.
Status write_file_atomic(const std::string& path, const std::function<Status(std::ostream&)>& write);

/// Writes `bytes` to `path` atomically.
Status write_file_atomic(const std::string& path, const std::string& bytes);

/// For writers that need a file name (OCCT, VTK): `write` receives the temporary path to write to;
/// on success the temporary file is renamed to `path`, on failure it is removed.
Status write_file_atomic_via_path(const std::string& path,
                                  const std::function<Status(const std::string& tmp_path)>& write);

/// Reads a whole file into a string. Error names the file.
Expected<std::string> read_file_bytes(const std::string& path);

/// Returns a unique temporary path beside `path` (same directory, so rename is atomic). Keeps the
/// extension of `path` at the end, since some writers choose the format from it.
std::string temporary_path_for(const std::string& path);

}  // namespace prismcad
