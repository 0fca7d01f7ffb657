#include "render/renderer.hpp"

#include <GLES3/gl3.h>

#include <fmt/format.h>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "mesh/geometry.hpp"
#include "render/airway.hpp"
#include "render/camera.hpp"
#include "render/cut_contour.hpp"
#include "render/egl_context.hpp"
#include "render/label_font.hpp"
#include "render/part_style.hpp"
#include "render/png.hpp"
#include "render/posed_head.hpp"
#include "render/sheet_label.hpp"
#include "stream/clip.hpp"
#include "stream/head_model.hpp"

namespace fayin::render {
namespace {

// Multisampling as the browser's antialias: true on a GPU; llvmpipe supports it and it costs less than the
// rest of the frame at these sizes (docs/render.md has the figures).
constexpr GLint kWantedSamples = 4;

// The lights of head_view.js addLights: a hemisphere light (sky white, ground 0x8d7f78, intensity 1.1, sky
// towards +z) and a directional headlight of intensity 1.4 at the camera, pointing at the target. Colours are
// linear (0x8d7f78 decoded from sRGB).
constexpr float kHemisphereIntensity = 1.1f;
constexpr float kHeadlightIntensity = 1.4f;
constexpr std::array<float, 3> kGroundLinear = {0.2664f, 0.2122f, 0.1878f};

// MeshStandardMaterial as GLTFLoader makes it from fayin's glb (metallic 0, roughness 0.7), lit as three.js
// r187 lights it: Lambert diffuse over π, GGX specular with Smith-correlated visibility and Schlick's Fresnel
// (f0 = 0.04), the hemisphere light as indirect diffuse less what the specular lobe reflects (DFGApprox), then
// linear to sRGB in the shader; blending works on the encoded values, as on the browser's canvas.
constexpr const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec3 position_mm;
layout(location = 1) in vec3 normal;
uniform mat4 view_projection;
out vec3 v_position;
out vec3 v_normal;
void main() {
  v_position = position_mm;
  v_normal = normal;
  gl_Position = view_projection * vec4(position_mm, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 300 es
precision highp float;
in vec3 v_position;
in vec3 v_normal;
uniform vec4 base_color;  // linear rgb, opacity
uniform vec3 eye_mm;
uniform vec3 light_direction;  // towards the headlight
uniform vec3 headlight;
uniform vec3 sky;
uniform vec3 ground;
out vec4 color;
const float PI = 3.141592653589793;
const float roughness = 0.7;
const vec3 f0 = vec3(0.04);

vec3 fresnel(float vh) {
  float f = exp2((-5.55473 * vh - 6.98316) * vh);
  return f0 * (1.0 - f) + f;
}
float ggx(float alpha, float nh) {
  float a2 = alpha * alpha;
  float d = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (PI * d * d);
}
float smith_correlated(float alpha, float nl, float nv) {
  float a2 = alpha * alpha;
  float gv = nl * sqrt(a2 + (1.0 - a2) * nv * nv);
  float gl = nv * sqrt(a2 + (1.0 - a2) * nl * nl);
  return 0.5 / max(gv + gl, 1e-6);
}
vec3 srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(eye_mm - v_position);
  vec3 l = light_direction;
  vec3 h = normalize(l + v);
  float nl = clamp(dot(n, l), 0.0, 1.0);
  float nv = clamp(dot(n, v), 0.0, 1.0);
  float nh = clamp(dot(n, h), 0.0, 1.0);
  float vh = clamp(dot(v, h), 0.0, 1.0);
  float alpha = roughness * roughness;
  vec3 albedo = base_color.rgb / PI;
  vec3 f = fresnel(vh);
  vec3 direct = nl * headlight * (albedo * (1.0 - f) + f * smith_correlated(alpha, nl, nv) * ggx(alpha, nh));
  // DFGApprox (Karis 2014), as three.js: the share of indirect light the specular lobe takes.
  vec4 r = roughness * vec4(-1.0, -0.0275, -0.572, 0.022) + vec4(1.0, 0.0425, 1.04, -0.04);
  float a004 = min(r.x * r.x, exp2(-9.28 * nv)) * r.x + r.y;
  vec2 fab = vec2(-1.04, 1.04) * a004 + r.zw;
  vec3 single_scattering = f0 * fab.x + fab.y;
  vec3 irradiance = mix(ground, sky, 0.5 * n.z + 0.5);
  vec3 indirect = irradiance * albedo * (1.0 - single_scattering);
  color = vec4(srgb(direct + indirect), base_color.a);
}
)";

// The cutaway's flat pass (docs/render.md, "The midsagittal cutaway"): positions shifted by shift_y along y (a
// part cut at y = c is drawn shifted by -c, so that every cut lies in the plane y = 0), fragments above
// keep_below_y discarded (the removed half of the head), one flat sRGB colour.
constexpr const char* kFlatVertexShader = R"(#version 300 es
layout(location = 0) in vec3 position_mm;
uniform mat4 view_projection;
uniform float shift_y;
out float v_y;
void main() {
  vec3 p = position_mm + vec3(0.0, shift_y, 0.0);
  v_y = p.y;
  gl_Position = view_projection * vec4(p, 1.0);
}
)";

constexpr const char* kFlatFragmentShader = R"(#version 300 es
precision highp float;
in float v_y;
uniform float keep_below_y;
uniform vec4 flat_color;
out vec4 color;
void main() {
  if (v_y > keep_below_y) discard;
  color = flat_color;
}
)";

