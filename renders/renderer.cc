// The GL side of rendering: shaders, primitive buffers, framebuffers, the draw passes.
#include "renders/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "renders/gl_context.h"
#include "renders/mesh.h"

namespace odori::renders {
namespace {

constexpr const char* kRobotVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform mat3 u_normal_matrix;
out vec3 v_world;
out vec3 v_normal;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_projection * world;
})";

// Blinn-Phong under a key and a fill light, with a sky/ground ambient term.
constexpr const char* kRobotFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
out vec4 o_color;
uniform vec3 u_color;
uniform vec3 u_eye;
uniform vec3 u_key;
uniform vec3 u_fill;
uniform float u_emissive;
uniform bool u_flat;
void main() {
  if (u_flat) {
    o_color = vec4(u_color, 1.0);
    return;
  }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;
  float sky = 0.5 + 0.5 * n.z;
  vec3 ambient = u_color * mix(0.20, 0.34, sky);
  float key = max(dot(n, u_key), 0.0);
  float fill = max(dot(n, u_fill), 0.0);
  vec3 h = normalize(u_key + v);
  float specular = key > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
  vec3 c = ambient + u_color * (0.68 * key + 0.26 * fill) + vec3(0.20) * specular + u_color * u_emissive;
  o_color = vec4(min(c, vec3(1.0)), 1.0);
})";

// The shadow pass flattens the robot onto the floor along the key light, into a small texture
// that maps the floor square u_shadow_center +- u_shadow_half (seen from above).
constexpr const char* kShadowVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_flatten;
uniform vec2 u_shadow_center;
uniform float u_shadow_half;
void main() {
  vec4 p = u_flatten * u_model * vec4(a_position, 1.0);
  gl_Position = vec4((p.xy - u_shadow_center) / u_shadow_half, 0.0, 1.0);
})";

constexpr const char* kShadowFragment = R"(#version 330 core
out vec4 o_color;
void main() { o_color = vec4(1.0); })";

constexpr const char* kFloorVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_projection;
uniform float u_half_size;
uniform vec2 u_center;
out vec2 v_floor;
void main() {
  v_floor = u_center + a_position.xy * 2.0 * u_half_size;
  gl_Position = u_view_projection * vec4(v_floor, 0.0, 1.0);
})";

// A 10 cm grid with heavier 50 cm lines, antialiased with screen-space derivatives, fading
// into the background away from the robot; the contact shadow is one bilinear tap of the shadow
// texture (its filtering softens the edge).
constexpr const char* kFloorFragment = R"(#version 330 core
in vec2 v_floor;
out vec4 o_color;
uniform vec3 u_background;
uniform vec2 u_center;
uniform float u_fade_start;
uniform float u_fade_end;
uniform sampler2D u_shadow;
uniform vec2 u_shadow_center;
uniform float u_shadow_half;
uniform float u_shadow_strength;
void main() {
  float fade = smoothstep(u_fade_start, u_fade_end, length(v_floor - u_center));
  vec2 q = v_floor * 10.0;
  vec2 w = fwidth(q);  // derivatives before any branch
  vec2 minor = abs(fract(q - 0.5) - 0.5) / w;
  vec2 major = abs(fract(q * 0.2 - 0.5) - 0.5) / (0.2 * w);
  float line = max(0.55 * (1.0 - min(min(minor.x, minor.y), 1.0)), 0.9 * (1.0 - min(min(major.x, major.y), 1.0)));
  vec3 floor_color = mix(vec3(0.88, 0.88, 0.87), vec3(0.72), line);
  // The shadow texture is read only under its square: most of the floor has none.
  vec2 uv = (v_floor - u_shadow_center) / u_shadow_half * 0.5 + 0.5;
  if (all(greaterThan(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0))))
    floor_color *= 1.0 - u_shadow_strength * texture(u_shadow, uv).r;
  o_color = vec4(mix(floor_color, u_background, fade), 1.0);
})";

