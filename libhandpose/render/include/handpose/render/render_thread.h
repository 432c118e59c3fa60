// A thread with a GL context of its own, for rendering beside the caller's thread. A GL context is
// current on one thread at a time, and on a software rasteriser (llvmpipe, which is given no
// rasteriser threads of its own: egl_context.h) each context does all its work on the thread that
// draws: one thread drawing keeps one core busy whatever the machine has. Fitting splits each batch
// of poses between the caller's context and one RenderThread a further core, each drawing its share
// with renderers of its own.
//
// The thread makes a sibling of a given context (EglContext::NewSibling) and runs one job at a time
// with it current: Post hands a job over and returns, Wait blocks until it has run and rethrows
// what it threw. GL objects made in a job belong to the thread's context: make and destroy them in
// jobs. The context given must outlive the RenderThread.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "handpose/render/egl_context.h"

namespace handpose {

class RenderThread {
 public:
  // Starts the thread and makes its context; throws what making the context threw.
  explicit RenderThread(const EglContext& display_owner);
  // Waits for a posted job, then ends the thread and destroys its context.
  ~RenderThread();
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  // Runs job on the thread with its context current; returns at once. The job (not copied: a
  // per-batch Post allocates nothing) must stay alive until Wait returns. One job at a time: Wait
  // for the last one first.
  void Post(const std::function<void(const EglContext&)>& job);
  // Blocks until the posted job has run; rethrows the exception it threw, if any.
  void Wait();
  // Post, then Wait.
  void Run(const std::function<void(const EglContext&)>& job);

 private:
  void Loop(const EglContext& display_owner);

  std::mutex mutex_;
  std::condition_variable changed_;
  const std::function<void(const EglContext&)>* job_ = nullptr;  // posted, not yet finished
  bool posted_ = false;                                            // posted, not yet waited for
  bool stopping_ = false;
  bool started_ = false;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace handpose