// keep_below_y when nothing is to be discarded.
constexpr float kKeepEverything = 1.0e9f;
// Half the side of the square cap quad drawn over the whole cut plane, mm: far beyond any view.
constexpr float kCapQuadHalfMm = 2000.0f;
// Half the width of the cut's outlines, in pixels of the view.
constexpr float kOutlineHalfWidthPx = 0.8f;
// Palate contact in the cutaway (deform/palate_contact.hpp), as the browser's mid view and contact grid show it:
// a disc on the palate's cut at each row's two middle electrodes (the ones the cut passes between), the tongue's
// red where either is touched, pale where neither is; on a contact sheet also the whole 62-electrode grid in the
// panel's top right corner, rows from the teeth (top) to the soft palate, as web/js/ui/epg_grid.js draws it.
constexpr float kContactMarkRadiusMm = 1.1f;
constexpr std::array<std::uint8_t, 3> kContactOnSrgb = {0xc0, 0x39, 0x2b};
constexpr std::array<std::uint8_t, 3> kContactOffSrgb = {0xf4, 0xec, 0xd8};
constexpr std::array<std::uint8_t, 3> kContactRimSrgb = {0x5c, 0x4b, 0x40};
constexpr int kDiscSegments = 16;
constexpr int kGridPitchPx = 6;   // between electrode centres on a sheet panel's grid
constexpr int kGridMarginPx = 4;  // from the panel's edges and around the electrodes
constexpr float kGridDiscRadiusPx = 2.3f;
constexpr std::array<std::uint8_t, 3> kGridBackgroundSrgb = {0xfb, 0xf8, 0xf2};

// A disc of radius r about (x, z) on the plane y = 0, as kDiscSegments triangles appended to xyz.
void disc_triangles(const Eigen::Vector2f& at, float r, std::vector<float>& xyz) {
  for (int k = 0; k < kDiscSegments; ++k) {
    const float a0 = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k) / kDiscSegments;
    const float a1 = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k + 1) / kDiscSegments;
    xyz.insert(xyz.end(), {at.x(), 0.0f, at.y(), at.x() + r * std::cos(a0), 0.0f, at.y() + r * std::sin(a0), at.x() + r * std::cos(a1),
                           0.0f, at.y() + r * std::sin(a1)});
  }
}

struct GpuPart {
  GLuint vao = 0;
  GLuint positions = 0;
  GLuint normals = 0;
  GLuint indices = 0;
  GLsizei index_count = 0;
  mesh::Part part = mesh::Part::face;
  // The cutaway's stencil pass: the triangles with the mesh's holes closed by fans around their centroids, which
  // upload() appends to the positions (hole_loops.size() of them after the vertex_count vertices).
  GLuint stencil_vao = 0;
  GLuint stencil_indices = 0;
  GLsizei stencil_index_count = 0;
  std::vector<std::vector<int>> hole_loops;
  // Where the cutaway cuts the part and which triangles it cuts: y = 0 and all of them, but for the teeth the
  // plane through the right central incisor and that tooth alone (the midline falls in the gap between the
  // central incisors; docs/render.md).
  float cut_y_mm = 0.0f;
  mesh::Triangles cut_triangles;
};

struct Target {
  int width = 0, height = 0;
  GLuint multisampled = 0, resolved = 0;                 // framebuffers
  GLuint color_ms = 0, depth_stencil_ms = 0, color = 0;  // renderbuffers
};

std::string gl_error_text(GLenum e) { return fmt::format("GL error 0x{:04x}", static_cast<unsigned>(e)); }

// The cut of a dentition: the right central incisor (the connected shell that holds the most anterior rest vertex
// right of the midline), cut by the plane through the middle of its y range. The other teeth are left out of the
// cut: none of them is near the midline, and a neighbour's edge grazing the plane would only add a sliver. A
// dentition modelled as one shell across the midline is cut at its middle, about y = 0. The teeth are rigid and
// turn about a lateral axis, so the plane holds for every frame.
struct IncisorCut {
  float y_mm = 0.0f;
  mesh::Triangles shell;
};

IncisorCut incisor_cut(const mesh::PartMesh& teeth) {
  Eigen::Index front = -1;
  for (Eigen::Index v = 0; v < teeth.vertices_mm.rows(); ++v)
    if (teeth.vertices_mm(v, 1) < 0.0 && (front < 0 || teeth.vertices_mm(v, 0) > teeth.vertices_mm(front, 0))) front = v;
  if (front < 0) return {0.0f, teeth.triangles};
  for (mesh::Triangles& shell : mesh::components(teeth.triangles, teeth.vertices_mm.rows())) {
    if (!(shell.array() == static_cast<int>(front)).any()) continue;
    double lo = teeth.vertices_mm(front, 1), hi = lo;
    for (Eigen::Index i = 0; i < shell.size(); ++i) {
      const double y = teeth.vertices_mm(shell.data()[i], 1);
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    return {static_cast<float>(0.5 * (lo + hi)), std::move(shell)};
  }
  return {static_cast<float>(teeth.vertices_mm(front, 1)), teeth.triangles};
}

// Each segment as a quad (two triangles) of width 2 half_mm in the plane y = 0, lengthened by half_mm at each
// end so that consecutive segments join without a notch.
void outline_quads(const std::vector<CutSegment>& segments, float half_mm, std::vector<float>& out) {
  for (const CutSegment& s : segments) {
    const Eigen::Vector2f along = s.b_mm - s.a_mm;
    const float length = along.norm();
    if (!(length > 1e-6f)) continue;
    const Eigen::Vector2f d = along / length * half_mm, n(-d.y(), d.x());
    const Eigen::Vector2f a = s.a_mm - d, b = s.b_mm + d;
    const Eigen::Vector2f corners[6] = {a - n, b - n, b + n, a - n, b + n, a + n};
    for (const Eigen::Vector2f& c : corners) out.insert(out.end(), {c.x(), 0.0f, c.y()});
  }
}

std::expected<GLuint, std::string> compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok) return shader;
  char log[1024] = {};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  glDeleteShader(shader);
  return std::unexpected(std::string(kind == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log);
}

}  // namespace

