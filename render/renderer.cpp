#define GL_GLEXT_PROTOTYPES 1
#include "render/renderer.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <utility>

#include "physics/world.h"
#include "core/error.h"
#include "core/hash.h"

namespace pg::render {

uint64_t HashImage(const Image& img) {
  Hasher h;
  const int32_t dims[2] = {img.width, img.height};
  h.Bytes(dims, sizeof dims);
  h.Bytes(img.rgb.data(), img.rgb.size());
  return h.Digest();
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// Lighting, in world coordinates (z up; the camera looks along +y from y < 0). Directions point
// from the surface TOWARDS the light.
constexpr float kAmbient = 0.34f;
constexpr float kKeyStrength = 0.62f;
constexpr float kKeyDir[3] = {0.30f, -0.50f, 1.00f};  // above, behind the camera, a little right
constexpr float kFillStrength = 0.26f;
constexpr float kFillDir[3] = {-0.70f, -0.35f, 0.30f};  // low from the left

struct Vertex {
  float pos[3];
  float normal[3];
  float color[3];
};

// Geometry being assembled on the CPU, later one range of the shared vertex/index buffers.
struct Batch {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;

  // Appends triangles (local positions/normals) transformed by `xf`, with a flat colour.
  void Add(const std::vector<Eigen::Vector3d>& pos, const std::vector<Eigen::Vector3d>& nrm,
           const std::vector<uint32_t>& idx, const Eigen::Isometry3d& xf, const Eigen::Vector3d& rgb) {
    const uint32_t base = static_cast<uint32_t>(vertices.size());
    const Eigen::Matrix3d rot = xf.linear();
    for (size_t i = 0; i < pos.size(); ++i) {
      const Eigen::Vector3d p = xf * pos[i];
      const Eigen::Vector3d n = (rot * nrm[i]).normalized();
      Vertex v;
      for (int k = 0; k < 3; ++k) {
        v.pos[k] = static_cast<float>(p[k]);
        v.normal[k] = static_cast<float>(n[k]);
        v.color[k] = static_cast<float>(rgb[k]);
      }
      vertices.push_back(v);
    }
    for (uint32_t i : idx) indices.push_back(base + i);
  }
};

// Tessellated primitive in its own frame (URDF conventions: box centred, cylinder centred along z).
struct Prim {
  std::vector<Eigen::Vector3d> pos, nrm;
  std::vector<uint32_t> idx;
};

Prim MakeBox(const Eigen::Vector3d& size) {
  Prim p;
  const Eigen::Vector3d h = 0.5 * size;
  // For each axis and sign: a face with outward normal, counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // right-handed (axis, a, b)
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const uint32_t base = static_cast<uint32_t>(p.pos.size());
      const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        Eigen::Vector3d v;
        v[axis] = sign * h[axis];
        // For the negative face, swap the in-plane order to keep the winding outward.
        v[a] = (sign > 0 ? c[0] : c[1]) * h[a];
        v[b] = (sign > 0 ? c[1] : c[0]) * h[b];
        p.pos.push_back(v);
        p.nrm.push_back(n);
      }
      for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) p.idx.push_back(base + i);
    }
  }
  return p;
}

Prim MakeSphere(double r, int slices = 24, int stacks = 14) {
  Prim p;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = kPi * i / stacks;  // from +z down to -z
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * kPi * j / slices;
      const Eigen::Vector3d n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      p.pos.push_back(r * n);
      p.nrm.push_back(n);
    }
  }
  const uint32_t row = slices + 1;
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = i * row + j, b = a + row;
      if (i > 0) p.idx.insert(p.idx.end(), {a, b, a + 1});
      if (i < stacks - 1) p.idx.insert(p.idx.end(), {a + 1, b, b + 1});
    }
  }
  return p;
}

