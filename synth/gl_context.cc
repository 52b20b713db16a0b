#include "synth/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace qmocap::synth {
namespace {

// The OSMesa interface, declared here so that <GL/osmesa.h> (which pulls in the
// compatibility <GL/gl.h>) stays out of the build.
using OSMesaContext = struct osmesa_context*;
using OsmesaCreateContextAttribsFn = OSMesaContext (*)(const int*,
                                                       OSMesaContext);
using OsmesaMakeCurrentFn = unsigned char (*)(OSMesaContext, void*, GLenum,
                                              GLsizei, GLsizei);
using OsmesaDestroyContextFn = void (*)(OSMesaContext);
using OsmesaGetProcAddressFn = void* (*)(const char*);
constexpr int kOsmesaFormat = 0x22;
constexpr int kOsmesaDepthBits = 0x30;
constexpr int kOsmesaStencilBits = 0x31;
constexpr int kOsmesaAccumBits = 0x32;
constexpr int kOsmesaProfile = 0x33;
constexpr int kOsmesaCoreProfile = 0x34;
constexpr int kOsmesaContextMajor = 0x36;
constexpr int kOsmesaContextMinor = 0x37;

// Libraries stay loaded for the life of the process: Mesa registers exit
// handlers that must not outlive their code.
void* OpenFirst(std::initializer_list<const char*> names, std::string* error) {
  std::string tried;
  for (const char* name : names) {
    if (void* handle = dlopen(name, RTLD_NOW | RTLD_LOCAL)) return handle;
    tried += std::string(tried.empty() ? "" : ", ") + name;
  }
  *error =
      "cannot load " + tried + " (" + (dlerror() ? "dlopen failed" : "") + ")";
  return nullptr;
}

struct OsmesaLib {
  OsmesaCreateContextAttribsFn create = nullptr;
  OsmesaMakeCurrentFn make_current = nullptr;
  OsmesaDestroyContextFn destroy = nullptr;
  OsmesaGetProcAddressFn get_proc = nullptr;
  std::string error;
};

const OsmesaLib& Osmesa() {
  static const OsmesaLib lib = [] {
    OsmesaLib l;
    void* h = OpenFirst({"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"},
                        &l.error);
    if (h == nullptr) return l;
    l.create = reinterpret_cast<OsmesaCreateContextAttribsFn>(
        dlsym(h, "OSMesaCreateContextAttribs"));
    l.make_current =
        reinterpret_cast<OsmesaMakeCurrentFn>(dlsym(h, "OSMesaMakeCurrent"));
    l.destroy = reinterpret_cast<OsmesaDestroyContextFn>(
        dlsym(h, "OSMesaDestroyContext"));
    l.get_proc = reinterpret_cast<OsmesaGetProcAddressFn>(
        dlsym(h, "OSMesaGetProcAddress"));
    if (!l.create || !l.make_current || !l.destroy || !l.get_proc) {
      l.error = "libOSMesa lacks OSMesaCreateContextAttribs";
      l.create = nullptr;
    }
    return l;
  }();
  return lib;
}

struct EglLib {
  PFNEGLGETPROCADDRESSPROC get_proc = nullptr;
  PFNEGLQUERYSTRINGPROC query_string = nullptr;
  PFNEGLINITIALIZEPROC initialize = nullptr;
  PFNEGLBINDAPIPROC bind_api = nullptr;
  PFNEGLCREATECONTEXTPROC create_context = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_context = nullptr;
  PFNEGLMAKECURRENTPROC make_current = nullptr;
  PFNEGLGETERRORPROC get_error = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
  std::string error;
};

const EglLib& Egl() {
  static const EglLib lib = [] {
    EglLib l;
    void* h = OpenFirst({"libEGL.so.1", "libEGL.so"}, &l.error);
    if (h == nullptr) return l;
    l.get_proc = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(
        dlsym(h, "eglGetProcAddress"));
    if (l.get_proc == nullptr) {
      l.error = "libEGL lacks eglGetProcAddress";
      return l;
    }
    auto load = [&](const char* name) -> void* {
      void* p = dlsym(h, name);
      return p ? p : reinterpret_cast<void*>(l.get_proc(name));
    };
    l.query_string =
        reinterpret_cast<PFNEGLQUERYSTRINGPROC>(load("eglQueryString"));
    l.initialize =
        reinterpret_cast<PFNEGLINITIALIZEPROC>(load("eglInitialize"));
    l.bind_api = reinterpret_cast<PFNEGLBINDAPIPROC>(load("eglBindAPI"));
    l.create_context =
        reinterpret_cast<PFNEGLCREATECONTEXTPROC>(load("eglCreateContext"));
    l.destroy_context =
        reinterpret_cast<PFNEGLDESTROYCONTEXTPROC>(load("eglDestroyContext"));
    l.make_current =
        reinterpret_cast<PFNEGLMAKECURRENTPROC>(load("eglMakeCurrent"));
    l.get_error = reinterpret_cast<PFNEGLGETERRORPROC>(load("eglGetError"));
    l.get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        l.get_proc("eglGetPlatformDisplayEXT"));
    l.query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(
        l.get_proc("eglQueryDevicesEXT"));
    l.query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
        l.get_proc("eglQueryDeviceStringEXT"));
    if (!l.query_string || !l.initialize || !l.bind_api || !l.create_context ||
        !l.destroy_context || !l.make_current || !l.get_error) {
      l.error = "libEGL lacks core EGL 1.4 entry points";
      l.get_proc = nullptr;
    }
    return l;
  }();
  return lib;
}

