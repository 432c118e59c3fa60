// A headless OpenGL ES 3.2 context through EGL, with no window system: Mesa's surfaceless platform
// on machines without a GPU (llvmpipe: developers' machines and CI) and the EGL device platform on
// NVIDIA GPUs. The platform is chosen automatically (a device if one is enumerable, else
// surfaceless) or by the environment variable HANDPOSE_EGL_PLATFORM=surfaceless|device. Rendering
// goes to framebuffer objects; the context has no default surface.
//
// A context is current on one thread at a time: create it, call MakeCurrent() on the thread that
// renders, and keep all GL objects' lifetimes inside the context's. A second thread renders with a
// sibling: another context on the same display (NewSibling), made on and used by that thread.
#pragma once

#include <memory>
#include <string>

namespace handpose {

enum class EglPlatform { kAuto, kSurfaceless, kDevice };

struct EglContextOptions {
  // kAuto: HANDPOSE_EGL_PLATFORM if set, else device, else surfaceless.
  EglPlatform platform = EglPlatform::kAuto;
  // Which EGL device to use on the device platform.
  int device_index = 0;

  void Check() const;
};

class EglContext {
 public:
  // Opens a display and creates a current GLES 3.2 context. Throws Error saying which step failed
  // and what is missing (no EGL display, no GLES 3.2, ...).
  explicit EglContext(const EglContextOptions& options = {});
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void MakeCurrent() const;
  // Another context on this context's display (the same GPU or llvmpipe), current on the calling
  // thread: for rendering on a second thread beside this one (render_thread.h). It shares no GL
  // objects with this one and does not own the display, so it must be destroyed before this context.
  std::unique_ptr<EglContext> NewSibling() const;
  // "surfaceless" or "device".
  const std::string& platform() const;
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)", "OpenGL ES 3.2 Mesa 22.3.6".
  const std::string& renderer() const;
  const std::string& version() const;

 private:
  struct State;
  explicit EglContext(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace handpose
