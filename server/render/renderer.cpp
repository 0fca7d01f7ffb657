#include "render/renderer.hpp"

#include <GLES3/gl3.h>

#include <fmt/format.h>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "render/camera.hpp"
#include "render/egl_context.hpp"
#include "render/part_style.hpp"
#include "render/png.hpp"
#include "render/posed_head.hpp"
#include "stream/clip.hpp"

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

struct GpuPart {
  GLuint vao = 0;
  GLuint positions = 0;
  GLuint normals = 0;
  GLuint indices = 0;
  GLsizei index_count = 0;
  mesh::Part part = mesh::Part::face;
};

struct Target {
  int width = 0, height = 0;
  GLuint multisampled = 0, resolved = 0;         // framebuffers
  GLuint color_ms = 0, depth_ms = 0, color = 0;  // renderbuffers
};

std::string gl_error_text(GLenum e) { return fmt::format("GL error 0x{:04x}", static_cast<unsigned>(e)); }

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
  GLint samples = 1;
  Target target;
  // The head whose triangles are in the index buffers: held, so that its address names it while it is cached.
  std::shared_ptr<const stream::HeadModel> head;
  std::vector<GpuPart> parts;

  ~Gl() {
    release_head();
    release_target();
    if (program != 0) glDeleteProgram(program);
  }

  void release_head() {
    for (GpuPart& p : parts) {
      glDeleteVertexArrays(1, &p.vao);
      GLuint buffers[] = {p.positions, p.normals, p.indices};
      glDeleteBuffers(3, buffers);
    }
    parts.clear();
    head.reset();
  }

  void release_target() {
    if (target.width == 0) return;
    GLuint framebuffers[] = {target.multisampled, target.resolved};
    glDeleteFramebuffers(2, framebuffers);
    GLuint renderbuffers[] = {target.color_ms, target.depth_ms, target.color};
    glDeleteRenderbuffers(3, renderbuffers);
    target = {};
  }

  std::expected<void, std::string> link() {
    auto vs = compile(GL_VERTEX_SHADER, kVertexShader);
    if (!vs) return std::unexpected(vs.error());
    auto fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    if (!fs) {
      glDeleteShader(*vs);
      return std::unexpected(fs.error());
    }
    program = glCreateProgram();
    glAttachShader(program, *vs);
    glAttachShader(program, *fs);
    glLinkProgram(program);
    glDeleteShader(*vs);
    glDeleteShader(*fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[1024] = {};
      glGetProgramInfoLog(program, sizeof log, nullptr, log);
      return std::unexpected(std::string("shader program: ") + log);
    }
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

  // A framebuffer of width x height (multisampled colour and depth, resolved into a plain colour buffer).
  std::expected<void, std::string> use_target(int width, int height) {
    if (target.width != width || target.height != height) {
      release_target();
      target.width = width;
      target.height = height;
      glGenRenderbuffers(1, &target.color_ms);
      glBindRenderbuffer(GL_RENDERBUFFER, target.color_ms);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
      glGenRenderbuffers(1, &target.depth_ms);
      glBindRenderbuffer(GL_RENDERBUFFER, target.depth_ms);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
      glGenFramebuffers(1, &target.multisampled);
      glBindFramebuffer(GL_FRAMEBUFFER, target.multisampled);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, target.color_ms);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, target.depth_ms);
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
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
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
    }
    glBindVertexArray(0);
  }

  void upload(const std::vector<PosedPart>& posed) {
    for (std::size_t i = 0; i < parts.size(); ++i) {
      glBindBuffer(GL_ARRAY_BUFFER, parts[i].positions);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(posed[i].positions_mm.size() * sizeof(float)), posed[i].positions_mm.data(),
                   GL_STREAM_DRAW);
      glBindBuffer(GL_ARRAY_BUFFER, parts[i].normals);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(posed[i].normals.size() * sizeof(float)), posed[i].normals.data(),
                   GL_STREAM_DRAW);
    }
  }

  // Draws the uploaded head from a camera into the viewport (x, y from the bottom-left, GL's convention):
  // opaque parts first with depth writes, then the translucent ones in render order, blended without depth
  // writes, as three.js orders them.
  void draw(Camera camera, int x, int y, int width, int height) {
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
    upload(pose_head(*clip.head, *decoded));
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
  return std::unique_ptr<Renderer>(new Renderer(std::move(gl)));
}

const std::string& Renderer::description() const { return gl_->egl->description(); }

std::expected<Image, RenderError> Renderer::render_frame(const stream::Clip& clip, double t_s, View view, int width, int height) {
  if (auto bad = check_frame_request(clip, t_s, width, height)) return std::unexpected(*bad);
  if (auto posed = gl_->pose(clip, frame_at(clip, t_s)); !posed) return std::unexpected(posed.error());
  if (auto target = gl_->use_target(width, height); !target) return std::unexpected(RenderError{RenderError::Kind::failed, target.error()});
  if (view == View::both) {
    const int left = width / 2;
    gl_->draw(Camera::front, 0, 0, left, height);
    gl_->draw(Camera::side, left, 0, width - left, height);
  } else {
    gl_->draw(view == View::front ? Camera::front : Camera::side, 0, 0, width, height);
  }
  auto image = gl_->read();
  if (!image) return std::unexpected(RenderError{RenderError::Kind::failed, image.error()});
  return std::move(*image);
}

std::expected<Image, RenderError> Renderer::render_sheet(const stream::Clip& clip) {
  if (auto bad = check_sheet_request(clip)) return std::unexpected(*bad);
  const SheetLayout layout = sheet_layout(clip);
  Image sheet{layout.width, layout.height, {}};
  sheet.rgba.resize(sheet.offset(0, sheet.height));
  for (std::size_t i = 0; i < sheet.rgba.size(); i += 4) std::memcpy(&sheet.rgba[i], kSheetGutterRgba.data(), 4);
  for (const SheetCell& cell : layout.cells) {
    if (auto posed = gl_->pose(clip, cell.frame); !posed) return std::unexpected(posed.error());
    for (const Camera camera : {Camera::front, Camera::side}) {
      if (auto target = gl_->use_target(kSheetCellWidth, kSheetCellHeight); !target)
        return std::unexpected(RenderError{RenderError::Kind::failed, target.error()});
      gl_->draw(camera, 0, 0, kSheetCellWidth, kSheetCellHeight);
      auto image = gl_->read();
      if (!image) return std::unexpected(RenderError{RenderError::Kind::failed, image.error()});
      const int below = camera == Camera::side ? kSheetCellHeight + kSheetGutterPx : 0;
      blit(*image, sheet, layout.cell_x(cell), layout.cell_y(cell) + below);
    }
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

RenderResult Renderer::sheet_png(const stream::Clip& clip) { return encoded(render_sheet(clip)); }

}  // namespace fayin::render
