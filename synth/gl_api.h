// The OpenGL entry points synth uses, loaded at run time through the active
// backend's own GetProcAddress (OSMesaGetProcAddress or eglGetProcAddress).
//
// No gl* symbol is ever resolved at link time: libOSMesa and glvnd's libGL
// both export them, and whichever the linker picks first would silently steal
// the calls of the other backend. Every GL call in synth goes through a
// GlApi table obtained from the GlContext that is current.
#ifndef QMOCAP_SYNTH_GL_API_H_
#define QMOCAP_SYNTH_GL_API_H_

#include <GL/glcorearb.h>

#include <functional>
#include <string>

namespace qmocap::synth {

// X-macro list: (name, PFN type).
#define QMOCAP_GL_FUNCTIONS(X)                                 \
  X(GetString, PFNGLGETSTRINGPROC)                             \
  X(GetError, PFNGLGETERRORPROC)                               \
  X(GetIntegerv, PFNGLGETINTEGERVPROC)                         \
  X(Viewport, PFNGLVIEWPORTPROC)                               \
  X(Clear, PFNGLCLEARPROC)                                     \
  X(ClearColor, PFNGLCLEARCOLORPROC)                           \
  X(ClearBufferuiv, PFNGLCLEARBUFFERUIVPROC)                   \
  X(ClearBufferfv, PFNGLCLEARBUFFERFVPROC)                     \
  X(Enable, PFNGLENABLEPROC)                                   \
  X(Disable, PFNGLDISABLEPROC)                                 \
  X(DepthFunc, PFNGLDEPTHFUNCPROC)                             \
  X(DepthMask, PFNGLDEPTHMASKPROC)                             \
  X(ColorMaski, PFNGLCOLORMASKIPROC)                           \
  X(ReadPixels, PFNGLREADPIXELSPROC)                           \
  X(ReadBuffer, PFNGLREADBUFFERPROC)                           \
  X(DrawBuffers, PFNGLDRAWBUFFERSPROC)                         \
  X(PixelStorei, PFNGLPIXELSTOREIPROC)                         \
  X(Finish, PFNGLFINISHPROC)                                   \
  X(GenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                 \
  X(BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                 \
  X(FramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC) \
  X(CheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)   \
  X(DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)           \
  X(GenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)               \
  X(BindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)               \
  X(RenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)         \
  X(DeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)         \
  X(BlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC)                 \
  X(GenTextures, PFNGLGENTEXTURESPROC)                         \
  X(BindTexture, PFNGLBINDTEXTUREPROC)                         \
  X(TexImage2D, PFNGLTEXIMAGE2DPROC)                           \
  X(TexParameteri, PFNGLTEXPARAMETERIPROC)                     \
  X(ActiveTexture, PFNGLACTIVETEXTUREPROC)                     \
  X(DeleteTextures, PFNGLDELETETEXTURESPROC)                   \
  X(GenerateMipmap, PFNGLGENERATEMIPMAPPROC)                   \
  X(CreateShader, PFNGLCREATESHADERPROC)                       \
  X(ShaderSource, PFNGLSHADERSOURCEPROC)                       \
  X(CompileShader, PFNGLCOMPILESHADERPROC)                     \
  X(GetShaderiv, PFNGLGETSHADERIVPROC)                         \
  X(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)               \
  X(DeleteShader, PFNGLDELETESHADERPROC)                       \
  X(CreateProgram, PFNGLCREATEPROGRAMPROC)                     \
  X(AttachShader, PFNGLATTACHSHADERPROC)                       \
  X(LinkProgram, PFNGLLINKPROGRAMPROC)                         \
  X(GetProgramiv, PFNGLGETPROGRAMIVPROC)                       \
  X(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)             \
  X(UseProgram, PFNGLUSEPROGRAMPROC)                           \
  X(DeleteProgram, PFNGLDELETEPROGRAMPROC)                     \
  X(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)           \
  X(Uniform1i, PFNGLUNIFORM1IPROC)                             \
  X(Uniform1f, PFNGLUNIFORM1FPROC)                             \
  X(Uniform3f, PFNGLUNIFORM3FPROC)                             \
  X(Uniform4f, PFNGLUNIFORM4FPROC)                             \
  X(UniformMatrix3fv, PFNGLUNIFORMMATRIX3FVPROC)               \
  X(UniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)               \
  X(GenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                 \
  X(BindVertexArray, PFNGLBINDVERTEXARRAYPROC)                 \
  X(DeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)           \
  X(GenBuffers, PFNGLGENBUFFERSPROC)                           \
  X(BindBuffer, PFNGLBINDBUFFERPROC)                           \
  X(BufferData, PFNGLBUFFERDATAPROC)                           \
  X(DeleteBuffers, PFNGLDELETEBUFFERSPROC)                     \
  X(VertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)         \
  X(EnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC) \
  X(DrawElements, PFNGLDRAWELEMENTSPROC)                       \
  X(DrawArrays, PFNGLDRAWARRAYSPROC)

struct GlApi {
#define QMOCAP_GL_DECLARE(name, type) type name = nullptr;
  QMOCAP_GL_FUNCTIONS(QMOCAP_GL_DECLARE)
#undef QMOCAP_GL_DECLARE

  // Resolves every entry point with `get_proc` ("glViewport" -> address).
  // Returns the name of the first one that is missing, or "" on success.
  std::string Load(const std::function<void*(const char*)>& get_proc);
};

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_GL_API_H_