Prim MakeCylinder(double r, double len, int slices = 24) {
  Prim p;
  const double hz = 0.5 * len;
  // Side: two rings with radial normals.
  for (int j = 0; j <= slices; ++j) {
    const double phi = 2 * kPi * j / slices;
    const Eigen::Vector3d n(std::cos(phi), std::sin(phi), 0);
    p.pos.push_back(Eigen::Vector3d(r * n.x(), r * n.y(), -hz));
    p.nrm.push_back(n);
    p.pos.push_back(Eigen::Vector3d(r * n.x(), r * n.y(), hz));
    p.nrm.push_back(n);
  }
  for (int j = 0; j < slices; ++j) {
    const uint32_t a = 2 * j;
    p.idx.insert(p.idx.end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
  }
  // Caps: a centre vertex and a ring each.
  for (int sign = -1; sign <= 1; sign += 2) {
    const Eigen::Vector3d n(0, 0, sign);
    const uint32_t centre = static_cast<uint32_t>(p.pos.size());
    p.pos.push_back(Eigen::Vector3d(0, 0, sign * hz));
    p.nrm.push_back(n);
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2 * kPi * j / slices;
      p.pos.push_back(Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), sign * hz));
      p.nrm.push_back(n);
    }
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = centre + 1 + j;
      if (sign > 0) p.idx.insert(p.idx.end(), {centre, a, a + 1});
      else p.idx.insert(p.idx.end(), {centre, a + 1, a});
    }
  }
  return p;
}

Prim MakeMesh(const scene::Mesh& m) {
  Prim p;
  p.pos.reserve(m.vertices.size());
  p.nrm.reserve(m.vertices.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    p.pos.push_back(m.vertices[i].cast<double>());
    p.nrm.push_back(i < m.normals.size() ? Eigen::Vector3d(m.normals[i].cast<double>()) : Eigen::Vector3d::UnitZ());
  }
  p.idx = m.indices;
  return p;
}

Prim Tessellate(const scene::Shape& s, const std::string& where) {
  switch (s.kind) {
    case scene::ShapeKind::kBox: return MakeBox(s.box_size);
    case scene::ShapeKind::kSphere: return MakeSphere(s.radius);
    case scene::ShapeKind::kCylinder: return MakeCylinder(s.radius, s.length);
    case scene::ShapeKind::kMesh:
      if (!s.mesh) Fail(where, "mesh visual '" + s.mesh_file + "' has no loaded triangles");
      return MakeMesh(*s.mesh);
  }
  Fail(where, "unknown shape kind");
}

// A lit lamp: its dim colour scaled to full brightness and washed towards white.
Eigen::Vector3d LitColor(const Eigen::Vector3d& dim) {
  const double m = dim.maxCoeff();
  const Eigen::Vector3d full = m > 1e-6 ? Eigen::Vector3d(dim / m) : Eigen::Vector3d::Ones();
  return (0.62 * full + 0.38 * Eigen::Vector3d::Ones()).cwiseMin(1.0);
}

// True if the world frame of this link never changes (static body, or welded to a welded base).
bool IsStaticLink(const scene::Body& body, int link) {
  if (body.kind == scene::BodyKind::kStatic) return true;
  if (body.kind == scene::BodyKind::kFree) return false;
  for (int l = link; l >= 0; l = body.links[l].parent) {
    if (body.links[l].parent >= 0 && body.links[l].joint != scene::JointType::kFixed) return false;
  }
  return true;
}

// Lighting is evaluated per vertex (Gouraud): exact for the flat faces of boxes, smooth enough
// on the tessellated meshes, and it leaves llvmpipe's fragment stage almost nothing to do (the
// fragment stage dominated the frame time with per-pixel lighting).
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
uniform mat4 u_view_proj;
uniform mat4 u_model;         // rigid: its rotation transforms normals
uniform float u_emissive;     // 0: Lambert shading of a_color, 1: u_emit_color unshaded
uniform vec3 u_emit_color;
uniform vec3 u_key_dir;
uniform vec3 u_fill_dir;
uniform vec3 u_light;         // ambient, key strength, fill strength
out vec3 v_color;
void main() {
  vec3 n = normalize(mat3(u_model) * a_normal);
  float shade = u_light.x + u_light.y * max(dot(n, u_key_dir), 0.0) + u_light.z * max(dot(n, u_fill_dir), 0.0);
  v_color = mix(a_color * shade, u_emit_color, u_emissive);
  gl_Position = u_view_proj * (u_model * vec4(a_pos, 1.0));
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_color;
out vec4 frag_color;
void main() { frag_color = vec4(v_color, 1.0); }
)";