const Eigen::Vector3f kBackground(0.95f, 0.95f, 0.96f);
// The floor fades into the background between these distances from the robot (metres).
constexpr float kFloorFadeStart = 0.8f;
constexpr float kFloorFadeEnd = 2.4f;
// Texels a side of the floor's shadow texture, and how dark a full shadow is.
constexpr int kShadowSize = 256;
constexpr float kShadowStrength = 0.32f;
// World-space lights: the key from the front-left and above (as seen from the front camera),
// the fill low from the other side.
const Eigen::Vector3f kKeyLight = Eigen::Vector3f(0.55f, -0.40f, 1.0f).normalized();
const Eigen::Vector3f kFillLight = Eigen::Vector3f(0.25f, 0.85f, 0.30f).normalized();

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::logic_error(std::string("shader does not compile: ") + log);
  }
  return shader;
}

GLuint Link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex), fs = Compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::logic_error("shader program does not link");
  return program;
}

// Projects points along the key light onto the plane z = height.
Eigen::Matrix4f Flatten(const Eigen::Vector3f& light, float height) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 2) = -light.x() / light.z();
  m(1, 2) = -light.y() / light.z();
  m(0, 3) = height * light.x() / light.z();
  m(1, 3) = height * light.y() / light.z();
  m(2, 2) = 0.0f;
  m(2, 3) = height;
  return m;
}

struct Primitive {
  GLuint vao = 0;
  GLuint vbo = 0;
  GLuint ebo = 0;
  GLsizei count = 0;  // indices
};

// Interleaved positions and normals (6 floats a vertex) and triangle indices into GL buffers.
Primitive Upload(std::span<const float> vertices, std::span<const unsigned> indices) {
  Primitive p;
  p.count = static_cast<GLsizei>(indices.size());
  glGenVertexArrays(1, &p.vao);
  glGenBuffers(1, &p.vbo);
  glGenBuffers(1, &p.ebo);
  glBindVertexArray(p.vao);
  glBindBuffer(GL_ARRAY_BUFFER, p.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
               vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, p.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)),
               indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  return p;
}

Primitive Upload(const Mesh& mesh) { return Upload(mesh.vertices, mesh.indices); }

void Delete(Primitive* p) {
  glDeleteBuffers(1, &p->vbo);
  glDeleteBuffers(1, &p->ebo);
  glDeleteVertexArrays(1, &p->vao);
}

// A mesh item without its triangles draws nothing.
bool Drawable(const DrawItem& item) {
  return item.kind != robot::Shape::Kind::kMesh || item.mesh != nullptr;
}

// A mesh's buffers, kept while the mesh exists anywhere in this process.
struct UploadedMesh {
  Primitive gl;
  std::weak_ptr<const robot::TriangleMesh> source;
};

// Screen rectangle [x0, x1) x [y0, y1) in pixels, rows from the top.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] int width() const { return x1 - x0; }
  [[nodiscard]] int height() const { return y1 - y0; }
};

// Where the robot can appear: its bounding box's corners projected, plus a margin for edges.
PixelBox RobotBox(const Eigen::Matrix4f& view_projection, const Eigen::AlignedBox3d& bounds, int w,
                  int h) {
  double x0 = w, y0 = h, x1 = 0, y1 = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    const Eigen::Vector4f clip = view_projection * c.cast<float>().homogeneous();
    if (clip.w() <= 1e-6f) return {0, 0, w, h};  // a corner behind the camera: use everything
    const double px = (clip.x() / clip.w() + 1.0) * 0.5 * w;
    const double py = (clip.y() / clip.w() + 1.0) * 0.5 * h;  // GL rows, which read back top first
    x0 = std::min(x0, px);
    x1 = std::max(x1, px);
    y0 = std::min(y0, py);
    y1 = std::max(y1, py);
  }
  constexpr int kMargin = 3;
  PixelBox b{std::max(0, static_cast<int>(x0) - kMargin),
             std::max(0, static_cast<int>(y0) - kMargin),
             std::min(w, static_cast<int>(x1) + kMargin + 1),
             std::min(h, static_cast<int>(y1) + kMargin + 1)};
  if (b.x1 <= b.x0 || b.y1 <= b.y0) b = {0, 0, 0, 0};
  return b;
}

