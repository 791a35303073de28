// .vti io through VTK's XML image data reader and writer. See vti_io.h.

#include "core/mesh/vti_io.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkZLibDataCompressor.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/atomic_file.h"
#include "core/voxel/distance_transform.h"

namespace prismcad {

namespace {

/// Collects VTK error messages of the objects it is attached to instead of printing them.
struct VtkMessages {
  std::string text;
  bool error = false;
  static void on_event(vtkObject*, unsigned long event, void* client, void* call) {
    auto* self = static_cast<VtkMessages*>(client);
    if (event == vtkCommand::ErrorEvent) self->error = true;
    if (call && self->text.size() < 2000) {
      std::string m = static_cast<const char*>(call);
      while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
      if (!self->text.empty()) self->text += "; ";
      self->text += m;
    }
  }
  vtkNew<vtkCallbackCommand> command() {
    vtkNew<vtkCallbackCommand> cb;
    cb->SetCallback(&VtkMessages::on_event);
    cb->SetClientData(this);
    return cb;
  }
  void attach(vtkObject* obj) {
    vtkNew<vtkCallbackCommand> cb = command();
    obj->AddObserver(vtkCommand::ErrorEvent, cb);
    obj->AddObserver(vtkCommand::WarningEvent, cb);
  }
};

Error fmt(const std::string& path, const std::string& msg, ErrorKind k = ErrorKind::Format) {
  return Error(k, path + ": " + msg);
}

/// VTK reads raw appended data past the end of a truncated file without complaint, so check that
/// every appended array's bytes (by its block header) lie inside the file. Returns an error message,
/// or empty when all fit (or the data is not raw appended, where VTK's own checks apply).
std::string check_appended_sizes(const std::string& path) {
  std::error_code ec;
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) return {};
  std::ifstream in(path, std::ios::binary);
  std::string head(size_t(std::min<uint64_t>(file_size, 1 << 20)), '\0');
  in.read(&head[0], std::streamsize(head.size()));
  const size_t app = head.find("<AppendedData");
  if (app == std::string::npos) return {};
  const size_t tag_end = head.find('>', app);
  if (tag_end == std::string::npos || head.substr(app, tag_end - app).find("\"raw\"") == std::string::npos) return {};
  const size_t mark = head.find('_', tag_end);
  if (mark == std::string::npos) return "appended data section without its '_' start marker";
  const uint64_t data_start = mark + 1;
  const size_t vtk = head.find("<VTKFile");
  const std::string vtk_tag = head.substr(vtk, head.find('>', vtk) - vtk);
  const int hsize = vtk_tag.find("header_type=\"UInt64\"") != std::string::npos ? 8 : 4;
  const bool compressed = vtk_tag.find("compressor=") != std::string::npos;
  const bool big = vtk_tag.find("BigEndian") != std::string::npos;
  auto read_uint = [&](uint64_t at, uint64_t& v) -> bool {
    if (at + uint64_t(hsize) > file_size) return false;
    unsigned char b[8] = {0};
    in.clear();
    in.seekg(std::streamoff(at));
    in.read(reinterpret_cast<char*>(b), hsize);
    if (!in) return false;
    v = 0;
    for (int i = 0; i < hsize; ++i) v |= uint64_t(b[big ? hsize - 1 - i : i]) << (8 * i);
    return true;
  };
  for (size_t pos = head.find("<DataArray"); pos != std::string::npos && pos < app; pos = head.find("<DataArray", pos + 1)) {
    const std::string tag = head.substr(pos, head.find('>', pos) - pos);
    const size_t off = tag.find("offset=\"");
    if (tag.find("format=\"appended\"") == std::string::npos || off == std::string::npos) continue;
    const uint64_t offset = std::strtoull(tag.c_str() + off + 8, nullptr, 10);
    uint64_t at = data_start + offset, v = 0;
    if (!compressed) {
      if (!read_uint(at, v) || at + hsize + v > file_size)
        return "truncated appended data: an array needs bytes up to " + std::to_string(at + hsize + v) + ", the file has " + std::to_string(file_size);
      continue;
    }
    uint64_t blocks = 0, block_size = 0, last_size = 0;
    if (!read_uint(at, blocks) || blocks > (file_size / uint64_t(hsize))) return "truncated compressed data header";
    // VTK trusts the header's uncompressed sizes: no blocks, a zero block size or a last block larger
    // than the others made it read through a null or short buffer (tests/data/regress_issue9).
    if (!read_uint(at + uint64_t(hsize), block_size) || !read_uint(at + 2 * uint64_t(hsize), last_size))
      return "truncated compressed data header";
    if (blocks == 0 || block_size == 0 || last_size > block_size)
      return "corrupt compressed data header: " + std::to_string(blocks) + " blocks of " + std::to_string(block_size) +
             " bytes, the last of " + std::to_string(last_size);
    uint64_t total = 0;
    for (uint64_t b = 0; b < blocks; ++b) {
      if (!read_uint(at + uint64_t(hsize) * (3 + b), v) || v > file_size) return "truncated compressed data header";
      total += v;
    }
    // Compressors stay under 10000:1 (see read_vti): larger claims are corrupt, refused before VTK
    // allocates the uncompressed blocks.
    const long double uncompressed = static_cast<long double>(blocks - 1) * block_size + (last_size ? last_size : block_size);
    if (uncompressed > 10000.0L * static_cast<long double>(total + 1))
      return "corrupt compressed data header: " + std::to_string(uint64_t(uncompressed)) +
             " uncompressed bytes from " + std::to_string(total) + " compressed";
    if (at + uint64_t(hsize) * (3 + blocks) + total > file_size)
      return "truncated compressed data: an array needs bytes up to " + std::to_string(at + hsize * (3 + blocks) + total) + ", the file has " + std::to_string(file_size);
  }
  return {};
}

}  // namespace