GLuint CompileShader(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(s, sizeof log - 1, nullptr, log);
    glDeleteShader(s);
    Fail("render", std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader failed to compile: " + log);
  }
  return s;
}

void ProcessSetup(const RendererOptions& opt) {
  static std::once_flag once;
  std::call_once(once, [&] {
    // Must happen before llvmpipe creates its screen (the first context in the process).
    // The bytes we promise are llvmpipe's: another Gallium driver (GALLIUM_DRIVER=softpipe)
    // rasterises differently, so the driver is pinned whatever the environment says, and the
    // renderer Mesa reports is checked below.
    setenv("GALLIUM_DRIVER", "llvmpipe", /*overwrite=*/1);
    if (opt.single_thread) setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
    if (opt.tune_malloc) {
      mallopt(M_MMAP_THRESHOLD, 64 << 20);
      mallopt(M_TRIM_THRESHOLD, 256 << 20);
    }
  });
}

// Mesa registers atexit handlers (e.g. stopping its worker queues) when the first context is
// created; a context destroyed after they ran crashes. Renderers that outlive main() (statics)
// therefore skip GL teardown once the process is exiting: this handler, registered after Mesa's,
// runs before them.
std::atomic<bool> g_exiting{false};
void NoteContextCreated() {
  static std::once_flag once;
  std::call_once(once, [] { std::atexit([] { g_exiting = true; }); });
}

void ToFloat(const Eigen::Matrix4d& m, float out[16]) {  // column-major, as GL expects
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c * 4 + r] = static_cast<float>(m(r, c));
}

}  // namespace

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> color_buffer;  // OSMesa's RGBA target
  std::vector<uint8_t> readback;      // bottom-up RGB from glReadPixels
  GLuint program = 0, vao = 0, vbo = 0, ibo = 0;
  GLint loc_view_proj = -1, loc_model = -1, loc_emissive = -1, loc_emit_color = -1;

  // One glDrawElements: a range of the index buffer, drawn with the frame of `link` (or the
  // identity for pre-transformed static geometry); lamps carry their button index.
  struct Draw {
    scene::LinkRef link;  // body = -1: static, vertices already in world coordinates
    int button = -1;      // >= 0: a lamp of Model::buttons[button]
    Eigen::Vector3f lit_color = Eigen::Vector3f::Ones();
    GLsizei count = 0;
    size_t first = 0;  // index offset
  };
  std::vector<Draw> draws;

  int width = 0, height = 0;

  void MakeCurrent() {
    if (OSMesaGetCurrentContext() == ctx) return;
    if (!OSMesaMakeCurrent(ctx, color_buffer.data(), GL_UNSIGNED_BYTE, width, height))
      Fail("render", "OSMesaMakeCurrent failed");
  }

  // Also runs when the Renderer constructor throws after creating the context.
  ~Impl() {
    if (!ctx || g_exiting) return;  // at exit: leave it to the OS (see g_exiting)
    if (OSMesaGetCurrentContext() != ctx) OSMesaMakeCurrent(ctx, color_buffer.data(), GL_UNSIGNED_BYTE, width, height);
    if (ibo) glDeleteBuffers(1, &ibo);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
    if (program) glDeleteProgram(program);
    OSMesaDestroyContext(ctx);
  }
};

