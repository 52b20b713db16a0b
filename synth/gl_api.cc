#include "synth/gl_api.h"

namespace qmocap::synth {

std::string GlApi::Load(const std::function<void*(const char*)>& get_proc) {
#define QMOCAP_GL_LOAD(name, type)                     \
  name = reinterpret_cast<type>(get_proc("gl" #name)); \
  if (name == nullptr) return "gl" #name;
  QMOCAP_GL_FUNCTIONS(QMOCAP_GL_LOAD)
#undef QMOCAP_GL_LOAD
  return "";
}

}  // namespace qmocap::synth