Expected<VtiGrid3> read_vti(const std::string& path, const VtiReadOptions& opts) {
  // Check the head of the file ourselves: VTK's XML parser reports a non-XML file only on stderr.
  std::ifstream in(path, std::ios::binary);
  if (!in) return fmt(path, "cannot open for reading", ErrorKind::Io);
  std::string head(4096, '\0');
  in.read(&head[0], std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  in.close();
  if (head.empty()) return fmt(path, "empty file (0 bytes), not a .vti file");
  size_t first = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first == std::string::npos || head[first] != '<') return fmt(path, "not an XML file, so not a VTK .vti image");
  size_t vf = head.find("<VTKFile");
  if (vf == std::string::npos) return fmt(path, "XML but not a VTK file (no <VTKFile> element)");
  size_t type = head.find("type=\"", vf);
  if (type == std::string::npos) return fmt(path, "VTK XML file without a type attribute");
  std::string file_type = head.substr(type + 6, head.find('"', type + 6) - (type + 6));
  if (file_type != "ImageData")
    return fmt(path, "a VTK " + file_type + " file, not ImageData (.vti): not a voxel grid", ErrorKind::Unsupported);

  const std::string size_problem = check_appended_sizes(path);
  if (!size_problem.empty()) return fmt(path, size_problem);

  vtkNew<vtkXMLImageDataReader> reader;
  VtkMessages msgs;
  msgs.attach(reader);
  msgs.attach(reader->GetExecutive());
  vtkNew<vtkCallbackCommand> parser_cb = msgs.command();
  reader->SetParserErrorObserver(parser_cb);
  reader->SetReaderErrorObserver(parser_cb);
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  int whole[6] = {0, -1, 0, -1, 0, -1};
  vtkInformation* info = reader->GetOutputInformation(0);
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  // In 64 bits: an extent such as "-2147483648 2147483647" overflows int.
  auto axis_len = [&](int a) { return uint64_t(std::max<int64_t>(0, int64_t(whole[2 * a + 1]) - whole[2 * a] + 1)); };
  uint64_t dims_hdr[3] = {axis_len(0), axis_len(1), axis_len(2)};
  if (msgs.error) return fmt(path, "VTK cannot read it (malformed or truncated XML): " + msgs.text.substr(0, 300));
  Status dims_ok = validate_dims(dims_hdr, 3, opts.max_voxels, path);
  if (!dims_ok) return dims_ok.error();
  // Every encoding needs file bytes in proportion to the points (ascii 2 per value, raw and base64 at
  // least 1, VTK's compressors under 10000:1: zlib 1032:1, LZ4 255:1, LZMA about 7000:1). A header
  // claiming more points than the file can hold is refused before VTK allocates the arrays.
  {
    std::error_code ec;
    const uint64_t file_size = std::filesystem::file_size(path, ec);
    const uint64_t points = dims_hdr[0] * dims_hdr[1] * dims_hdr[2];
    if (!ec && file_size * 10000 < points)
      return fmt(path, "truncated or corrupt: the extent claims " + std::to_string(points) + " points, more than " +
                           std::to_string(file_size) + " bytes can hold");
  }

  reader->Update();
  vtkImageData* img = reader->GetOutput();
  if (msgs.error || reader->GetErrorCode() != 0 || !img)
    return fmt(path, "VTK failed to read the data (truncated or corrupt)" +
                         (msgs.text.empty() ? std::string() : ": " + msgs.text.substr(0, 300)));
  int dims[3];
  img->GetDimensions(dims);
  if (uint64_t(dims[0]) != dims_hdr[0] || uint64_t(dims[1]) != dims_hdr[1] || uint64_t(dims[2]) != dims_hdr[2])
    return fmt(path, "truncated or inconsistent image data" + (msgs.text.empty() ? std::string() : ": " + msgs.text));
  vtkMatrix3x3* dir = img->GetDirectionMatrix();
  if (dir && !dir->IsIdentity())
    return fmt(path, "image has a non-identity direction matrix (rotated grid), not supported", ErrorKind::Unsupported);

  vtkPointData* pd = img->GetPointData();
  vtkDataArray* arr = pd ? pd->GetScalars() : nullptr;
  if (!arr && pd)
    for (int a = 0; a < pd->GetNumberOfArrays() && !arr; ++a) arr = pd->GetArray(a);
  if (!arr) {
    bool cells = img->GetCellData() && img->GetCellData()->GetNumberOfArrays() > 0;
    return fmt(path, std::string("no point data array (a voxel grid needs one scalar per sample)") +
                         (cells ? "; the file has cell data only" : ""));
  }
  if (arr->GetNumberOfComponents() != 1)
    return fmt(path, "point data array '" + std::string(arr->GetName() ? arr->GetName() : "") + "' has " +
                         std::to_string(arr->GetNumberOfComponents()) + " components, expected 1",
               ErrorKind::Unsupported);
  const size_t n = size_t(dims[0]) * dims[1] * dims[2];
  if (size_t(arr->GetNumberOfTuples()) != n)
    return fmt(path, "point data has " + std::to_string(arr->GetNumberOfTuples()) + " values for " +
                         std::to_string(n) + " samples");
  const int dtype = arr->GetDataType();
  const bool occ = dtype == VTK_UNSIGNED_CHAR || dtype == VTK_SIGNED_CHAR || dtype == VTK_CHAR;
  if (!occ && dtype != VTK_FLOAT && dtype != VTK_DOUBLE)
    return fmt(path, std::string("point data type ") + arr->GetDataTypeAsString() +
                         " not supported (float32/float64 distance or uint8 occupancy)", ErrorKind::Unsupported);

  double sp[3], org[3];
  img->GetSpacing(sp);
  img->GetOrigin(org);
  int ext[6];
  img->GetExtent(ext);
  for (int a = 0; a < 3; ++a)
    if (!(sp[a] > 0) || !std::isfinite(sp[a]) || !std::isfinite(org[a]))
      return fmt(path, "spacing must be positive and finite, origin finite", ErrorKind::InvalidValue);
  const Vec3d spacing(sp[0], sp[1], sp[2]);
  const Vec3d origin(org[0] + (ext[0] - 0.5) * sp[0], org[1] + (ext[2] - 0.5) * sp[1], org[2] + (ext[4] - 0.5) * sp[2]);

  VtiGrid3 out;
  out.array_name = arr->GetName() ? arr->GetName() : "";
  const int nx = dims[0], ny = dims[1], nz = dims[2];
  if (occ) {
    Grid3u8 o(nx, ny, nz);
    o.set_origin(origin);
    o.set_spacing(spacing);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          o(i, j, k) = arr->GetComponent(vtkIdType((size_t(k) * ny + j) * nx + i), 0) != 0 ? 1 : 0;
    if (opts.validate) {
      Status ok = validate_occupancy(o, path, opts.validate_options);
      if (!ok) return ok.error();
    }
    out.sdf = signed_distance_from_occupancy(o);
    out.from_occupancy = true;
  } else {
    Grid3f g(nx, ny, nz);
    g.set_origin(origin);
    g.set_spacing(spacing);
    if (dtype == VTK_FLOAT) {
      const float* src = static_cast<const float*>(arr->GetVoidPointer(0));
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) g(i, j, k) = src[(size_t(k) * ny + j) * nx + i];
    } else {
      const double* src = static_cast<const double*>(arr->GetVoidPointer(0));
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) g(i, j, k) = float(src[(size_t(k) * ny + j) * nx + i]);
    }
    out.sdf = std::move(g);
  }
  if (opts.validate) {
    Status ok = validate_sdf(out.sdf, path, opts.validate_options);
    if (!ok) return ok.error();
  }
  return out;
}