GLuint MakeRenderbuffer(GLenum format, int samples, int w, int h) {
  GLuint rb = 0;
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
  return rb;
}

}  // namespace

// GL objects of one renderer. The picture is made in three framebuffers: the floor (and
// background) single-sampled over the whole image; the robot, multisampled but only inside its
// screen rectangle, on a transparent background; and the robot's resolved samples. The robot
// always stands in front of the floor, so compositing the two on the CPU gives the picture with
// antialiased robot edges at a fraction of multisampling the whole frame (on llvmpipe, 4x MSAA
// over the frame doubled the cost; the floor's grid lines are antialiased by its shader).
struct Renderer::Gl {
  std::unique_ptr<GlContext> context;
  GLuint robot = 0, shadow = 0, floor = 0;
  Primitive box, cylinder, sphere, quad;
  int width = 0, height = 0, samples = -1;
  GLuint frame_fbo = 0, frame_color = 0;
  GLuint robot_fbo = 0, robot_color = 0, robot_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint shadow_fbo = 0, shadow_texture = 0;  // the floor's shadow, seen from above
  std::vector<std::uint8_t> robot_rgba;
  std::unordered_map<std::uint64_t, UploadedMesh> meshes;  // by TriangleMesh::id

  ~Gl() {
    if (!context) return;
    context->MakeCurrent();
    DeleteFramebuffers();
    for (Primitive* p : {&box, &cylinder, &sphere, &quad}) Delete(p);
    for (auto& [id, mesh] : meshes) Delete(&mesh.gl);
    glDeleteFramebuffers(1, &shadow_fbo);
    glDeleteTextures(1, &shadow_texture);
    for (GLuint program : {robot, shadow, floor}) glDeleteProgram(program);
  }

  void DeleteFramebuffers() {
    for (GLuint* fbo : {&frame_fbo, &robot_fbo, &resolve_fbo}) {
      glDeleteFramebuffers(1, fbo);
      *fbo = 0;
    }
    for (GLuint* rb : {&frame_color, &robot_color, &robot_depth, &resolve_color}) {
      glDeleteRenderbuffers(1, rb);
      *rb = 0;
    }
  }