Renderer::Renderer(std::shared_ptr<const scene::Model> model, int width, int height, RendererOptions options)
    : model_(std::move(model)), width_(width), height_(height), impl_(std::make_unique<Impl>()) {
  if (!model_) Fail("render", "no model");
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    Fail("render", "image size must be in 1..8192, got " + std::to_string(width) + "x" + std::to_string(height));
  ProcessSetup(options);

  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  Impl& m = *impl_;
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!m.ctx) Fail("render", "OSMesaCreateContextAttribs failed to create a GL 3.3 core context (is libOSMesa installed?)");
  NoteContextCreated();
  m.width = width;
  m.height = height;
  m.color_buffer.assign(static_cast<size_t>(width) * height * 4, 0);
  m.readback.assign(static_cast<size_t>(width) * height * 3, 0);
  if (!OSMesaMakeCurrent(m.ctx, m.color_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(m.ctx);
    m.ctx = nullptr;
    Fail("render", "OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" + std::to_string(height) + " buffer");
  }
  const GLubyte* version = glGetString(GL_VERSION);
  const GLubyte* renderer = glGetString(GL_RENDERER);
  if (!version) {
    OSMesaDestroyContext(m.ctx);
    m.ctx = nullptr;
    Fail("render", "GL_VERSION is NULL: no working GL behind OSMesa (a libGL linked before libOSMesa turns every "
                   "gl call into a no-op; link only OSMesa)");
  }
  gl_version_ = reinterpret_cast<const char*>(version);
  gl_renderer_ = renderer ? reinterpret_cast<const char*>(renderer) : "";
  if (gl_renderer_.find("llvmpipe") == std::string::npos) {
    OSMesaDestroyContext(m.ctx);
    m.ctx = nullptr;
    Fail("render", "Mesa gave the renderer '" + Cite(gl_renderer_) +
                       "', not llvmpipe: the images would not be the bytes the tests and datasets promise");
  }

  // Shaders.
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader);
  m.program = glCreateProgram();
  glAttachShader(m.program, vs);
  glAttachShader(m.program, fs);
  glLinkProgram(m.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint linked = 0;
  glGetProgramiv(m.program, GL_LINK_STATUS, &linked);
  if (!linked) {
    char log[2048] = {0};
    glGetProgramInfoLog(m.program, sizeof log - 1, nullptr, log);
    Fail("render", std::string("shader program failed to link: ") + log);
  }
  m.loc_view_proj = glGetUniformLocation(m.program, "u_view_proj");
  m.loc_model = glGetUniformLocation(m.program, "u_model");
  m.loc_emissive = glGetUniformLocation(m.program, "u_emissive");
  m.loc_emit_color = glGetUniformLocation(m.program, "u_emit_color");

  // Geometry: static visuals (never move, not lamps) merged into one world-space batch; every
  // other link is one batch in its own frame; every lamp link is its own batch.
  const scene::Model& md = *model_;
  auto lamp_button = [&](int b, int l) {
    for (size_t i = 0; i < md.buttons.size(); ++i)
      if (md.buttons[i].lamp.body == b && md.buttons[i].lamp.link == l) return static_cast<int>(i);
    return -1;
  };
  const std::vector<std::vector<Eigen::Isometry3d>> frames0 = physics::LinkFrames(md, physics::InitialState(md));
  Batch all;  // all geometry; draws are ranges of its index array
  std::vector<std::pair<Impl::Draw, Batch>> dynamic;
  Batch statics;
  for (int b = 0; b < static_cast<int>(md.bodies.size()); ++b) {
    const scene::Body& body = md.bodies[b];
    for (int l = 0; l < static_cast<int>(body.links.size()); ++l) {
      const scene::Link& link = body.links[l];
      if (link.visuals.empty()) continue;
      const int button = lamp_button(b, l);
      const bool is_static = button < 0 && IsStaticLink(body, l);
      Batch local;
      Eigen::Vector3d first_rgb = link.visuals.front().rgba.head<3>();
      for (const scene::Visual& v : link.visuals) {
        const Prim p = Tessellate(v.shape, body.name + ":" + link.name);
        const Eigen::Vector3d rgb = v.rgba.head<3>().cwiseMax(0.0).cwiseMin(1.0);
        if (is_static) statics.Add(p.pos, p.nrm, p.idx, frames0[b][l] * v.origin, rgb);
        else local.Add(p.pos, p.nrm, p.idx, v.origin, rgb);
      }
      if (!is_static) {
        Impl::Draw d;
        d.link = {b, l};
        d.button = button;
        d.lit_color = LitColor(first_rgb).cast<float>();
        dynamic.emplace_back(d, std::move(local));
      }
    }
  }
  auto append = [&](Impl::Draw d, const Batch& src) {
    if (src.indices.empty()) return;
    const uint32_t base = static_cast<uint32_t>(all.vertices.size());
    d.first = all.indices.size();
    d.count = static_cast<GLsizei>(src.indices.size());
    all.vertices.insert(all.vertices.end(), src.vertices.begin(), src.vertices.end());
    for (uint32_t i : src.indices) all.indices.push_back(base + i);
    m.draws.push_back(d);
  };
  // Moving parts (mostly the robot, nearest the camera) first, so the depth test rejects more of
  // the desk and floor behind them before shading.
  for (const auto& [d, batch] : dynamic) append(d, batch);
  append(Impl::Draw{}, statics);
  num_triangles_ = static_cast<int>(all.indices.size() / 3);
  num_draws_ = static_cast<int>(m.draws.size());

  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.vertices.size() * sizeof(Vertex)), all.vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &m.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.indices.size() * sizeof(uint32_t)),
               all.indices.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, pos)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, color)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);

  // Fixed state.
  glUseProgram(m.program);
  auto unit = [](const float d[3]) {
    const float n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    return Eigen::Vector3f(d[0] / n, d[1] / n, d[2] / n);
  };
  const Eigen::Vector3f key = unit(kKeyDir), fill = unit(kFillDir);
  glUniform3f(glGetUniformLocation(m.program, "u_key_dir"), key.x(), key.y(), key.z());
  glUniform3f(glGetUniformLocation(m.program, "u_fill_dir"), fill.x(), fill.y(), fill.z());
  glUniform3f(glGetUniformLocation(m.program, "u_light"), kAmbient, kKeyStrength, kFillStrength);
  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glClearColor(kBackground[0] / 255.0f, kBackground[1] / 255.0f, kBackground[2] / 255.0f, 1.0f);
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) Fail("render", "GL error " + std::to_string(err) + " while setting up the renderer");
}