struct Renderer::Gl {
  std::unique_ptr<EglContext> egl;
  GLuint program = 0;
  GLint u_view_projection = -1, u_base_color = -1, u_eye = -1, u_light_direction = -1, u_headlight = -1, u_sky = -1, u_ground = -1;
  GLuint flat = 0;  // the cutaway's program
  GLint u_flat_view_projection = -1, u_flat_shift_y = -1, u_flat_keep_below_y = -1, u_flat_color = -1;
  GLuint scratch_vao = 0, scratch = 0;  // the cutaway's caps, airway and outlines, written for each draw
  GLint samples = 1;
  Target target;
  // The head whose triangles are in the index buffers: held, so that its address names it while it is cached.
  std::shared_ptr<const stream::HeadModel> head;
  std::vector<GpuPart> parts;
  // The frame last posed, for the cutaway's contours and airway.
  std::vector<PosedPart> posed;
  float jaw_angle_rad = 0.0f;
  std::uint64_t palate_contacts = 0;  // of the frame posed (bit i: head->binding.epg.electrodes[i])
  // The sheet's labels: null, and why, when the font cannot be opened.
  std::unique_ptr<LabelFont> font;
  std::string labels_off_reason;

  ~Gl() {
    release_head();
    release_target();
    if (scratch != 0) glDeleteBuffers(1, &scratch);
    if (scratch_vao != 0) glDeleteVertexArrays(1, &scratch_vao);
    if (flat != 0) glDeleteProgram(flat);
    if (program != 0) glDeleteProgram(program);
  }

  void release_head() {
    for (GpuPart& p : parts) {
      GLuint arrays[] = {p.vao, p.stencil_vao};
      glDeleteVertexArrays(2, arrays);
      GLuint buffers[] = {p.positions, p.normals, p.indices, p.stencil_indices};
      glDeleteBuffers(4, buffers);
    }
    parts.clear();
    posed.clear();
    head.reset();
  }

  void release_target() {
    if (target.width == 0) return;
    GLuint framebuffers[] = {target.multisampled, target.resolved};
    glDeleteFramebuffers(2, framebuffers);
    GLuint renderbuffers[] = {target.color_ms, target.depth_stencil_ms, target.color};
    glDeleteRenderbuffers(3, renderbuffers);
    target = {};
  }

  static std::expected<GLuint, std::string> link_program(const char* vertex, const char* fragment) {
    auto vs = compile(GL_VERTEX_SHADER, vertex);
    if (!vs) return std::unexpected(vs.error());
    auto fs = compile(GL_FRAGMENT_SHADER, fragment);
    if (!fs) {
      glDeleteShader(*vs);
      return std::unexpected(fs.error());
    }
    const GLuint linked = glCreateProgram();
    glAttachShader(linked, *vs);
    glAttachShader(linked, *fs);
    glLinkProgram(linked);
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = 0;
    glGetProgramiv(linked, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      glGetProgramInfoLog(linked, sizeof log, nullptr, log);
      glDeleteProgram(linked);
      return std::unexpected(std::string("shader program: ") + log);
    }
    return linked;
  }

  std::expected<void, std::string> link() {
    auto lit = link_program(kVertexShader, kFragmentShader);
    if (!lit) return std::unexpected(lit.error());
    program = *lit;
    auto cutaway = link_program(kFlatVertexShader, kFlatFragmentShader);
    if (!cutaway) return std::unexpected(cutaway.error());
    flat = *cutaway;
    u_flat_view_projection = glGetUniformLocation(flat, "view_projection");
    u_flat_shift_y = glGetUniformLocation(flat, "shift_y");
    u_flat_keep_below_y = glGetUniformLocation(flat, "keep_below_y");
    u_flat_color = glGetUniformLocation(flat, "flat_color");
    glGenVertexArrays(1, &scratch_vao);
    glGenBuffers(1, &scratch);
    glBindVertexArray(scratch_vao);
    glBindBuffer(GL_ARRAY_BUFFER, scratch);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(0);
    glBindVertexArray(0);
    u_view_projection = glGetUniformLocation(program, "view_projection");
    u_base_color = glGetUniformLocation(program, "base_color");
    u_eye = glGetUniformLocation(program, "eye_mm");
    u_light_direction = glGetUniformLocation(program, "light_direction");
    u_headlight = glGetUniformLocation(program, "headlight");
    u_sky = glGetUniformLocation(program, "sky");
    u_ground = glGetUniformLocation(program, "ground");
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::clamp(max_samples, 1, kWantedSamples);
    return {};
  }

