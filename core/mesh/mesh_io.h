#pragma once
// Mesh files: STL (ASCII and binary), Wavefront OBJ and PLY (ASCII, binary little and big endian),
// read into and written from a TriMesh.
//
// The parsers are written by hand rather than taken from VTK: each check that matters for a user's
// file (a binary STL whose triangle count disagrees with its size, a face index out of range, a
// header that lies, NaN coordinates, a count too large for the file) gets its own message naming the
// file, the line or record and the problem, and counts are checked against the file size before
// anything is allocated. VTK's readers report most of these as a generic failure or not at all.
//
// The format is detected from the content ("ply" magic; a binary STL's size matching 84 + 50 * count,
// even when its header begins with "solid"; "solid ... facet" text; OBJ keyword lines); the
// extension only breaks ties. A UTF-8 byte order mark before a text format (as some Windows
// exporters write) is skipped. Units are whatever the file uses; no scaling is applied.
// Every writer is atomic (core/common/atomic_file.h): a failed write leaves no file behind.

#include <cstddef>
#include <string>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {

/// Mesh file formats. Values are stable (they may be written to files); never reuse one.
enum class MeshFormat : int {
  Unknown = 0,
  StlAscii = 1,
  StlBinary = 2,
  Obj = 3,
  PlyAscii = 4,
  PlyBinaryLittleEndian = 5,
  PlyBinaryBigEndian = 6,
};

/// Lower-case name of the format ("stl-binary", "obj", "ply-ascii", ...).
const char* mesh_format_name(MeshFormat f);

struct MeshReadOptions {
  /// STL stores every triangle's corners separately: merge bit-identical vertices so that the
  /// mesh's connectivity (closedness, manifoldness) is visible. Default on.
  bool weld_stl = true;
  /// Counts above these are rejected as absurd before any allocation (defaults: 100 M).
  size_t max_triangles = 100'000'000;
  size_t max_vertices = 100'000'000;
};

/// Detects the format of `bytes` (the whole file); `path` supplies the extension as a tie-breaker.
/// Returns Unknown when neither content nor extension says.
MeshFormat detect_mesh_format(const std::string& bytes, const std::string& path);

/// Reads a mesh file of any supported format. Errors (ErrorKind::Io / Format / InvalidValue) name the
/// file and the problem: empty file, not a mesh, truncated data, bad index, NaN or infinite
/// coordinates, absurd counts, no triangles.
Expected<TriMesh> read_mesh(const std::string& path, const MeshReadOptions& opts = {});

/// Parses file content already in memory; `name` is used in messages and for the extension hint.
Expected<TriMesh> parse_mesh(const std::string& bytes, const std::string& name,
                             const MeshReadOptions& opts = {});

/// Per-format parsers (content already in memory; `name` for messages).
Expected<TriMesh> parse_stl(const std::string& bytes, const std::string& name, const MeshReadOptions& opts = {});
Expected<TriMesh> parse_obj(const std::string& bytes, const std::string& name, const MeshReadOptions& opts = {});
Expected<TriMesh> parse_ply(const std::string& bytes, const std::string& name, const MeshReadOptions& opts = {});

struct MeshWriteOptions {
  /// Unknown: chosen from the extension (.stl → binary STL, .obj → OBJ, .ply → binary little-endian
  /// PLY). Set explicitly to write ASCII STL/PLY or big-endian PLY.
  MeshFormat format = MeshFormat::Unknown;
  /// PLY only: store vertex coordinates as double instead of float (STL is always float32 by the
  /// format; OBJ and ASCII formats print the shortest text that reads back to the same double).
  bool ply_double = false;
  std::string stl_header = "prismcad";  ///< binary STL header / ASCII STL solid name (≤ 80 chars)
};

/// Writes `mesh` to `path` atomically. Errors: unknown extension with no explicit format, a mesh with
/// no triangles, an index out of range, a non-finite coordinate, or an io failure (no file is left).
Status write_mesh(const std::string& path, const TriMesh& mesh, const MeshWriteOptions& opts = {});

/// Serialises `mesh` in `format` (not Unknown) to bytes; the same checks as write_mesh.
Expected<std::string> serialize_mesh(const TriMesh& mesh, MeshFormat format, const MeshWriteOptions& opts = {});

}  // namespace prismcad
