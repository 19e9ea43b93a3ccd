// The GL side of rendering: shaders, primitive buffers, framebuffers, the draw passes.
#include "renders/renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cmath>
#include <stdexcept>
#include <string>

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
void main() {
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

// The shadow pass flattens the robot onto the floor along the key light.
constexpr const char* kShadowVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform mat4 u_flatten;
void main() {
  gl_Position = u_view_projection * u_flatten * u_model * vec4(a_position, 1.0);
})";

constexpr const char* kShadowFragment = R"(#version 330 core
out vec4 o_color;
uniform float u_strength;
void main() { o_color = vec4(0.0, 0.0, 0.0, u_strength); })";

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
// into the background away from the robot.
constexpr const char* kFloorFragment = R"(#version 330 core
in vec2 v_floor;
out vec4 o_color;
uniform vec3 u_background;
uniform vec2 u_center;
uniform float u_fade_start;
uniform float u_fade_end;
float GridLine(vec2 p, float spacing) {
  vec2 q = p / spacing;
  vec2 d = abs(fract(q - 0.5) - 0.5) / fwidth(q);
  return 1.0 - min(min(d.x, d.y), 1.0);
}
void main() {
  vec3 floor_color = vec3(0.88, 0.88, 0.87);
  float minor = GridLine(v_floor, 0.1);
  float major = GridLine(v_floor, 0.5);
  floor_color = mix(floor_color, vec3(0.72, 0.72, 0.72), max(0.55 * minor, 0.9 * major));
  float fade = smoothstep(u_fade_start, u_fade_end, length(v_floor - u_center));
  o_color = vec4(mix(floor_color, u_background, fade), 1.0);
})";

const Eigen::Vector3f kBackground(0.95f, 0.95f, 0.96f);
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
  GLsizei count = 0;
};

Primitive Upload(const Mesh& mesh) {
  Primitive p;
  p.count = mesh.vertex_count();
  glGenVertexArrays(1, &p.vao);
  glGenBuffers(1, &p.vbo);
  glBindVertexArray(p.vao);
  glBindBuffer(GL_ARRAY_BUFFER, p.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  return p;
}

}  // namespace

struct Renderer::Gl {
  std::unique_ptr<GlContext> context;
  GLuint robot = 0, shadow = 0, floor = 0;
  Primitive box, cylinder, sphere, quad;
  // Framebuffers for the current size and sample count.
  int width = 0, height = 0, samples = 0;
  GLuint draw_fbo = 0, draw_color = 0, draw_depth = 0;
  GLuint read_fbo = 0, read_color = 0;
  std::vector<std::uint8_t> rgba;

  ~Gl() {
    if (!context) return;
    context->MakeCurrent();
    DeleteFramebuffers();
    for (Primitive* p : {&box, &cylinder, &sphere, &quad}) {
      glDeleteBuffers(1, &p->vbo);
      glDeleteVertexArrays(1, &p->vao);
    }
    for (GLuint program : {robot, shadow, floor}) glDeleteProgram(program);
  }

  void DeleteFramebuffers() {
    if (!draw_fbo) return;
    glDeleteFramebuffers(1, &draw_fbo);
    glDeleteFramebuffers(1, &read_fbo);
    glDeleteRenderbuffers(1, &draw_color);
    glDeleteRenderbuffers(1, &draw_depth);
    glDeleteRenderbuffers(1, &read_color);
    draw_fbo = read_fbo = 0;
  }

  Result<void> EnsureFramebuffers(int w, int h, int s) {
    if (w == width && h == height && s == samples) return {};
    DeleteFramebuffers();
    glGenFramebuffers(1, &draw_fbo);
    glGenRenderbuffers(1, &draw_color);
    glGenRenderbuffers(1, &draw_depth);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, draw_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_color);
    glBindRenderbuffer(GL_RENDERBUFFER, draw_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_DEPTH24_STENCIL8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              draw_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Fail("renderer", "cannot make a " + std::to_string(w) + "x" + std::to_string(h) +
                                  " framebuffer with " + std::to_string(s) + " samples");
    // Multisampled pixels are resolved into a plain framebuffer to be read back.
    glGenFramebuffers(1, &read_fbo);
    glGenRenderbuffers(1, &read_color);
    glBindFramebuffer(GL_FRAMEBUFFER, read_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, read_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, read_color);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Fail("renderer", "cannot make the resolve framebuffer");
    width = w;
    height = h;
    samples = s;
    return {};
  }