  // A framebuffer of width x height (multisampled colour and depth with stencil, resolved into a plain colour
  // buffer).
  std::expected<void, std::string> use_target(int width, int height) {
    if (target.width != width || target.height != height) {
      release_target();
      target.width = width;
      target.height = height;
      glGenRenderbuffers(1, &target.color_ms);
      glBindRenderbuffer(GL_RENDERBUFFER, target.color_ms);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
      glGenRenderbuffers(1, &target.depth_stencil_ms);
      glBindRenderbuffer(GL_RENDERBUFFER, target.depth_stencil_ms);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width, height);
      glGenFramebuffers(1, &target.multisampled);
      glBindFramebuffer(GL_FRAMEBUFFER, target.multisampled);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target.color_ms);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, target.depth_stencil_ms);
      const GLenum ms_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
      glGenRenderbuffers(1, &target.color);
      glBindRenderbuffer(GL_RENDERBUFFER, target.color);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
      glGenFramebuffers(1, &target.resolved);
      glBindFramebuffer(GL_FRAMEBUFFER, target.resolved);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target.color);
      const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
      if (ms_status != GL_FRAMEBUFFER_COMPLETE || status != GL_FRAMEBUFFER_COMPLETE) {
        release_target();
        return std::unexpected(fmt::format("framebuffer {}x{} incomplete (0x{:04x}, 0x{:04x})", width, height,
                                           static_cast<unsigned>(ms_status), static_cast<unsigned>(status)));
      }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, target.multisampled);
    glViewport(0, 0, width, height);
    glClearColor(kBackgroundSrgb[0] / 255.0f, kBackgroundSrgb[1] / 255.0f, kBackgroundSrgb[2] / 255.0f, 1.0f);
    glDepthMask(GL_TRUE);
    glStencilMask(0xff);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    return {};
  }

  // Index buffers for the clip's head, made once per head.
  void use_head(const std::shared_ptr<const stream::HeadModel>& model) {
    if (head == model) return;
    release_head();
    head = model;
    for (const mesh::PartMesh& m : model->head.parts) {
      GpuPart& p = parts.emplace_back();
      p.part = m.part;
      glGenVertexArrays(1, &p.vao);
      glBindVertexArray(p.vao);
      GLuint buffers[3];
      glGenBuffers(3, buffers);
      p.positions = buffers[0];
      p.normals = buffers[1];
      p.indices = buffers[2];
      glBindBuffer(GL_ARRAY_BUFFER, p.positions);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(0);
      glBindBuffer(GL_ARRAY_BUFFER, p.normals);
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(1);
      std::vector<GLuint> indices(static_cast<std::size_t>(m.triangles.size()));
      for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
        for (int k = 0; k < 3; ++k) indices[static_cast<std::size_t>(t * 3 + k)] = static_cast<GLuint>(m.triangles(t, k));
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, p.indices);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)), indices.data(), GL_STATIC_DRAW);
      p.index_count = static_cast<GLsizei>(indices.size());

      p.cut_triangles = m.triangles;
      if (m.part == mesh::Part::upper_teeth || m.part == mesh::Part::lower_teeth) {
        IncisorCut cut = incisor_cut(m);
        p.cut_y_mm = cut.y_mm;
        p.cut_triangles = std::move(cut.shell);
      }
      p.hole_loops = boundary_loops(p.cut_triangles);
      const mesh::Triangles fans = hole_fans(p.hole_loops, static_cast<int>(m.vertices_mm.rows()));
      std::vector<GLuint> stencil;
      for (const mesh::Triangles* t : std::array<const mesh::Triangles*, 2>{&p.cut_triangles, &fans})
        for (Eigen::Index r = 0; r < t->rows(); ++r)
          for (int k = 0; k < 3; ++k) stencil.push_back(static_cast<GLuint>((*t)(r, k)));
      glGenVertexArrays(1, &p.stencil_vao);
      glBindVertexArray(p.stencil_vao);
      glBindBuffer(GL_ARRAY_BUFFER, p.positions);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(0);
      glGenBuffers(1, &p.stencil_indices);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, p.stencil_indices);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(stencil.size() * sizeof(GLuint)), stencil.data(), GL_STATIC_DRAW);
      p.stencil_index_count = static_cast<GLsizei>(stencil.size());
    }
    glBindVertexArray(0);
  }

  // The posed positions (with the centroids of the holes the cutaway closes after them) and normals.
  void upload() {
    for (std::size_t i = 0; i < parts.size(); ++i) {
      std::vector<float> positions = posed[i].positions_mm;
      const std::vector<float> centroids = loop_centroids(positions, parts[i].hole_loops);
      positions.insert(positions.end(), centroids.begin(), centroids.end());
      glBindBuffer(GL_ARRAY_BUFFER, parts[i].positions);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size() * sizeof(float)), positions.data(), GL_STREAM_DRAW);
      glBindBuffer(GL_ARRAY_BUFFER, parts[i].normals);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(posed[i].normals.size() * sizeof(float)), posed[i].normals.data(),
                   GL_STREAM_DRAW);
    }
  }

  // Draws the uploaded head from a camera into the viewport (x, y from the bottom-left, GL's convention): the
  // occluding parts into depth only, then the opaque parts with depth writes, then the translucent ones in render
  // order, blended without depth writes, as three.js orders them. The mid camera draws the cutaway instead.
  void draw(Camera camera, int x, int y, int width, int height, bool epg_grid = false) {
    if (camera == Camera::mid) return draw_cutaway(camera, x, y, width, height, epg_grid);
    glViewport(x, y, width, height);
    glUseProgram(program);
    const Eigen::Matrix4f vp = view_projection(camera, width, height);
    glUniformMatrix4fv(u_view_projection, 1, GL_FALSE, vp.data());
    const CameraSpec& spec = camera_spec(camera);
    glUniform3fv(u_eye, 1, spec.eye_mm.data());
    const Eigen::Vector3f towards_light = (spec.eye_mm - spec.target_mm).normalized();
    glUniform3fv(u_light_direction, 1, towards_light.data());
    glUniform3f(u_headlight, kHeadlightIntensity, kHeadlightIntensity, kHeadlightIntensity);
    glUniform3f(u_sky, kHemisphereIntensity, kHemisphereIntensity, kHemisphereIntensity);
    glUniform3f(u_ground, kGroundLinear[0] * kHemisphereIntensity, kGroundLinear[1] * kHemisphereIntensity,
                kGroundLinear[2] * kHemisphereIntensity);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    // Every material is single-sided (glTF doubleSided false; head_view.js draws the face FrontSide too).
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);

    std::vector<std::pair<const GpuPart*, PartStyle>> translucent;
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    for (const GpuPart& p : parts)
      if (const PartStyle style = part_style(p.part, camera); style.occludes) draw_part(p, style);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    for (const GpuPart& p : parts) {
      const PartStyle style = part_style(p.part, camera);
      if (style.translucent) {
        translucent.emplace_back(&p, style);
        continue;
      }
      draw_part(p, style);
    }
    std::ranges::stable_sort(translucent, {}, [](const auto& entry) { return entry.second.render_order; });
    glEnable(GL_BLEND);
    // Colour blends over what is behind it; alpha accumulates towards 1 (src + dst·(1 − src)), so the opaque
    // background keeps alpha 1 under the translucent face (DESIGN §6) and the PNG has no holes.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const auto& [p, style] : translucent) draw_part(*p, style);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // The midsagittal cutaway (docs/render.md): every part's cut by the plane y = 0 (the teeth's by the plane through
  // the right central incisor, drawn shifted onto y = 0), the left half (y > 0) discarded, each cut face capped by
  // the stencil parity test, flat in the part's colour, in section_order(), then outlined. The face's cap is the
  // head's flesh less the airway (airway.hpp). Nothing behind the cut is drawn: the caps cover the whole head.
  void draw_cutaway(Camera camera, int x, int y, int width, int height, bool epg_grid) {
    glViewport(x, y, width, height);
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, width, height);
    glUseProgram(flat);
    const Eigen::Matrix4f vp = view_projection(camera, width, height);
    glUniformMatrix4fv(u_flat_view_projection, 1, GL_FALSE, vp.data());
    glUniform1f(u_flat_shift_y, 0.0f);
    glUniform1f(u_flat_keep_below_y, kKeepEverything);
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glEnable(GL_STENCIL_TEST);
    // The outlines' half width in mm of the cut plane: the plane is camera_spec's eye distance away.
    const float distance_mm = std::abs(camera_spec(camera).eye_mm.y());
    const float mm_per_px =
        2.0f * distance_mm * std::tan(kFieldOfViewDeg * std::numbers::pi_v<float> / 360.0f) / static_cast<float>(height);
    const float half_mm = kOutlineHalfWidthPx * mm_per_px;

    const auto index_of = [&](mesh::Part part) -> std::optional<std::size_t> {
      for (std::size_t i = 0; i < parts.size(); ++i)
        if (parts[i].part == part) return i;
      return std::nullopt;
    };
    std::vector<float> quads;
    if (const auto face = index_of(mesh::Part::face)) {
      const SectionStyle style = section_style(mesh::Part::face);
      stencil_parity(parts[*face], 1);
      // Bit 2: inside the airway. The flesh is where bit 1 is set and bit 2 is not.
      const std::vector<Eigen::Vector2f> airway = airway_outline_mm(jaw_angle_rad, head->head.jaw_hinge_mm, head->head.jaw_axis);
      std::vector<float> fan;
      for (const Eigen::Vector2f& p : airway) fan.insert(fan.end(), {p.x(), 0.0f, p.y()});
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      glStencilMask(2);
      glStencilFunc(GL_ALWAYS, 0, 2);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
      draw_flat(fan, GL_TRIANGLE_FAN, style.cap_srgb);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
      glStencilFunc(GL_EQUAL, 1, 3);
      draw_cap(style.cap_srgb);
      // The airway's walls, where they border flesh (the parts' caps cover the rest of them later).
      std::vector<CutSegment> walls;
      for (std::size_t i = 0; i < airway.size(); ++i) walls.push_back({airway[i], airway[(i + 1) % airway.size()]});
      quads.clear();
      outline_quads(walls, half_mm, quads);
      glStencilFunc(GL_EQUAL, 1, 1);
      draw_flat(quads, GL_TRIANGLES, style.outline_srgb);
      // The skin's profile, before the lips' caps, which cover its run into the mouth opening.
      glDisable(GL_STENCIL_TEST);
      quads.clear();
      outline_quads(cut_segments(posed[*face].positions_mm, parts[*face].cut_triangles, 0.0f), half_mm, quads);
      draw_flat(quads, GL_TRIANGLES, style.outline_srgb);
      glEnable(GL_STENCIL_TEST);
    }
    // The tongue's kept half seen through the cut, paler than its section: where its sides rise above the
    // midline (braced against the palate's margins, deform/tongue_sides.hpp) they show above the section, and
    // where they drop (l) nothing does. Every cap drawn after it covers it.
    if (const auto tongue = index_of(mesh::Part::tongue)) {
      glDisable(GL_STENCIL_TEST);
      glUniform1f(u_flat_keep_below_y, 0.0f);
      const std::array<std::uint8_t, 3> tint = tongue_side_srgb();
      glUniform4f(u_flat_color, tint[0] / 255.0f, tint[1] / 255.0f, tint[2] / 255.0f, 1.0f);
      glBindVertexArray(parts[*tongue].stencil_vao);
      glDrawElements(GL_TRIANGLES, parts[*tongue].stencil_index_count, GL_UNSIGNED_INT, nullptr);
      glUniform1f(u_flat_keep_below_y, kKeepEverything);
      glEnable(GL_STENCIL_TEST);
    }
    for (const mesh::Part part : section_order()) {
      const auto i = index_of(part);
      if (part == mesh::Part::face || !i) continue;
      stencil_parity(parts[*i], 1);
      glStencilFunc(GL_EQUAL, 1, 1);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
      draw_cap(section_style(part).cap_srgb);
    }
    // Every cut's outline over every cap: where the tongue meets the palate or the teeth both outlines show.
    glDisable(GL_STENCIL_TEST);
    for (const mesh::Part part : section_order()) {
      const auto i = index_of(part);
      if (part == mesh::Part::face || !i) continue;
      quads.clear();
      outline_quads(cut_segments(posed[*i].positions_mm, parts[*i].cut_triangles, parts[*i].cut_y_mm), half_mm, quads);
      draw_flat(quads, GL_TRIANGLES, section_style(part).outline_srgb);
    }
    draw_palate_marks(half_mm);
    if (epg_grid) draw_epg_grid(x, y, width, height);
    glStencilMask(0xff);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glEnable(GL_CULL_FACE);
  }

  // The middle electrodes of each EPG row as discs on the palate's cut, rimmed; the flat program and the cutaway's
  // view-projection are in use.
  void draw_palate_marks(float rim_mm) {
    const std::vector<deform::Electrode>& electrodes = head->binding.epg.electrodes;
    std::vector<float> rims, off, on;
    for (std::size_t i = 0; i < electrodes.size(); ++i) {
      const deform::Electrode& e = electrodes[i];
      // The row's second middle electrode draws the row's disc, midway between it and the one before it (bit
      // order: across the row), lit if either is touched.
      if (e.column != deform::epg_row_size(e.row) / 2) continue;
      const deform::Electrode& pair = electrodes[i - 1];
      const Eigen::Vector2f at{static_cast<float>((e.position_mm.x() + pair.position_mm.x()) / 2),
                               static_cast<float>((e.position_mm.z() + pair.position_mm.z()) / 2)};
      const bool lit = ((palate_contacts >> i) & 1) != 0 || ((palate_contacts >> (i - 1)) & 1) != 0;
      disc_triangles(at, kContactMarkRadiusMm + 2 * rim_mm, rims);
      disc_triangles(at, kContactMarkRadiusMm, lit ? on : off);
    }
    draw_flat(rims, GL_TRIANGLES, kContactRimSrgb);
    draw_flat(off, GL_TRIANGLES, kContactOffSrgb);
    draw_flat(on, GL_TRIANGLES, kContactOnSrgb);
  }

  // The 62-electrode grid in the top right corner of the viewport (x, y from the bottom-left), in pixels.
  void draw_epg_grid(int x, int y, int width, int height) {
    const std::vector<deform::Electrode>& electrodes = head->binding.epg.electrodes;
    if (electrodes.empty()) return;
    constexpr int kColumns = 8;
    const int w = 2 * kGridMarginPx + (kColumns - 1) * kGridPitchPx + 2 * static_cast<int>(std::ceil(kGridDiscRadiusPx));
    const int h = 2 * kGridMarginPx + (deform::kEpgRows - 1) * kGridPitchPx + 2 * static_cast<int>(std::ceil(kGridDiscRadiusPx));
    const int gx = x + width - w - kGridMarginPx, gy = y + height - h - kGridMarginPx;
    glViewport(gx, gy, w, h);
    glScissor(gx, gy, w, h);
    // Pixels of the inset (x right, z up, on the plane y = 0) to clip space.
    Eigen::Matrix4f to_clip = Eigen::Matrix4f::Zero();
    to_clip(0, 0) = 2.0f / static_cast<float>(w);
    to_clip(0, 3) = -1.0f;
    to_clip(1, 2) = 2.0f / static_cast<float>(h);
    to_clip(1, 3) = -1.0f;
    to_clip(3, 3) = 1.0f;
    glUniformMatrix4fv(u_flat_view_projection, 1, GL_FALSE, to_clip.data());
    const float fw = static_cast<float>(w), fh = static_cast<float>(h);
    draw_flat({0, 0, 0, fw, 0, 0, 0, 0, fh, fw, 0, fh}, GL_TRIANGLE_STRIP, kContactRimSrgb);
    draw_flat({1, 0, 1, fw - 1, 0, 1, 1, 0, fh - 1, fw - 1, 0, fh - 1}, GL_TRIANGLE_STRIP, kGridBackgroundSrgb);
    std::vector<float> rims, off, on;
    const float first = static_cast<float>(kGridMarginPx) + std::ceil(kGridDiscRadiusPx);
    for (std::size_t i = 0; i < electrodes.size(); ++i) {
      const deform::Electrode& e = electrodes[i];
      // Seen from below, as EPG is drawn: the speaker's right (column 0) on the viewer's left; short rows centred.
      const float indent = static_cast<float>(kColumns - deform::epg_row_size(e.row)) / 2.0f;
      const Eigen::Vector2f at{first + (indent + static_cast<float>(e.column)) * kGridPitchPx,
                               fh - first - static_cast<float>(e.row * kGridPitchPx)};
      const bool lit = ((palate_contacts >> i) & 1) != 0;
      disc_triangles(at, kGridDiscRadiusPx, rims);
      disc_triangles(at, kGridDiscRadiusPx - 0.8f, lit ? on : off);
    }
    draw_flat(rims, GL_TRIANGLES, kContactRimSrgb);
    draw_flat(off, GL_TRIANGLES, kGridBackgroundSrgb);
    draw_flat(on, GL_TRIANGLES, kContactOnSrgb);
  }

  // Sets stencil bit `bit` where the part's cut plane lies inside it: the part (holes closed) drawn with the half
  // beyond the plane discarded, each fragment inverting the bit, leaves it set where a ray from the eye through
  // the plane crosses the part's surface an odd number of times behind it. Colour and depth are left alone.
  void stencil_parity(const GpuPart& p, GLuint bit) {
    glStencilMask(0xff);
    glClear(GL_STENCIL_BUFFER_BIT);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glStencilMask(bit);
    glStencilFunc(GL_ALWAYS, 0, bit);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
    glUniform1f(u_flat_shift_y, -p.cut_y_mm);
    glUniform1f(u_flat_keep_below_y, 0.0f);
    glBindVertexArray(p.stencil_vao);
    glDrawElements(GL_TRIANGLES, p.stencil_index_count, GL_UNSIGNED_INT, nullptr);
    glUniform1f(u_flat_shift_y, 0.0f);
    glUniform1f(u_flat_keep_below_y, kKeepEverything);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  }

  // A quad over the whole cut plane, where the stencil test lets it through.
  void draw_cap(const std::array<std::uint8_t, 3>& srgb) {
    const float h = kCapQuadHalfMm;
    const std::vector<float> quad = {-h, 0.0f, -h, h, 0.0f, -h, -h, 0.0f, h, h, 0.0f, h};
    draw_flat(quad, GL_TRIANGLE_STRIP, srgb);
  }

  // Positions (x, y, z triples) drawn with the flat program in one colour.
  void draw_flat(const std::vector<float>& xyz, GLenum mode, const std::array<std::uint8_t, 3>& srgb) {
    if (xyz.empty()) return;
    glUniform4f(u_flat_color, srgb[0] / 255.0f, srgb[1] / 255.0f, srgb[2] / 255.0f, 1.0f);
    glBindVertexArray(scratch_vao);
    glBindBuffer(GL_ARRAY_BUFFER, scratch);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)), xyz.data(), GL_STREAM_DRAW);
    glDrawArrays(mode, 0, static_cast<GLsizei>(xyz.size() / 3));
  }

  void draw_part(const GpuPart& p, const PartStyle& style) {
    glUniform4f(u_base_color, style.rgb[0], style.rgb[1], style.rgb[2], style.opacity);
    glBindVertexArray(p.vao);
    glDrawElements(GL_TRIANGLES, p.index_count, GL_UNSIGNED_INT, nullptr);
  }

  // Resolves the multisampled framebuffer and reads it, rows top to bottom.
  std::expected<Image, std::string> read() {
    const int w = target.width, h = target.height;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target.multisampled);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.resolved);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target.resolved);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    Image bottom_up{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)};
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.rgba.data());
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) return std::unexpected("draw: " + gl_error_text(e));
    Image image{w, h, std::vector<std::uint8_t>(bottom_up.rgba.size())};
    const std::size_t row = static_cast<std::size_t>(w) * 4;
    for (int r = 0; r < h; ++r)
      std::memcpy(image.rgba.data() + image.offset(0, r), bottom_up.rgba.data() + bottom_up.offset(0, h - 1 - r), row);
    return image;
  }

  // Poses the clip's frame and uploads it.
  std::expected<void, RenderError> pose(const stream::Clip& clip, std::size_t frame) {
    auto decoded = decode_frame(clip, frame);
    if (!decoded) return std::unexpected(RenderError{RenderError::Kind::failed, "clip " + clip.id + ": " + decoded.error()});
    use_head(clip.head);
    posed = pose_head(*clip.head, *decoded);
    jaw_angle_rad = decoded->jaw_angle_rad;
    palate_contacts = frame < clip.palate_contacts.size() ? clip.palate_contacts[frame] : 0;
    upload();
    return {};
  }
};