bool HasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view all(list);
  std::size_t pos = 0;
  while ((pos = all.find(name, pos)) != std::string_view::npos) {
    const bool start_ok = pos == 0 || all[pos - 1] == ' ';
    const std::size_t end = pos + name.size();
    const bool end_ok = end == all.size() || all[end] == ' ';
    if (start_ok && end_ok) return true;
    pos = end;
  }
  return false;
}

}  // namespace

struct GlContext::Impl {
  Backend backend = Backend::kOsmesa;
  GlApi gl;
  std::string description;
  // OSMesa
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> osmesa_buffer;  // OSMesa needs a bound buffer
  // EGL
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext egl = EGL_NO_CONTEXT;

  ~Impl() {
    if (osmesa != nullptr) Osmesa().destroy(osmesa);
    if (egl != EGL_NO_CONTEXT) {
      Egl().make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE,
                         EGL_NO_CONTEXT);
      Egl().destroy_context(display, egl);
    }
  }

  bool MakeCurrent() {
    if (backend == Backend::kOsmesa) {
      return Osmesa().make_current(osmesa, osmesa_buffer.data(),
                                   GL_UNSIGNED_BYTE, 4, 4) != 0;
    }
    return Egl().make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl) ==
           EGL_TRUE;
  }

  // Loads the table and checks the version; "" on success.
  std::string Finish(const std::function<void*(const char*)>& get_proc) {
    const std::string missing = gl.Load(get_proc);
    if (!missing.empty()) return "missing entry point " + missing;
    auto str = [&](GLenum e) {
      const GLubyte* s = gl.GetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
    };
    const std::string version = str(GL_VERSION);
    if (version.empty()) return "glGetString(GL_VERSION) returned NULL";
    GLint major = 0, minor = 0;
    gl.GetIntegerv(GL_MAJOR_VERSION, &major);
    gl.GetIntegerv(GL_MINOR_VERSION, &minor);
    if (major * 10 + minor < 33) return "OpenGL " + version + " is below 3.3";
    description += ": " + version + ", " + str(GL_RENDERER);
    return "";
  }
};

std::string_view BackendName(Backend backend) {
  return backend == Backend::kOsmesa ? "osmesa" : "egl";
}

std::optional<Backend> ParseBackend(std::string_view name) {
  if (name == "osmesa") return Backend::kOsmesa;
  if (name == "egl") return Backend::kEgl;
  return std::nullopt;
}

