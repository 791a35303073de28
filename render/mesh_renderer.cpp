#include "render/mesh_renderer.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "render/gl.h"

namespace prismcad::render {
namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
layout(location = 2) in vec3 vcol;
uniform mat4 view;
uniform mat4 proj;
out vec3 n_view;
out vec3 p_view;
out vec3 v_col;
out vec3 p_world;
void main() {
  v_col = vcol;
  p_world = pos;
  vec4 p = view * vec4(pos, 1.0);
  p_view = p.xyz;
  n_view = mat3(view) * nrm;
  gl_Position = proj * p;
}
)";

const char* kFragment = R"(#version 330 core
in vec3 n_view;
in vec3 p_view;
in vec3 v_col;
in vec3 p_world;
uniform vec4 color;
uniform int use_vcol;
uniform int use_dev;
uniform sampler3D dev_tex;
uniform vec3 dev_scale;
uniform vec3 dev_offset;
uniform float dev_range;
out vec4 frag;
void main() {
  vec3 n = normalize(n_view);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-p_view);
  vec3 l1 = normalize(vec3(0.4, 0.7, 1.0));
  vec3 l2 = normalize(vec3(-0.6, -0.3, 0.4));
  float d = 0.25 + 0.6 * max(dot(n, l1), 0.0) + 0.25 * max(dot(n, l2), 0.0);
  vec3 h = normalize(l1 + v);
  float s = 0.25 * pow(max(dot(n, h), 0.0), 40.0);
  vec3 base = use_vcol != 0 ? v_col : color.rgb;
  if (use_dev != 0) {
    // Grid axes (i, j, k); the texture's s runs along k (the grid's fastest index), r along i.
    vec3 u = p_world * dev_scale + dev_offset;
    float t = clamp(texture(dev_tex, u.zyx).r / dev_range, -1.0, 1.0);
    vec3 end = t >= 0.0 ? vec3(0.85, 0.15, 0.12) : vec3(0.15, 0.35, 0.90);
    base = mix(vec3(0.95), end, abs(t));
  }
  frag = vec4(base * d + vec3(s), color.a);
}
)";

Expected<unsigned> compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    return Error(ErrorKind::Generic, std::string("shader compile failed: ") + log);
  }
  return s;
}

}  // namespace

MeshRenderer::~MeshRenderer() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (edge_vbo_) glDeleteBuffers(1, &edge_vbo_);
  if (edge_vao_) glDeleteVertexArrays(1, &edge_vao_);
  if (program_) glDeleteProgram(program_);
}

Status MeshRenderer::init() {
  auto vs = compile(GL_VERTEX_SHADER, kVertex);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, kFragment);
  if (!fs) { glDeleteShader(*vs); return fs.error(); }
  program_ = glCreateProgram();
  glAttachShader(program_, *vs);
  glAttachShader(program_, *fs);
  glLinkProgram(program_);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program_, sizeof log, nullptr, log);
    return Error(ErrorKind::Generic, std::string("shader link failed: ") + log);
  }
  loc_view_ = glGetUniformLocation(program_, "view");
  loc_proj_ = glGetUniformLocation(program_, "proj");
  loc_color_ = glGetUniformLocation(program_, "color");
  loc_use_vcol_ = glGetUniformLocation(program_, "use_vcol");
  loc_use_dev_ = glGetUniformLocation(program_, "use_dev");
  loc_dev_tex_ = glGetUniformLocation(program_, "dev_tex");
  loc_dev_scale_ = glGetUniformLocation(program_, "dev_scale");
  loc_dev_offset_ = glGetUniformLocation(program_, "dev_offset");
  loc_dev_range_ = glGetUniformLocation(program_, "dev_range");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glGenVertexArrays(1, &edge_vao_);
  glGenBuffers(1, &edge_vbo_);
  return {};
}