Renderer::Renderer(std::unique_ptr<Gl> gl) : gl_(std::move(gl)) {}

Renderer::~Renderer() {
  // GL objects go while the context is still current; the context goes last (Gl's egl member is destroyed
  // after ~Gl's body).
}

std::expected<std::unique_ptr<Renderer>, std::string> Renderer::create() {
  auto egl = EglContext::create();
  if (!egl) return std::unexpected(egl.error());
  auto gl = std::make_unique<Gl>();
  gl->egl = std::move(*egl);
  if (auto linked = gl->link(); !linked) return std::unexpected(linked.error());
  auto font = LabelFont::open(label_font_path(), kSheetLabelPixelHeight);
  if (font)
    gl->font = std::move(*font);
  else
    gl->labels_off_reason = "no label font: " + font.error();
  return std::unique_ptr<Renderer>(new Renderer(std::move(gl)));
}

const std::string& Renderer::description() const { return gl_->egl->description(); }

const std::string& Renderer::labels_off_reason() const { return gl_->labels_off_reason; }

Camera camera_of(View view) {
  switch (view) {
    case View::front: return Camera::front;
    case View::side: return Camera::side;
    case View::mid: return Camera::mid;
    case View::both: break;
  }
  return Camera::front;
}

std::expected<Image, RenderError> Renderer::render_frame(const stream::Clip& clip, double t_s, View view, int width, int height) {
  if (auto bad = check_frame_request(clip, t_s, width, height)) return std::unexpected(*bad);
  if (auto posed = gl_->pose(clip, frame_at(clip, t_s)); !posed) return std::unexpected(posed.error());
  if (auto target = gl_->use_target(width, height); !target) return std::unexpected(RenderError{RenderError::Kind::failed, target.error()});
  if (view == View::both) {
    const int left = width / 2;
    gl_->draw(Camera::front, 0, 0, left, height);
    gl_->draw(Camera::side, left, 0, width - left, height);
  } else {
    gl_->draw(camera_of(view), 0, 0, width, height);
  }
  auto image = gl_->read();
  if (!image) return std::unexpected(RenderError{RenderError::Kind::failed, image.error()});
  return std::move(*image);
}

