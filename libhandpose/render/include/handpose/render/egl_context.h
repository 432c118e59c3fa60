// A headless OpenGL ES 3.2 context through EGL, with no window system: Mesa's surfaceless platform
// on machines without a GPU (llvmpipe: developers' machines and CI) and the EGL device platform on
// NVIDIA GPUs. The platform is chosen automatically (a device if one is enumerable, else
// surfaceless) or by the environment variable HANDPOSE_EGL_PLATFORM=surfaceless|device. Rendering
// goes to framebuffer objects; the context has no default surface.
//
// A context is current on one thread at a time: create it, call MakeCurrent() on the thread that
// renders, and keep all GL objects' lifetimes inside the context's. A second thread renders with a
// sibling: another context on the same display (NewSibling), made on and used by that thread.
//
// llvmpipe rasterises on threads of its own unless told otherwise, and Mesa 22's threaded
// rasteriser frees a scene's fence while the rasteriser thread that signalled it may still be
// unlocking the fence's mutex (lp_fence_signalled polls the count without the lock): a write into
// freed memory that corrupted the heap in about one of 80 sequence fits (docs/results.md,
// "Depth renderer"). So by default the first context of the process asks llvmpipe for no rasteriser
// threads (LP_NUM_THREADS=0, unless the environment already sets it): each context then draws
// entirely on the thread that calls it, and work is spread over the cores by rendering threads of
// our own (render_thread.h). The screen is made once a process, so the first context's choice holds.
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
  // llvmpipe's rasteriser threads (LP_NUM_THREADS) when the environment does not set them: 0 draws
  // on the calling thread only (safe, see above); -1 leaves Mesa's default (one a core). Ignored by
  // GPU drivers, and by every context after the process's first.
  int software_rasterizer_threads = 0;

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