  const Primitive& PrimitiveFor(robot::Shape::Kind kind) const {
    switch (kind) {
      case robot::Shape::Kind::kCylinder:
        return cylinder;
      case robot::Shape::Kind::kSphere:
        return sphere;
      default:
        return box;
    }
  }
};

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
  quad.vertices = {-0.5f, -0.5f, 0, 0, 0, 1, 0.5f, -0.5f, 0, 0, 0, 1, 0.5f,  0.5f, 0, 0, 0, 1,
                   -0.5f, -0.5f, 0, 0, 0, 1, 0.5f, 0.5f,  0, 0, 0, 1, -0.5f, 0.5f, 0, 0, 0, 1};
  gl->quad = Upload(quad);
  return std::unique_ptr<Renderer>(new Renderer(std::move(gl)));
}

Result<Image> Renderer::Render(const Scene& scene, const Camera& camera, const RenderSettings& s) {
  if (s.width < 16 || s.height < 16 || s.width > 4096 || s.height > 4096)
    return Fail("size", std::to_string(s.width) + "x" + std::to_string(s.height) +
                            " is outside 16..4096 pixels a side");
  if (s.samples != 1 && s.samples != 2 && s.samples != 4)
    return Fail("samples", "must be 1, 2 or 4");
  Gl& gl = *gl_;
  gl.context->MakeCurrent();
  ODORI_TRY(gl.EnsureFramebuffers(s.width, s.height, s.samples));

  glBindFramebuffer(GL_FRAMEBUFFER, gl.draw_fbo);
  glViewport(0, 0, s.width, s.height);
  glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  if (s.samples > 1) glEnable(GL_MULTISAMPLE);
  glDisable(GL_CULL_FACE);

  const Eigen::Matrix4f view_projection =
      ViewProjection(camera, static_cast<double>(s.width) / s.height, scene.bounds);
  const Eigen::Vector3f eye = camera.position.cast<float>();
  const Eigen::Vector2f center = scene.bounds.center().head<2>().cast<float>();

  // Floor: writes stencil 1 where it is, so the shadow darkens only the floor, once per pixel.
  if (s.floor) {
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glUseProgram(gl.floor);
    glUniformMatrix4fv(glGetUniformLocation(gl.floor, "u_view_projection"), 1, GL_FALSE,
                       view_projection.data());
    glUniform1f(glGetUniformLocation(gl.floor, "u_half_size"), 6.0f);
    glUniform2f(glGetUniformLocation(gl.floor, "u_center"), center.x(), center.y());
    glUniform3f(glGetUniformLocation(gl.floor, "u_background"), kBackground.x(), kBackground.y(),
                kBackground.z());
    glUniform1f(glGetUniformLocation(gl.floor, "u_fade_start"), 0.8f);
    glUniform1f(glGetUniformLocation(gl.floor, "u_fade_end"), 2.6f);
    glBindVertexArray(gl.quad.vao);
    glDrawArrays(GL_TRIANGLES, 0, gl.quad.count);
  }

  // Contact shadow: the robot flattened onto the floor along the key light.
  if (s.floor && s.shadow) {
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glStencilFunc(GL_EQUAL, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glUseProgram(gl.shadow);
    const Eigen::Matrix4f flatten = Flatten(kKeyLight, 0.0f);
    glUniformMatrix4fv(glGetUniformLocation(gl.shadow, "u_view_projection"), 1, GL_FALSE,
                       view_projection.data());
    glUniformMatrix4fv(glGetUniformLocation(gl.shadow, "u_flatten"), 1, GL_FALSE, flatten.data());
    glUniform1f(glGetUniformLocation(gl.shadow, "u_strength"), 0.30f);
    const GLint model = glGetUniformLocation(gl.shadow, "u_model");
    for (const DrawItem& item : scene.items) {
      const Primitive& p = gl.PrimitiveFor(item.kind);
      glUniformMatrix4fv(model, 1, GL_FALSE, item.X_WS.data());
      glBindVertexArray(p.vao);
      glDrawArrays(GL_TRIANGLES, 0, p.count);
    }
    glDisable(GL_BLEND);
  }
  glDisable(GL_STENCIL_TEST);

  // The robot, then markers on highlighted joints drawn over it.
  glEnable(GL_DEPTH_TEST);
  glUseProgram(gl.robot);
  glUniformMatrix4fv(glGetUniformLocation(gl.robot, "u_view_projection"), 1, GL_FALSE,
                     view_projection.data());
  glUniform3f(glGetUniformLocation(gl.robot, "u_eye"), eye.x(), eye.y(), eye.z());
  glUniform3f(glGetUniformLocation(gl.robot, "u_key"), kKeyLight.x(), kKeyLight.y(), kKeyLight.z());
  glUniform3f(glGetUniformLocation(gl.robot, "u_fill"), kFillLight.x(), kFillLight.y(),
              kFillLight.z());
  const GLint model = glGetUniformLocation(gl.robot, "u_model");
  const GLint normal = glGetUniformLocation(gl.robot, "u_normal_matrix");
  const GLint color = glGetUniformLocation(gl.robot, "u_color");
  const GLint emissive = glGetUniformLocation(gl.robot, "u_emissive");
  auto draw = [&](const Primitive& p, const Eigen::Matrix4f& X_WS, const Eigen::Vector3f& c,
                  float glow) {
    const Eigen::Matrix3f normal_matrix = X_WS.block<3, 3>(0, 0).inverse().transpose();
    glUniformMatrix4fv(model, 1, GL_FALSE, X_WS.data());
    glUniformMatrix3fv(normal, 1, GL_FALSE, normal_matrix.data());
    glUniform3f(color, c.x(), c.y(), c.z());
    glUniform1f(emissive, glow);
    glBindVertexArray(p.vao);
    glDrawArrays(GL_TRIANGLES, 0, p.count);
  };
  for (const DrawItem& item : scene.items)
    draw(gl.PrimitiveFor(item.kind), item.X_WS, item.color, item.highlighted ? 0.25f : 0.0f);
  if (!scene.markers.empty()) {
    glDisable(GL_DEPTH_TEST);
    for (const Eigen::Vector3f& m : scene.markers) {
      Eigen::Matrix4f X = Eigen::Matrix4f::Identity();
      X.block<3, 3>(0, 0) *= 0.014f;
      X.block<3, 1>(0, 3) = m;
      draw(gl.sphere, X, Eigen::Vector3f(1.0f, 0.25f, 0.1f), 0.5f);
    }
  }
  glBindVertexArray(0);

  // Resolve the samples, read back, and flip: GL rows run bottom-up.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.draw_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl.read_fbo);
  glBlitFramebuffer(0, 0, s.width, s.height, 0, 0, s.width, s.height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.read_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.rgba.resize(static_cast<std::size_t>(s.width) * s.height * 4);
  glReadPixels(0, 0, s.width, s.height, GL_RGBA, GL_UNSIGNED_BYTE, gl.rgba.data());
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    return Fail("renderer", "OpenGL error " + std::to_string(error));

  Image image;
  image.width = s.width;
  image.height = s.height;
  image.rgb.resize(static_cast<std::size_t>(s.width) * s.height * 3);
  for (int y = 0; y < s.height; ++y) {
    const std::uint8_t* src =
        gl.rgba.data() + static_cast<std::size_t>(s.height - 1 - y) * s.width * 4;
    std::uint8_t* dst = image.rgb.data() + static_cast<std::size_t>(y) * s.width * 3;
    for (int x = 0; x < s.width; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

}  // namespace odori::renders