Status write_vti(const std::string& path, const Grid3f& grid, const VtiWriteOptions& opts) {
  if (grid.empty()) return fmt(path, "cannot write an empty grid", ErrorKind::InvalidValue);
  const Vec3d& sp = grid.spacing();
  if (!(sp.x > 0 && sp.y > 0 && sp.z > 0)) return fmt(path, "grid spacing must be positive", ErrorKind::InvalidValue);
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  vtkNew<vtkImageData> img;
  img->SetDimensions(nx, ny, nz);
  img->SetSpacing(sp.x, sp.y, sp.z);
  const Vec3d& o = grid.origin();
  img->SetOrigin(o.x + 0.5 * sp.x, o.y + 0.5 * sp.y, o.z + 0.5 * sp.z);  // first sample = voxel centre
  vtkNew<vtkFloatArray> arr;
  arr->SetName(opts.array_name.c_str());
  arr->SetNumberOfComponents(1);
  arr->SetNumberOfTuples(vtkIdType(grid.size()));
  float* dst = arr->GetPointer(0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) dst[(size_t(k) * ny + j) * nx + i] = grid(i, j, k);
  img->GetPointData()->SetScalars(arr);

  return write_file_atomic_via_path(path, [&](const std::string& tmp) -> Status {
    vtkNew<vtkXMLImageDataWriter> w;
    VtkMessages msgs;
    msgs.attach(w);
    w->SetInputData(img);
    w->SetFileName(tmp.c_str());
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    if (opts.compress) {
      vtkNew<vtkZLibDataCompressor> z;
      w->SetCompressor(z);
    } else {
      w->SetCompressor(nullptr);
    }
    if (w->Write() != 1 || w->GetErrorCode() != 0)
      return fmt(path, "VTK failed to write the image" + (msgs.text.empty() ? std::string() : ": " + msgs.text), ErrorKind::Io);
    return {};
  });
}

}  // namespace prismcad