void MeshRenderer::upload(const TriMesh& mesh, const std::vector<std::array<float, 3>>* colors) {
  const bool vc = colors && colors->size() == mesh.vertices.size();
  // Area-weighted vertex normals (the cross product's length is twice the area).
  std::vector<Vec3d> normals(mesh.vertices.size(), Vec3d{0, 0, 0});
  for (const auto& t : mesh.triangles) {
    Vec3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    Vec3d n = cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  std::vector<float> buf;
  buf.reserve(mesh.triangles.size() * 27);
  auto color_of = [&](size_t v) -> std::array<float, 3> { return vc ? (*colors)[v] : std::array<float, 3>{1, 1, 1}; };
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec3d& p = mesh.vertices[t[k]];
      Vec3d n = normalized(normals[t[k]]);
      auto c = color_of(size_t(t[k]));
      buf.insert(buf.end(), {float(p.x), float(p.y), float(p.z), float(n.x), float(n.y), float(n.z), c[0], c[1], c[2]});
    }
  }
  count_ = buf.size() / 9;
  auto fill = [](unsigned vao, unsigned vbo, const std::vector<float>& data) {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float), reinterpret_cast<void*>(6 * sizeof(float)));
    glBindVertexArray(0);
  };
  fill(vao_, vbo_, buf);

  // Wireframe: each edge once (GL_LINES), not each triangle's outline (twice per shared edge).
  std::vector<uint64_t> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      uint64_t a = uint32_t(t[k]), b = uint32_t(t[(k + 1) % 3]);
      edges.push_back(a < b ? (a << 32 | b) : (b << 32 | a));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<float> lines;
  lines.reserve(edges.size() * 18);
  for (uint64_t e : edges)
    for (int v : {int(e >> 32), int(e & 0xffffffffu)}) {
      const Vec3d& p = mesh.vertices[size_t(v)];
      Vec3d n = normalized(normals[size_t(v)]);
      auto c = color_of(size_t(v));
      lines.insert(lines.end(), {float(p.x), float(p.y), float(p.z), float(n.x), float(n.y), float(n.z), c[0], c[1], c[2]});
    }
  edge_count_ = lines.size() / 9;
  fill(edge_vao_, edge_vbo_, lines);
}

void MeshRenderer::draw(const Mat4& view, const Mat4& proj, const DrawStyle& style) const {
  if (!program_ || count_ == 0) return;
  glUseProgram(program_);
  glUniformMatrix4fv(loc_view_, 1, GL_FALSE, view.data());
  glUniformMatrix4fv(loc_proj_, 1, GL_FALSE, proj.data());
  glUniform4fv(loc_color_, 1, style.color.data());
  glUniform1i(loc_use_vcol_, style.vertex_colors ? 1 : 0);
  glUniform1i(loc_use_dev_, style.deviation_texture ? 1 : 0);
  glUniform1i(loc_dev_tex_, 1);  // texture unit 1: unit 0 stays ImGui's
  if (style.deviation_texture) {
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_3D, style.deviation_texture);
    glActiveTexture(GL_TEXTURE0);
    glUniform3fv(loc_dev_scale_, 1, style.deviation_scale.data());
    glUniform3fv(loc_dev_offset_, 1, style.deviation_offset.data());
    glUniform1f(loc_dev_range_, style.deviation_range > 0 ? style.deviation_range : 1.0f);
  }
  bool blend = style.color[3] < 1.0f;
  if (blend) {
    glEnable(GL_BLEND);
    // Keep the destination alpha (opaque), so the image shown through ImGui stays opaque.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    glDepthMask(GL_FALSE);
  }
  if (style.wireframe) {
    glBindVertexArray(edge_vao_);
    glDrawArrays(GL_LINES, 0, GLsizei(edge_count_));
  } else {
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(count_));
  }
  glBindVertexArray(0);
  if (blend) {
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
  }
  glUseProgram(0);
}

}  // namespace prismcad::render