  // s: MSAA samples of the robot framebuffer, 0 for none.
  Result<void> EnsureFramebuffers(int w, int h, int s) {
    if (w == width && h == height && s == samples) return {};
    DeleteFramebuffers();
    auto attach = [](GLuint* fbo, GLenum point, GLuint rb) {
      if (!*fbo) glGenFramebuffers(1, fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, point, GL_RENDERBUFFER, rb);
    };
    frame_color = MakeRenderbuffer(GL_RGBA8, 0, w, h);
    attach(&frame_fbo, GL_COLOR_ATTACHMENT0, frame_color);
    robot_color = MakeRenderbuffer(GL_RGBA8, s, w, h);
    robot_depth = MakeRenderbuffer(GL_DEPTH_COMPONENT24, s, w, h);
    attach(&robot_fbo, GL_COLOR_ATTACHMENT0, robot_color);
    attach(&robot_fbo, GL_DEPTH_ATTACHMENT, robot_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Fail("renderer",
                  "cannot make a " + std::to_string(w) + "x" + std::to_string(h) + " framebuffer");
    if (s > 0) {
      resolve_color = MakeRenderbuffer(GL_RGBA8, 0, w, h);
      attach(&resolve_fbo, GL_COLOR_ATTACHMENT0, resolve_color);
    }
    width = w;
    height = h;
    samples = s;
    return {};
  }

  // What an item draws: a unit primitive, or its mesh's buffers (uploaded on first sight).
  // Precondition: Drawable(item).
  const Primitive& PrimitiveFor(const DrawItem& item) {
    switch (item.kind) {
      case robot::Shape::Kind::kCylinder:
        return cylinder;
      case robot::Shape::Kind::kSphere:
        return sphere;
      case robot::Shape::Kind::kMesh: {
        UploadedMesh& m = meshes[item.mesh->id];
        if (m.gl.vao == 0) m.gl = Upload(item.mesh->vertices, item.mesh->indices);
        m.source = item.mesh;  // whoever holds it now
        return m.gl;
      }
      case robot::Shape::Kind::kBox:
        break;
    }
    return box;
  }

  // Frees the buffers of meshes that no longer exist (no model or scene holds them).
  void ForgetDeadMeshes() {
    for (auto it = meshes.begin(); it != meshes.end();) {
      if (it->second.source.expired()) {
        Delete(&it->second.gl);
        it = meshes.erase(it);
      } else {
        ++it;
      }
    }
  }
};

namespace {

// Draws an item's triangles in its colour, or a mesh in its own colours one part at a time;
// `set_colour` is called with each colour before its draw.
template <class SetColour>
void DrawTriangles(const DrawItem& item, const Primitive& p, SetColour set_colour) {
  glBindVertexArray(p.vao);
  if (item.kind == robot::Shape::Kind::kMesh && item.mesh && item.mesh_colors) {
    for (const robot::TriangleMesh::Part& part : item.mesh->parts) {
      set_colour(part.diffuse.value_or(item.color));
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(part.index_count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(part.first_index * sizeof(unsigned)));
    }
    return;
  }
  set_colour(item.color);
  glDrawElements(GL_TRIANGLES, p.count, GL_UNSIGNED_INT, nullptr);
}

}  // namespace

Renderer::Renderer(std::unique_ptr<Gl> gl) : gl_(std::move(gl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::Create() {
  auto context = GlContext::Create();
  if (!context.ok()) return context.error();
  auto gl = std::make_unique<Gl>();
  gl->context = std::move(*context);
  gl->robot = Link(kRobotVertex, kRobotFragment);
  gl->shadow = Link(kShadowVertex, kShadowFragment);
  gl->floor = Link(kFloorVertex, kFloorFragment);
  gl->box = Upload(UnitBox());
  gl->cylinder = Upload(UnitCylinder());
  gl->sphere = Upload(UnitSphere());
  Mesh quad;  // the unit square [-0.5, 0.5]^2 at z = 0
  quad.vertices = {-0.5f, -0.5f, 0, 0, 0, 1, 0.5f,  -0.5f, 0, 0, 0, 1,
                   0.5f,  0.5f,  0, 0, 0, 1, -0.5f, 0.5f,  0, 0, 0, 1};
  quad.indices = {0, 1, 2, 0, 2, 3};
  gl->quad = Upload(quad);
  // The shadow map: one channel, filtered, and "no shadow" beyond its border.
  glGenTextures(1, &gl->shadow_texture);
  glBindTexture(GL_TEXTURE_2D, gl->shadow_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kShadowSize, kShadowSize, 0, GL_RED, GL_UNSIGNED_BYTE,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  const float no_shadow[4] = {0, 0, 0, 0};
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, no_shadow);
  glGenFramebuffers(1, &gl->shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl->shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, gl->shadow_texture,
                         0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return Fail("renderer", "cannot make the shadow framebuffer");
  return std::unique_ptr<Renderer>(new Renderer(std::move(gl)));
}

Result<Image> Renderer::Render(const Scene& scene, const Camera& camera, const RenderSettings& s) {
  if (s.width < 16 || s.height < 16 || s.width > 4096 || s.height > 4096)
    return Fail("size", std::to_string(s.width) + "x" + std::to_string(s.height) +
                            " is outside 16..4096 pixels a side");
  Gl& gl = *gl_;
  gl.context->MakeCurrent();
  const int samples = s.antialiasing == Antialiasing::kMsaa4 ? 4 : 0;
  ODORI_TRY(gl.EnsureFramebuffers(s.width, s.height, samples));
  glDisable(GL_CULL_FACE);

  // Clip-space y is negated so that GL's bottom-up rows read back top row first: no flip on
  // the CPU. (Triangles are not culled, so the mirrored winding does not matter.)
  const Eigen::Matrix4f view_projection =
      Eigen::Vector4f(1.0f, -1.0f, 1.0f, 1.0f).asDiagonal() *
      ViewProjection(camera, static_cast<double>(s.width) / s.height, scene.bounds);
  const Eigen::Vector3f eye = camera.position.cast<float>();
  const Eigen::Vector2f center = scene.bounds.center().head<2>().cast<float>();

  // Contact shadow: the robot flattened onto the floor along the key light, drawn from above
  // into the shadow texture over a square that holds the whole shadow.
  const bool shadow = s.floor && s.shadow;
  const float reach =
      static_cast<float>(scene.bounds.max().z()) * kKeyLight.head<2>().norm() / kKeyLight.z();
  const float shadow_half =
      0.5f * static_cast<float>(scene.bounds.sizes().head<2>().maxCoeff()) + reach + 0.05f;
  if (shadow) {
    glBindFramebuffer(GL_FRAMEBUFFER, gl.shadow_fbo);
    glViewport(0, 0, kShadowSize, kShadowSize);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(gl.shadow);
    const Eigen::Matrix4f flatten = Flatten(kKeyLight, 0.0f);
    glUniformMatrix4fv(glGetUniformLocation(gl.shadow, "u_flatten"), 1, GL_FALSE, flatten.data());
    glUniform2f(glGetUniformLocation(gl.shadow, "u_shadow_center"), center.x(), center.y());
    glUniform1f(glGetUniformLocation(gl.shadow, "u_shadow_half"), shadow_half);
    const GLint model = glGetUniformLocation(gl.shadow, "u_model");
    for (const DrawItem& item : scene.items) {
      if (!Drawable(item)) continue;
      const Primitive& p = gl.PrimitiveFor(item);
      glUniformMatrix4fv(model, 1, GL_FALSE, item.X_WS.data());
      glBindVertexArray(p.vao);
      glDrawElements(GL_TRIANGLES, p.count, GL_UNSIGNED_INT, nullptr);
    }
  }

  // The background and the floor with its grid and shadow, over the whole picture.
  glBindFramebuffer(GL_FRAMEBUFFER, gl.frame_fbo);
  glViewport(0, 0, s.width, s.height);
  glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (s.floor) {
    glDisable(GL_DEPTH_TEST);
    glUseProgram(gl.floor);
    glUniformMatrix4fv(glGetUniformLocation(gl.floor, "u_view_projection"), 1, GL_FALSE,
                       view_projection.data());
    // Beyond the fade the floor is the background colour: no need to draw it there.
    glUniform1f(glGetUniformLocation(gl.floor, "u_half_size"), kFloorFadeEnd);
    glUniform2f(glGetUniformLocation(gl.floor, "u_center"), center.x(), center.y());
    glUniform3f(glGetUniformLocation(gl.floor, "u_background"), kBackground.x(), kBackground.y(),
                kBackground.z());
    glUniform1f(glGetUniformLocation(gl.floor, "u_fade_start"), kFloorFadeStart);
    glUniform1f(glGetUniformLocation(gl.floor, "u_fade_end"), kFloorFadeEnd);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gl.shadow_texture);
    glUniform1i(glGetUniformLocation(gl.floor, "u_shadow"), 0);
    glUniform2f(glGetUniformLocation(gl.floor, "u_shadow_center"), center.x(), center.y());
    glUniform1f(glGetUniformLocation(gl.floor, "u_shadow_half"), shadow_half);
    glUniform1f(glGetUniformLocation(gl.floor, "u_shadow_strength"),
                shadow ? kShadowStrength : 0.0f);
    glBindVertexArray(gl.quad.vao);
    glDrawElements(GL_TRIANGLES, gl.quad.count, GL_UNSIGNED_INT, nullptr);
  }

  // The robot on a transparent background, only inside its screen rectangle; markers on
  // highlighted joints drawn over it.
  const PixelBox box = RobotBox(view_projection, scene.bounds, s.width, s.height);
  glBindFramebuffer(GL_FRAMEBUFFER, gl.robot_fbo);
  glEnable(GL_SCISSOR_TEST);
  glScissor(box.x0, box.y0, box.width(), box.height());
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  if (samples > 0) glEnable(GL_MULTISAMPLE);
  glUseProgram(gl.robot);
  glUniformMatrix4fv(glGetUniformLocation(gl.robot, "u_view_projection"), 1, GL_FALSE,
                     view_projection.data());
  glUniform3f(glGetUniformLocation(gl.robot, "u_eye"), eye.x(), eye.y(), eye.z());
  glUniform3f(glGetUniformLocation(gl.robot, "u_key"), kKeyLight.x(), kKeyLight.y(), kKeyLight.z());
  glUniform3f(glGetUniformLocation(gl.robot, "u_fill"), kFillLight.x(), kFillLight.y(),
              kFillLight.z());
  glUniform1i(glGetUniformLocation(gl.robot, "u_flat"), s.shading ? 0 : 1);
  const GLint model = glGetUniformLocation(gl.robot, "u_model");
  const GLint normal = glGetUniformLocation(gl.robot, "u_normal_matrix");
  const GLint color = glGetUniformLocation(gl.robot, "u_color");
  const GLint emissive = glGetUniformLocation(gl.robot, "u_emissive");
  auto set_colour = [&](const Eigen::Vector3f& c) { glUniform3f(color, c.x(), c.y(), c.z()); };
  auto draw = [&](const DrawItem& item, const Primitive& p, float glow) {
    const Eigen::Matrix3f normal_matrix = item.X_WS.block<3, 3>(0, 0).inverse().transpose();
    glUniformMatrix4fv(model, 1, GL_FALSE, item.X_WS.data());
    glUniformMatrix3fv(normal, 1, GL_FALSE, normal_matrix.data());
    glUniform1f(emissive, glow);
    DrawTriangles(item, p, set_colour);
  };
  for (const DrawItem& item : scene.items)
    if (Drawable(item)) draw(item, gl.PrimitiveFor(item), item.highlighted ? 0.25f : 0.0f);
  if (!scene.markers.empty()) {
    glDisable(GL_DEPTH_TEST);
    DrawItem marker;
    marker.kind = robot::Shape::Kind::kSphere;
    marker.color = Eigen::Vector3f(1.0f, 0.25f, 0.1f);
    for (const Eigen::Vector3f& m : scene.markers) {
      marker.X_WS.setIdentity();
      marker.X_WS.block<3, 3>(0, 0) *= 0.014f;
      marker.X_WS.block<3, 1>(0, 3) = m;
      draw(marker, gl.sphere, 0.5f);
    }
  }
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  GLuint robot_read = gl.robot_fbo;
  if (samples > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.robot_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl.resolve_fbo);
    glBlitFramebuffer(box.x0, box.y0, box.x1, box.y1, box.x0, box.y0, box.x1, box.y1,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    robot_read = gl.resolve_fbo;
  }

  // Read back: rows come top first (see the flipped projection above).
  Image image;
  image.width = s.width;
  image.height = s.height;
  image.rgb.resize(static_cast<std::size_t>(s.width) * s.height * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.frame_fbo);
  glReadPixels(0, 0, s.width, s.height, GL_RGB, GL_UNSIGNED_BYTE, image.rgb.data());
  gl.robot_rgba.resize(static_cast<std::size_t>(box.width()) * box.height() * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, robot_read);
  if (box.width() > 0)
    glReadPixels(box.x0, box.y0, box.width(), box.height(), GL_RGBA, GL_UNSIGNED_BYTE,
                 gl.robot_rgba.data());
  gl.ForgetDeadMeshes();
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    return Fail("renderer", "OpenGL error " + std::to_string(error));

  // The robot over the floor. Resolved samples are premultiplied by coverage (the robot's
  // background was transparent black): out = robot + (1 - alpha) * floor.
  for (int y = 0; y < box.height(); ++y) {
    const std::uint8_t* src = gl.robot_rgba.data() + static_cast<std::size_t>(y) * box.width() * 4;
    std::uint8_t* dst =
        image.rgb.data() + (static_cast<std::size_t>(box.y0 + y) * s.width + box.x0) * 3;
    for (int x = 0; x < box.width(); ++x, src += 4, dst += 3) {
      const unsigned a = src[3];
      if (a == 0) continue;
      const unsigned keep = 255 - a;
      for (int c = 0; c < 3; ++c)
        dst[c] = static_cast<std::uint8_t>(std::min(255u, src[c] + (keep * dst[c] + 127) / 255));
    }
  }
  return image;
}

}  // namespace odori::renders