namespace {

std::unique_ptr<GlContext::Impl> CreateOsmesa(std::string* error) {
  const OsmesaLib& lib = Osmesa();
  if (lib.create == nullptr) {
    *error = lib.error;
    return nullptr;
  }
  auto impl = std::make_unique<GlContext::Impl>();
  impl->backend = Backend::kOsmesa;
  impl->description = "osmesa";
  // Core 4.5 is the most llvmpipe offers; ask for the first that works.
  for (int version : {45, 33}) {
    const int attribs[] = {kOsmesaFormat,
                           0x1908 /* GL_RGBA */,
                           kOsmesaDepthBits,
                           24,
                           kOsmesaStencilBits,
                           0,
                           kOsmesaAccumBits,
                           0,
                           kOsmesaProfile,
                           kOsmesaCoreProfile,
                           kOsmesaContextMajor,
                           version / 10,
                           kOsmesaContextMinor,
                           version % 10,
                           0};
    impl->osmesa = lib.create(attribs, nullptr);
    if (impl->osmesa != nullptr) break;
  }
  if (impl->osmesa == nullptr) {
    *error = "OSMesaCreateContextAttribs failed for a 3.3 core context";
    return nullptr;
  }
  impl->osmesa_buffer.assign(4 * 4 * 4, 0);
  if (!impl->MakeCurrent()) {
    *error = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  const std::string why =
      impl->Finish([&](const char* name) { return lib.get_proc(name); });
  if (!why.empty()) {
    *error = why;
    return nullptr;
  }
  return impl;
}

// The EGL display: a hardware device when the driver enumerates one, else
// Mesa's surfaceless platform, else any enumerated (software) device.
EGLDisplay OpenEglDisplay(std::string* which, std::string* error) {
  const EglLib& lib = Egl();
  const char* client = lib.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (lib.get_platform_display == nullptr ||
      !HasExtension(client, "EGL_EXT_platform_base")) {
    *error = "EGL lacks EGL_EXT_platform_base";
    return EGL_NO_DISPLAY;
  }
  std::vector<EGLDeviceEXT> devices;
  if (HasExtension(client, "EGL_EXT_device_enumeration") &&
      lib.query_devices != nullptr) {
    EGLint n = 0;
    if (lib.query_devices(0, nullptr, &n) == EGL_TRUE && n > 0) {
      devices.resize(n);
      lib.query_devices(n, devices.data(), &n);
      devices.resize(n);
    }
  }
  auto is_software = [&](EGLDeviceEXT d) {
    const char* ext = lib.query_device_string
                          ? lib.query_device_string(d, EGL_EXTENSIONS)
                          : nullptr;
    return HasExtension(ext, "EGL_MESA_device_software");
  };
  auto try_display = [&](EGLenum platform, void* native) {
    EGLDisplay d = lib.get_platform_display(platform, native, nullptr);
    if (d == EGL_NO_DISPLAY) return EGL_NO_DISPLAY;
    EGLint major = 0, minor = 0;
    if (lib.initialize(d, &major, &minor) != EGL_TRUE) return EGL_NO_DISPLAY;
    return d;
  };
  if (HasExtension(client, "EGL_EXT_platform_device")) {
    for (EGLDeviceEXT d : devices) {
      if (is_software(d)) continue;
      EGLDisplay dpy = try_display(EGL_PLATFORM_DEVICE_EXT, d);
      if (dpy != EGL_NO_DISPLAY) {
        *which = "egl device";
        return dpy;
      }
    }
  }
  if (HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay dpy =
        try_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY);
    if (dpy != EGL_NO_DISPLAY) {
      *which = "egl surfaceless";
      return dpy;
    }
  }
  if (HasExtension(client, "EGL_EXT_platform_device")) {
    for (EGLDeviceEXT d : devices) {
      EGLDisplay dpy = try_display(EGL_PLATFORM_DEVICE_EXT, d);
      if (dpy != EGL_NO_DISPLAY) {
        *which = "egl device";
        return dpy;
      }
    }
  }
  *error = "no EGL display (tried device and surfaceless platforms)";
  return EGL_NO_DISPLAY;
}

std::unique_ptr<GlContext::Impl> CreateEgl(std::string* error) {
  const EglLib& lib = Egl();
  if (lib.get_proc == nullptr) {
    *error = lib.error;
    return nullptr;
  }
  std::string which;
  EGLDisplay display = OpenEglDisplay(&which, error);
  if (display == EGL_NO_DISPLAY) return nullptr;
  const char* ext = lib.query_string(display, EGL_EXTENSIONS);
  if (!HasExtension(ext, "EGL_KHR_surfaceless_context") ||
      !HasExtension(ext, "EGL_KHR_no_config_context")) {
    *error =
        "EGL display lacks EGL_KHR_surfaceless_context or "
        "EGL_KHR_no_config_context";
    return nullptr;
  }
  if (lib.bind_api(EGL_OPENGL_API) != EGL_TRUE) {
    *error = "eglBindAPI(EGL_OPENGL_API) failed";
    return nullptr;
  }
  auto impl = std::make_unique<GlContext::Impl>();
  impl->backend = Backend::kEgl;
  impl->description = which;
  impl->display = display;
  for (int version : {45, 33}) {
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              version / 10,
                              EGL_CONTEXT_MINOR_VERSION,
                              version % 10,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    impl->egl =
        lib.create_context(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (impl->egl != EGL_NO_CONTEXT) break;
  }
  if (impl->egl == EGL_NO_CONTEXT) {
    *error = "eglCreateContext failed for a 3.3 core context";
    return nullptr;
  }
  if (!impl->MakeCurrent()) {
    *error = "eglMakeCurrent failed";
    return nullptr;
  }
  const std::string why = impl->Finish([&](const char* name) {
    return reinterpret_cast<void*>(lib.get_proc(name));
  });
  if (!why.empty()) {
    *error = why;
    return nullptr;
  }
  return impl;
}

}  // namespace

std::optional<GlContext> GlContext::TryCreate(Backend backend,
                                              std::string* error) {
  std::string why;
  auto impl =
      backend == Backend::kOsmesa ? CreateOsmesa(&why) : CreateEgl(&why);
  if (impl == nullptr) {
    if (error != nullptr)
      *error = std::string(BackendName(backend)) + ": " + why;
    return std::nullopt;
  }
  return GlContext(std::move(impl));
}

GlContext GlContext::Create(Backend backend) {
  std::string error;
  std::optional<GlContext> context = TryCreate(backend, &error);
  if (!context) throw std::runtime_error("no OpenGL context: " + error);
  return std::move(*context);
}

GlContext::GlContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlContext::GlContext(GlContext&&) noexcept = default;
GlContext& GlContext::operator=(GlContext&&) noexcept = default;
GlContext::~GlContext() = default;

void GlContext::MakeCurrent() {
  if (!impl_->MakeCurrent()) {
    throw std::runtime_error("cannot make the " +
                             std::string(BackendName(impl_->backend)) +
                             " context current");
  }
}
const GlApi& GlContext::gl() const { return impl_->gl; }
Backend GlContext::backend() const { return impl_->backend; }
const std::string& GlContext::description() const { return impl_->description; }

}  // namespace qmocap::synth
