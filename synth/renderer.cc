#include "synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "synth/textures.h"
#include "tracker/model/error.h"

namespace qmocap::synth {
namespace {

constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_colour;
uniform mat4 u_clip_from_model;
uniform mat4 u_camera_from_model;
uniform mat3 u_normal_to_camera;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_colour;
void main() {
  v_colour = a_colour;
  v_position = (u_camera_from_model * vec4(a_position, 1.0)).xyz;
  v_normal = u_normal_to_camera * a_normal;
  v_uv = a_uv;
  gl_Position = u_clip_from_model * vec4(a_position, 1.0);
}
)";

constexpr const char* kMeshFragment = R"(#version 330 core
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_colour;
uniform sampler2D u_texture;
uniform int u_use_texture;
uniform vec3 u_colour;        // display colour when untextured
uniform int u_label;          // part id + 1; 0 for props
uniform vec3 u_light_dir;     // towards the key light, camera frame
uniform vec3 u_key;           // key colour * intensity
uniform vec3 u_ambient;       // ambient colour * intensity
uniform float u_specular;
uniform float u_shininess;
uniform float u_gamma;         // the camera's encoding gamma
uniform float u_exposure;
const float kAuthoringGamma = 2.2;  // colours and textures are display values
layout(location = 0) out vec4 o_colour;
layout(location = 1) out uvec2 o_label_depth;
void main() {
  vec3 n = normalize(v_normal);
  vec3 view = normalize(-v_position);
  if (dot(n, view) < 0.0) n = -n;
  vec3 display = u_use_texture != 0 ? texture(u_texture, v_uv).rgb
                                     : u_colour * v_colour;
  vec3 albedo = pow(display, vec3(kAuthoringGamma));
  float diffuse = max(dot(n, u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + view);
  float spec = diffuse > 0.0 ? u_specular * pow(max(dot(n, h), 0.0), u_shininess)
                             : 0.0;
  vec3 linear = albedo * (u_ambient + u_key * diffuse) + u_key * spec;
  o_colour = vec4(pow(clamp(linear * u_exposure, 0.0, 1.0), vec3(1.0 / u_gamma)), 1.0);
  // Props write their depth too: static props are composited by it.
  uint depth_mm = uint(clamp(round(v_position.z * 1000.0), 1.0, 65535.0));
  o_label_depth = uvec2(uint(u_label), depth_mm);
}
)";

GLuint Compile(const GlApi& gl, GLenum type, const char* source) {
  const GLuint s = gl.CreateShader(type);
  gl.ShaderSource(s, 1, &source, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetShaderInfoLog(s, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("shader compilation failed: ") + log);
  }
  return s;
}

GLuint Link(const GlApi& gl, const char* vs, const char* fs) {
  const GLuint v = Compile(gl, GL_VERTEX_SHADER, vs);
  const GLuint f = Compile(gl, GL_FRAGMENT_SHADER, fs);
  const GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetProgramInfoLog(p, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("shader link failed: ") + log);
  }
  return p;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
};

GpuMesh Upload(const GlApi& gl, const Mesh& mesh) {
  GpuMesh g;
  gl.GenVertexArrays(1, &g.vao);
  gl.BindVertexArray(g.vao);
  gl.GenBuffers(1, &g.vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  gl.BufferData(GL_ARRAY_BUFFER, mesh.vertices.size() * sizeof(Vertex),
                mesh.vertices.data(), GL_STATIC_DRAW);
  gl.GenBuffers(1, &g.ibo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                mesh.indices.size() * sizeof(std::uint32_t),
                mesh.indices.data(), GL_STATIC_DRAW);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                         reinterpret_cast<void*>(offsetof(Vertex, position)));
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                         reinterpret_cast<void*>(offsetof(Vertex, normal)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                         reinterpret_cast<void*>(offsetof(Vertex, uv)));
  gl.EnableVertexAttribArray(3);
  gl.VertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                         reinterpret_cast<void*>(offsetof(Vertex, colour)));
  gl.BindVertexArray(0);
  g.count = static_cast<GLsizei>(mesh.indices.size());
  return g;
}

