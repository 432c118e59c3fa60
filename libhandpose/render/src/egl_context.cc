#include "handpose/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl32.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <sstream>
#include <vector>

#include "handpose/core/error.h"

namespace handpose {
namespace {

std::string EglErrorText(EGLint error) {
  std::ostringstream text;
  text << "EGL error 0x" << std::hex << error;
  return text.str();
}

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += length) {
    if ((p == extensions || p[-1] == ' ') && (p[length] == ' ' || p[length] == '\0')) return true;
  }
  return false;
}

EglPlatform PlatformFromEnvironment() {
  const char* text = std::getenv("HANDPOSE_EGL_PLATFORM");
  if (text == nullptr || *text == '\0') return EglPlatform::kAuto;
  if (std::strcmp(text, "surfaceless") == 0) return EglPlatform::kSurfaceless;
  if (std::strcmp(text, "device") == 0) return EglPlatform::kDevice;
  throw Error(std::string("HANDPOSE_EGL_PLATFORM='") + text + "' is not 'surfaceless' or 'device'");
}

const EGLint kContextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2, EGL_NONE};

}  // namespace

struct EglContext::State {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLConfig config = EGL_NO_CONFIG_KHR;
  // A sibling context leaves the display to the context it was made from.
  bool owns_display = true;
  std::string platform;
  std::string renderer;
  std::string version;
};

void EglContextOptions::Check() const {
  CheckInput(device_index >= 0, "EglContextOptions", "device_index must be >= 0");
  CheckInput(software_rasterizer_threads >= -1, "EglContextOptions",
             "software_rasterizer_threads must be >= 0, or -1 for Mesa's default");
}

EglContext::EglContext(const EglContextOptions& options) : state_(std::make_unique<State>()) {
  options.Check();
  // Read by llvmpipe when it makes its screen, at the process's first eglInitialize; a value the
  // user set is kept (setenv does not overwrite).
  if (options.software_rasterizer_threads >= 0) {
    setenv("LP_NUM_THREADS", std::to_string(options.software_rasterizer_threads).c_str(), 0);
  }
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_extensions == nullptr) throw Error("EGL: no client extensions (is libEGL with Mesa or NVIDIA installed?)");
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) throw Error("EGL: eglGetPlatformDisplayEXT is missing (EGL_EXT_platform_base)");

  EglPlatform platform = options.platform == EglPlatform::kAuto ? PlatformFromEnvironment() : options.platform;
  std::vector<EGLDeviceEXT> devices;
  if (platform != EglPlatform::kSurfaceless && HasExtension(client_extensions, "EGL_EXT_platform_device")) {
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLint count = 0;
    if (query_devices != nullptr && query_devices(0, nullptr, &count) && count > 0) {
      devices.resize(static_cast<std::size_t>(count));
      query_devices(count, devices.data(), &count);
      devices.resize(static_cast<std::size_t>(count));
    }
  }
  // Mesa enumerates a software device too; on auto, only prefer the device platform when a
  // hardware (DRM or NVIDIA) device is present.
  bool use_device = false;
  if (platform == EglPlatform::kDevice) {
    if (devices.size() <= static_cast<std::size_t>(options.device_index)) {
      throw Error("EGL: the device platform has " + std::to_string(devices.size()) + " devices, device " +
                  std::to_string(options.device_index) + " was asked for");
    }
    use_device = true;
  } else if (platform == EglPlatform::kAuto && !devices.empty()) {
    auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    const char* device_extensions = query_device_string ? query_device_string(devices[0], EGL_EXTENSIONS) : nullptr;
    use_device = HasExtension(device_extensions, "EGL_NV_device_cuda") || HasExtension(device_extensions, "EGL_EXT_device_drm");
  }
  if (!use_device && !HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    throw Error("EGL: neither an EGL device nor Mesa's surfaceless platform is available "
                "(install libegl-mesa0 and libgl1-mesa-dri, or an NVIDIA driver)");
  }
  state_->platform = use_device ? "device" : "surfaceless";
  const std::size_t device = static_cast<std::size_t>(options.device_index) < devices.size()
                                  ? static_cast<std::size_t>(options.device_index) : 0;
  state_->display = use_device ? get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[device], nullptr)
                               : get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (state_->display == EGL_NO_DISPLAY || !eglInitialize(state_->display, &major, &minor)) {
    throw Error("EGL: cannot open a " + state_->platform + " display (" + EglErrorText(eglGetError()) + ")");
  }
  if (!eglBindAPI(EGL_OPENGL_ES_API)) throw Error("EGL: OpenGL ES is not supported (" + EglErrorText(eglGetError()) + ")");
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  eglChooseConfig(state_->display, config_attributes, &config, 1, &configs);
  const bool no_config = HasExtension(eglQueryString(state_->display, EGL_EXTENSIONS), "EGL_KHR_no_config_context");
  if (configs == 0 && !no_config) throw Error("EGL: no OpenGL ES 3 configuration on the " + state_->platform + " display");
  state_->config = configs > 0 ? config : EGL_NO_CONFIG_KHR;
  state_->context = eglCreateContext(state_->display, state_->config, EGL_NO_CONTEXT, kContextAttributes);
  if (state_->context == EGL_NO_CONTEXT) {
    const EGLint error = eglGetError();
    eglTerminate(state_->display);
    throw Error("EGL: cannot create an OpenGL ES 3.2 context (" + EglErrorText(error) + ")");
  }
  MakeCurrent();
  state_->renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  state_->version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

EglContext::EglContext(std::unique_ptr<State> state) : state_(std::move(state)) {}

std::unique_ptr<EglContext> EglContext::NewSibling() const {
  auto sibling = std::make_unique<State>(*state_);
  sibling->owns_display = false;
  // The client API is per thread: the calling thread may never have bound one.
  if (!eglBindAPI(EGL_OPENGL_ES_API)) throw Error("EGL: OpenGL ES is not supported (" + EglErrorText(eglGetError()) + ")");
  sibling->context = eglCreateContext(state_->display, state_->config, EGL_NO_CONTEXT, kContextAttributes);
  if (sibling->context == EGL_NO_CONTEXT) {
    throw Error("EGL: cannot create a second OpenGL ES 3.2 context (" + EglErrorText(eglGetError()) + ")");
  }
  std::unique_ptr<EglContext> context(new EglContext(std::move(sibling)));
  context->MakeCurrent();
  return context;
}

EglContext::~EglContext() {
  if (state_->display == EGL_NO_DISPLAY) return;
  // Releases the context from this thread only if it is current here; a context current on another
  // thread is destroyed once that thread releases it.
  if (eglGetCurrentContext() == state_->context) eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (state_->context != EGL_NO_CONTEXT) eglDestroyContext(state_->display, state_->context);
  if (state_->owns_display) eglTerminate(state_->display);
}

void EglContext::MakeCurrent() const {
  if (!eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context)) {
    throw Error("EGL: cannot make the context current (" + EglErrorText(eglGetError()) + ")");
  }
}

const std::string& EglContext::platform() const { return state_->platform; }
const std::string& EglContext::renderer() const { return state_->renderer; }
const std::string& EglContext::version() const { return state_->version; }

}  // namespace handpose
