#pragma once
// Atomic file writes: every file prismcad writes goes to a temporary name in the same directory and is
// renamed over the destination only when complete, so a crash, a kill or a failed write leaves either
// the old file or the new one, never a partial file.
//
// The temporary beside "dir/part.step" is "dir/.part.tmp<pid>_<n>.step". A process killed mid-write
// (SIGKILL, a crash) leaves its temporary behind; the next successful write of the same target removes
// the temporaries of that target whose writing process no longer exists (remove_stale_temporaries), so
// at most the ones of the last killed writers remain until then, never a growing pile.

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

/// Removes the temporaries of `path` (named as temporary_path_for names them) left by processes that no
/// longer exist; a temporary of a live process (this one included) is kept. Returns how many were
/// removed. Called by every successful atomic write; one directory listing.
size_t remove_stale_temporaries(const std::string& path);

}  // namespace prismcad