GLuint UploadTexture(const GlApi& gl, const cv::Mat& rgb, bool mipmaps) {
  GLuint t = 0;
  gl.GenTextures(1, &t);
  gl.BindTexture(GL_TEXTURE_2D, t);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  cv::Mat packed = rgb.isContinuous() ? rgb : rgb.clone();
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, packed.cols, packed.rows, 0, GL_RGB,
                GL_UNSIGNED_BYTE, packed.data);
  if (mipmaps) {
    gl.GenerateMipmap(GL_TEXTURE_2D);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                     GL_LINEAR_MIPMAP_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  } else {
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  return t;
}

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

}  // namespace

void RenderedFrame::Resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n =
      static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  rgb.resize(3 * n);
  mask.resize(n);
  depth_mm.resize(n);
}

void RendererOptions::Check() const {
  if (!(near_m > 0.0) || !(far_m > near_m)) {
    throw InputError("", "renderer.near_m/far_m", "need 0 < near_m < far_m");
  }
  tessellation.Check();
}

Eigen::Matrix4d Renderer::ClipFromCamera(const Camera& camera, double near_m,
                                         double far_m) {
  // Derivation (x, y, z in the OpenCV camera frame, z > 0 in front):
  //   u = (fx x + s y + cx z) / z, x_window = u + 0.5, x_ndc = 2 x_window / W -
  //   1 v = (fy y + cy z) / z, y_window = H - v - 0.5, y_ndc = 2 y_window / H -
  //   1 w_clip = z; z_ndc = -1 at z = near, +1 at z = far.
  const double w = camera.width, h = camera.height;
  const Eigen::Matrix3d& K = camera.K;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * K(0, 0) / w;
  p(0, 1) = 2.0 * K(0, 1) / w;
  p(0, 2) = 2.0 * (K(0, 2) + 0.5) / w - 1.0;
  p(1, 1) = -2.0 * K(1, 1) / h;
  p(1, 2) = 1.0 - 2.0 * (K(1, 2) + 0.5) / h;
  p(2, 2) = (far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = 1.0;
  return p;
}

struct Renderer::Impl {
  GlContext* context;
  const GlApi& gl;
  RenderSetup setup;
  RendererOptions options;
  int width, height;
  GLuint fbo = 0, colour_rb = 0, label_rb = 0, depth_rb = 0;
  GLuint mesh_program = 0;
  cv::Mat background_rgb;  // final display colours, composited on readback
  // Static props are rendered once into background_rgb; their depth decides
  // per pixel whether they hide what is drawn each frame.
  std::vector<bool> prop_is_static;
  std::vector<std::uint16_t> static_depth_mm;  // top row first, 0 = none
  bool has_static_props = false;
  std::array<GpuMesh, kNumParts> parts;
  std::array<GLuint, kNumParts> part_textures{};
  std::vector<GpuMesh> props;
  Eigen::Matrix4d clip_from_camera;
  // Uniform locations.
  GLint u_clip = -1, u_camera = -1, u_normal = -1, u_use_texture = -1,
        u_colour = -1, u_label = -1, u_light = -1, u_key = -1, u_ambient = -1,
        u_specular = -1, u_shininess = -1, u_gamma = -1, u_exposure = -1,
        u_texture = -1;
  std::vector<std::uint8_t> rgba_scratch;
  std::vector<std::uint16_t> label_depth_scratch;

  Impl(GlContext* c, const RenderSetup& s, const RendererOptions& o)
      : context(c), gl(c->gl()), setup(s), options(o) {
    width = setup.camera.width;
    height = setup.camera.height;
    clip_from_camera =
        ClipFromCamera(setup.camera, options.near_m, options.far_m);
    CreateFramebuffer();
    mesh_program = Link(gl, kMeshVertex, kMeshFragment);
    auto loc = [&](GLuint p, const char* n) {
      return gl.GetUniformLocation(p, n);
    };
    u_clip = loc(mesh_program, "u_clip_from_model");
    u_camera = loc(mesh_program, "u_camera_from_model");
    u_normal = loc(mesh_program, "u_normal_to_camera");
    u_use_texture = loc(mesh_program, "u_use_texture");
    u_colour = loc(mesh_program, "u_colour");
    u_label = loc(mesh_program, "u_label");
    u_light = loc(mesh_program, "u_light_dir");
    u_key = loc(mesh_program, "u_key");
    u_ambient = loc(mesh_program, "u_ambient");
    u_specular = loc(mesh_program, "u_specular");
    u_shininess = loc(mesh_program, "u_shininess");
    u_gamma = loc(mesh_program, "u_gamma");
    u_exposure = loc(mesh_program, "u_exposure");
    u_texture = loc(mesh_program, "u_texture");

    const std::array<PartShape, kNumParts> shapes = setup.model.Shapes();
    for (int p = 0; p < kNumParts; ++p) {
      parts[p] = Upload(gl, TessellatePart(shapes[p], options.tessellation));
      part_textures[p] =
          UploadTexture(gl,
                        MakePartTexture(setup.appearance.parts[p], shapes[p],
                                        setup.seed * 1000003ULL +
                                            static_cast<std::uint64_t>(p)),
                        true);
    }
    for (std::size_t i = 0; i < setup.prop_meshes.size(); ++i) {
      Mesh mesh = setup.prop_meshes[i].mesh;
      // A colour given in the scene replaces the file's colours.
      if (setup.props[i].colour || !setup.prop_meshes[i].vertex_colours) {
        for (Vertex& v : mesh.vertices)
          v.colour[0] = v.colour[1] = v.colour[2] = 1.0f;
      }
      props.push_back(Upload(gl, mesh));
    }
    background_rgb = PrepareBackground().clone();
    for (const Prop& p : setup.props) {
      prop_is_static.push_back(p.amplitude.isZero() && p.spin_deg_per_s == 0.0);
      has_static_props = has_static_props || prop_is_static.back();
    }
    rgba_scratch.resize(4 * static_cast<std::size_t>(width) * height);
    label_depth_scratch.resize(2 * static_cast<std::size_t>(width) * height);
    if (has_static_props) RenderStaticProps();
    if (gl.GetError() != GL_NO_ERROR) {
      throw std::runtime_error("OpenGL error while setting up the renderer");
    }
  }

  // Bakes the static props into the background and keeps their depth.
  void RenderStaticProps() {
    BeginFrame();
    DrawProps(0.0, /*static_ones=*/true);
    ReadPixels(true);
    RenderedFrame baked;
    baked.Resize(width, height);
    has_static_props = false;  // composite over the plain background
    Composite(true, &baked);
    has_static_props = true;
    std::memcpy(background_rgb.data, baked.rgb.data(), baked.rgb.size());
    static_depth_mm.assign(static_cast<std::size_t>(width) * height, 0);
    const std::size_t w = width;
    for (int y = 0; y < height; ++y) {
      const std::uint16_t* src =
          label_depth_scratch.data() + 2 * w * (height - 1 - y);
      for (std::size_t x = 0; x < w; ++x) {
        static_depth_mm[w * y + x] =
            rgba_scratch[4 * (w * (height - 1 - y) + x) + 3] != 0
                ? src[2 * x + 1]
                : 0;
      }
    }
  }

  // Background colours after brightness, exposure and the camera gamma, as
  // the shader treats surfaces: decode with 2.2, scale, encode with gamma.
  cv::Mat PrepareBackground() const {
    cv::Mat bg = setup.background;
    if (bg.cols != width || bg.rows != height || bg.type() != CV_8UC3) {
      throw std::runtime_error("background image has the wrong size or type");
    }
    const double gain = setup.background_brightness * setup.effects.exposure;
    const double g = setup.effects.gamma;
    if (gain == 1.0 && g == 2.2) return bg;
    cv::Mat lut(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) {
      const double linear = std::pow(i / 255.0, 2.2) * gain;
      lut.at<std::uint8_t>(i) = static_cast<std::uint8_t>(
          std::lround(255.0 * std::pow(std::min(linear, 1.0), 1.0 / g)));
    }
    cv::Mat out;
    cv::LUT(bg, lut, out);
    return out;
  }

  void CreateFramebuffer() {
    gl.GenFramebuffers(1, &fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto rb = [&](GLenum format, GLenum attachment) {
      GLuint r = 0;
      gl.GenRenderbuffers(1, &r);
      gl.BindRenderbuffer(GL_RENDERBUFFER, r);
      gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER,
                                 r);
      return r;
    };
    colour_rb = rb(GL_RGBA8, GL_COLOR_ATTACHMENT0);
    label_rb = rb(GL_RG16UI, GL_COLOR_ATTACHMENT1);
    depth_rb = rb(GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.DrawBuffers(2, buffers);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("incomplete framebuffer");
    }
  }

  ~Impl() {
    context->MakeCurrent();
    for (GpuMesh& m : parts) Free(m);
    for (GpuMesh& m : props) Free(m);
    gl.DeleteTextures(kNumParts, part_textures.data());
    gl.DeleteProgram(mesh_program);
    const GLuint rbs[] = {colour_rb, label_rb, depth_rb};
    gl.DeleteRenderbuffers(3, rbs);
    gl.DeleteFramebuffers(1, &fbo);
  }

  void Free(GpuMesh& m) {
    gl.DeleteBuffers(1, &m.vbo);
    gl.DeleteBuffers(1, &m.ibo);
    gl.DeleteVertexArrays(1, &m.vao);
  }

  void SetModel(const Eigen::Affine3d& camera_from_model) {
    const Eigen::Matrix4f clip =
        ToFloat(clip_from_camera * camera_from_model.matrix());
    const Eigen::Matrix4f cam = camera_from_model.matrix().cast<float>();
    const Eigen::Matrix3f normal =
        camera_from_model.linear().inverse().transpose().cast<float>();
    gl.UniformMatrix4fv(u_clip, 1, GL_FALSE, clip.data());
    gl.UniformMatrix4fv(u_camera, 1, GL_FALSE, cam.data());
    gl.UniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
  }

  // Clears the framebuffer and sets the per-frame uniforms.
  void BeginFrame() {
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.Viewport(0, 0, width, height);
    // The background is composited on readback where nothing was drawn
    // (alpha 0): cheaper on a software rasteriser than a full-screen pass.
    const GLfloat clear_colour[] = {0.0f, 0.0f, 0.0f, 0.0f};
    const GLuint clear_label[] = {0u, 0u, 0u, 0u};
    gl.ClearBufferfv(GL_COLOR, 0, clear_colour);
    gl.ClearBufferuiv(GL_COLOR, 1, clear_label);
    gl.DepthMask(GL_TRUE);
    gl.Clear(GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.UseProgram(mesh_program);
    const Lighting& l = setup.lighting;
    const Eigen::Isometry3d& cw = setup.camera.camera_from_world;
    const Eigen::Vector3d light = (cw.linear() * l.key.direction).normalized();
    const Eigen::Vector3d key = l.key.colour * l.key.intensity;
    const Eigen::Vector3d ambient = l.ambient_colour * l.ambient;
    gl.Uniform3f(u_light, light.x(), light.y(), light.z());
    gl.Uniform3f(u_key, key.x(), key.y(), key.z());
    gl.Uniform3f(u_ambient, ambient.x(), ambient.y(), ambient.z());
    gl.Uniform1f(u_specular, static_cast<float>(l.specular));
    gl.Uniform1f(u_shininess, static_cast<float>(l.shininess));
    gl.Uniform1f(u_gamma, static_cast<float>(setup.effects.gamma));
    gl.Uniform1f(u_exposure, static_cast<float>(setup.effects.exposure));
    gl.Uniform1i(u_texture, 0);
  }

  void DrawProps(double time_s, bool static_ones) {
    const Eigen::Isometry3d& cw = setup.camera.camera_from_world;
    gl.Uniform1i(u_use_texture, 0);
    gl.Uniform1i(u_label, 0);
    for (std::size_t i = 0; i < props.size(); ++i) {
      if (prop_is_static[i] != static_ones) continue;
      const Eigen::Vector3d c = setup.props[i].colour ? *setup.props[i].colour
                                : setup.prop_meshes[i].vertex_colours
                                    ? Eigen::Vector3d(1, 1, 1)
                                    : setup.prop_meshes[i].diffuse;
      gl.Uniform3f(u_colour, c.x(), c.y(), c.z());
      SetModel(Eigen::Affine3d(cw) * WorldFromProp(setup.props[i], time_s));
      gl.BindVertexArray(props[i].vao);
      gl.DrawElements(GL_TRIANGLES, props[i].count, GL_UNSIGNED_INT, nullptr);
    }
    gl.BindVertexArray(0);
  }

  void Render(const Kinematics& kin, double time_s, bool with_labels,
              RenderedFrame* out) {
    BeginFrame();
    // The person first: moving props behind it then fail the depth test early.
    const Eigen::Isometry3d& cw = setup.camera.camera_from_world;
    gl.Uniform1i(u_use_texture, 1);
    for (int p = 0; p < kNumParts; ++p) {
      gl.Uniform1i(u_label, p + 1);
      gl.BindTexture(GL_TEXTURE_2D, part_textures[p]);
      SetModel(Eigen::Affine3d(cw * kin.world_from_part[p]));
      gl.BindVertexArray(parts[p].vao);
      gl.DrawElements(GL_TRIANGLES, parts[p].count, GL_UNSIGNED_INT, nullptr);
    }
    DrawProps(time_s, /*static_ones=*/false);
    if (out->width != width || out->height != height)
      out->Resize(width, height);
    const bool need_labels = with_labels || has_static_props;
    ReadPixels(need_labels);
    Composite(with_labels, out);
  }

  void ReadPixels(bool labels) {
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE,
                  rgba_scratch.data());
    if (!labels) return;
    gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.ReadPixels(0, 0, width, height, GL_RG_INTEGER, GL_UNSIGNED_SHORT,
                  label_depth_scratch.data());
  }

  // Flips the rows (GL's first row is the bottom one), puts the background
  // where nothing was drawn or a static prop is nearer, and splits labels and
  // depth (the person only).
  void Composite(bool with_labels, RenderedFrame* out) {
    const std::size_t w = width;
    for (int y = 0; y < height; ++y) {
      const std::size_t gl_row = w * (height - 1 - y);
      const std::uint8_t* src = rgba_scratch.data() + 4 * gl_row;
      const std::uint16_t* ld = label_depth_scratch.data() + 2 * gl_row;
      const std::uint8_t* bg = background_rgb.ptr<std::uint8_t>(y);
      const std::uint16_t* sd =
          has_static_props ? static_depth_mm.data() + w * y : nullptr;
      std::uint8_t* dst = out->rgb.data() + 3 * w * y;
      std::uint8_t* mask = out->mask.data() + w * y;
      std::uint16_t* depth = out->depth_mm.data() + w * y;
      for (std::size_t x = 0; x < w; ++x) {
        bool drawn = src[4 * x + 3] != 0;
        if (drawn && sd != nullptr && sd[x] != 0 && sd[x] < ld[2 * x + 1])
          drawn = false;
        const std::uint8_t* p = drawn ? src + 4 * x : bg + 3 * x;
        dst[3 * x] = p[0];
        dst[3 * x + 1] = p[1];
        dst[3 * x + 2] = p[2];
        if (with_labels) {
          const std::uint16_t label = drawn ? ld[2 * x] : 0;
          mask[x] = static_cast<std::uint8_t>(label);
          depth[x] = label != 0 ? ld[2 * x + 1] : 0;
        }
      }
    }
  }
};

Renderer::Renderer(GlContext* context, const RenderSetup& setup,
                   RendererOptions options) {
  options.Check();
  setup.camera.Check("renderer camera");
  impl_ = std::make_unique<Impl>(context, setup, options);
}

Renderer::~Renderer() = default;

void Renderer::Render(const Kinematics& kin, double time_s, bool with_labels,
                      RenderedFrame* out) {
  impl_->Render(kin, time_s, with_labels, out);
}

}  // namespace qmocap::synth
