// Headless OpenGL 3.3+ core contexts: OSMesa (software, the default) and EGL
// (surfaceless Mesa, or the EGL device platform of a GPU driver when
// EGL_EXT_device_enumeration offers a hardware device).
//
// Both libraries are opened with dlopen at run time and every gl* entry point
// is loaded through the backend's own GetProcAddress into the context's GlApi
// (see gl_api.h), so a binary never depends on which libGL the linker saw.
// Rendering goes to framebuffers the caller creates; the contexts have no
// default framebuffer worth drawing into.
#ifndef QMOCAP_SYNTH_GL_CONTEXT_H_
#define QMOCAP_SYNTH_GL_CONTEXT_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "synth/gl_api.h"

namespace qmocap::synth {

enum class Backend { kOsmesa, kEgl };

std::string_view BackendName(Backend backend);  // "osmesa", "egl"
std::optional<Backend> ParseBackend(std::string_view name);

// A current OpenGL context with its function table. Move-only; destroying it
// releases the context. One context is current per thread at a time: call
// MakeCurrent() before using gl() when several are alive on one thread.
class GlContext {
 public:
  // Creates a 3.3+ core context on `backend` and makes it current; nullopt
  // with a reason in `*error` when the backend is not available.
  static std::optional<GlContext> TryCreate(Backend backend,
                                            std::string* error);
  // As TryCreate, but throws std::runtime_error with the reason.
  static GlContext Create(Backend backend);

  GlContext(GlContext&&) noexcept;
  GlContext& operator=(GlContext&&) noexcept;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  ~GlContext();

  void MakeCurrent();
  const GlApi& gl() const;
  Backend backend() const;
  // "osmesa: 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)" and the like.
  const std::string& description() const;

  struct Impl;

 private:
  explicit GlContext(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_GL_CONTEXT_H_