std::expected<Image, RenderError> Renderer::render_sheet(const stream::Clip& clip, std::span<const View> views) {
  if (auto bad = check_sheet_request(clip, views)) return std::unexpected(*bad);
  const SheetLayout layout = sheet_layout(clip, views);
  Image sheet{layout.width, layout.height, {}};
  sheet.rgba.resize(sheet.offset(0, sheet.height));
  for (std::size_t i = 0; i < sheet.rgba.size(); i += 4) std::memcpy(&sheet.rgba[i], kSheetGutterRgba.data(), 4);
  for (const SheetCell& cell : layout.cells) {
    if (auto posed = gl_->pose(clip, cell.frame); !posed) return std::unexpected(posed.error());
    for (std::size_t k = 0; k < layout.views.size(); ++k) {
      if (auto target = gl_->use_target(kSheetCellWidth, kSheetCellHeight); !target)
        return std::unexpected(RenderError{RenderError::Kind::failed, target.error()});
      gl_->draw(camera_of(layout.views[k]), 0, 0, kSheetCellWidth, kSheetCellHeight, /*epg_grid=*/true);
      auto image = gl_->read();
      if (!image) return std::unexpected(RenderError{RenderError::Kind::failed, image.error()});
      blit(*image, sheet, layout.cell_x(cell), layout.panel_y(cell, k));
    }
    const int x0 = layout.cell_x(cell), y0 = layout.label_y(cell);
    for (int y = y0; y < y0 + kSheetLabelHeight; ++y)
      for (int x = x0; x < x0 + kSheetCellWidth; ++x) std::memcpy(&sheet.rgba[sheet.offset(x, y)], kSheetLabelRgba.data(), 4);
    if (!gl_->font) continue;
    // Centred, or from the strip's left edge when it is wider than the strip (the strip clips it).
    const std::string label = sheet_label(clip, cell.segment);
    const int x = x0 + std::max(kSheetLabelMarginPx, (kSheetCellWidth - gl_->font->width(label)) / 2);
    gl_->font->draw(sheet, label, x, y0 + kSheetLabelBaselinePx, kSheetLabelTextRgb,
                    {x0 + kSheetLabelMarginPx, y0, x0 + kSheetCellWidth - kSheetLabelMarginPx, y0 + kSheetLabelHeight});
  }
  return sheet;
}

namespace {

RenderResult encoded(std::expected<Image, RenderError> image) {
  if (!image) return std::unexpected(image.error());
  auto png = encode_png(*image);
  if (!png) return std::unexpected(RenderError{RenderError::Kind::failed, png.error()});
  return std::move(*png);
}

}  // namespace

RenderResult Renderer::frame_png(const stream::Clip& clip, double t_s, View view, int width, int height) {
  return encoded(render_frame(clip, t_s, view, width, height));
}

RenderResult Renderer::sheet_png(const stream::Clip& clip, std::span<const View> views) { return encoded(render_sheet(clip, views)); }

}  // namespace fayin::render
