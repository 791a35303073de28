// Child process of test_export_kill: writes one export over and over until it is killed.
//   prismcad-export-kill-child step|stl|bytes OUT [--once]
// step:  the plate-with-hole fixture built with OpenCASCADE, written by write_step (core/cad/cad_export.h);
// stl:   the same solid tessellated finely once (tessellate, core/cad/cad_export.h), then written as a
//        binary STL by write_mesh (core/mesh/mesh_io.h, the writer write_stl uses) — a few MB;
// bytes: 16 MiB written through write_file_atomic's stream in 64 KiB pieces ("PCKILL01", the write's
//        serial, a pattern, "END!"), so a kill very likely lands mid-write.
// Prints "ready" once set up and "wrote N" after each complete write (stdout, flushed); --once writes
// one file and exits 0.
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/common/atomic_file.h"
#include "core/mesh/mesh_io.h"
#include "tests/hardening/kill_bytes.h"
#include "tests/model/model_fixtures.h"

using namespace prismcad;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s step|stl|bytes OUT [--once]\n", argv[0]);
    return 1;
  }
  const std::string mode = argv[1], out = argv[2];
  const bool once = argc > 3 && std::strcmp(argv[3], "--once") == 0;
  std::optional<CadSolid> solid;
  if (mode == "step" || mode == "stl") {
    Expected<CadSolid> s = build_solid(fixtures::plate_with_hole());
    if (!s) {
      std::fprintf(stderr, "build: %s\n", s.error().message.c_str());
      return 2;
    }
    solid = std::move(*s);
  } else if (mode != "bytes") {
    std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
    return 1;
  }
  TriMesh mesh;
  if (mode == "stl") {
    TessellateOptions fine;
    fine.relative_deflection = 2e-5;
    fine.angular_deflection = 0.01;
    Expected<TriMesh> m = tessellate(*solid, fine);
    if (!m) {
      std::fprintf(stderr, "tessellate: %s\n", m.error().message.c_str());
      return 2;
    }
    mesh = std::move(*m);
  }
  std::printf("ready %zu triangles\n", mesh.triangles.size());
  std::fflush(stdout);
  for (uint64_t n = 1;; ++n) {
    Status st;
    if (mode == "step") st = write_step(*solid, out);
    else if (mode == "stl") st = write_mesh(out, mesh);
    else st = write_file_atomic(out, [n](std::ostream& os) { return test::write_kill_bytes(os, n); });
    if (!st) {
      std::fprintf(stderr, "write: %s\n", st.error().message.c_str());
      return 2;
    }
    std::printf("wrote %llu\n", static_cast<unsigned long long>(n));
    std::fflush(stdout);
    if (once) return 0;
  }
}