Renderer::~Renderer() = default;

Image Renderer::Render(const physics::State& state, const CameraSpec& camera) {
  Image img;
  RenderInto(state, camera, &img);
  return img;
}

Image Renderer::Render(const physics::State& state) { return Render(state, CameraSpec::FromModel(*model_)); }

void Renderer::RenderInto(const physics::State& state, const CameraSpec& camera, Image* out) {
  const scene::Model& md = *model_;
  if (state.q.size() != static_cast<size_t>(md.num_dofs) || state.rigid.size() != static_cast<size_t>(md.num_free) ||
      state.light_on.size() != md.buttons.size())
    Fail("render", "state does not fit the model (" + std::to_string(state.q.size()) + " joint positions, " +
                       std::to_string(state.rigid.size()) + " free bodies, " + std::to_string(state.light_on.size()) +
                       " lights; the model has " + std::to_string(md.num_dofs) + ", " + std::to_string(md.num_free) +
                       ", " + std::to_string(md.buttons.size()) + ")");
  const Eigen::Matrix4d view_proj = ProjectionMatrix(camera, width_, height_) * ViewMatrix(camera);
  const std::vector<std::vector<Eigen::Isometry3d>> frames = physics::LinkFrames(md, state);

  Impl& m = *impl_;
  m.MakeCurrent();
  glUseProgram(m.program);
  glBindVertexArray(m.vao);
  float mat[16];
  ToFloat(view_proj, mat);
  glUniformMatrix4fv(m.loc_view_proj, 1, GL_FALSE, mat);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  for (const Impl::Draw& d : m.draws) {
    if (d.link.body < 0) ToFloat(Eigen::Matrix4d::Identity(), mat);
    else ToFloat(frames[d.link.body][d.link.link].matrix(), mat);
    glUniformMatrix4fv(m.loc_model, 1, GL_FALSE, mat);
    const bool lit = d.button >= 0 && state.light_on[d.button] != 0;
    glUniform1f(m.loc_emissive, lit ? 1.0f : 0.0f);
    glUniform3f(m.loc_emit_color, d.lit_color.x(), d.lit_color.y(), d.lit_color.z());
    glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, reinterpret_cast<void*>(d.first * sizeof(uint32_t)));
  }
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, m.readback.data());

  out->width = width_;
  out->height = height_;
  const size_t row = static_cast<size_t>(width_) * 3;
  out->rgb.resize(row * height_);
  for (int r = 0; r < height_; ++r)  // GL rows are bottom-up; Image rows are top-down
    std::memcpy(out->rgb.data() + r * row, m.readback.data() + (height_ - 1 - r) * row, row);
}

}  // namespace pg::render
