#include "handpose/render/render_thread.h"

#include "handpose/core/error.h"

namespace handpose {

RenderThread::RenderThread(const EglContext& display_owner) {
  thread_ = std::thread([this, &display_owner] { Loop(display_owner); });
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return started_; });
  if (failure_) {
    const std::exception_ptr failure = failure_;
    lock.unlock();
    thread_.join();
    std::rethrow_exception(failure);
  }
}

RenderThread::~RenderThread() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return job_ == nullptr; });
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RenderThread::Loop(const EglContext& display_owner) {
  std::unique_ptr<EglContext> context;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      context = display_owner.NewSibling();
    } catch (...) {
      failure_ = std::current_exception();
    }
    started_ = true;
  }
  changed_.notify_all();
  if (context == nullptr) return;
  for (;;) {
    const std::function<void(const EglContext&)>* job = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return job_ != nullptr || stopping_; });
      if (job_ == nullptr) break;  // stopping, nothing left to run
      job = job_;
    }
    std::exception_ptr failure;
    try {
      (*job)(*context);
    } catch (...) {
      failure = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      failure_ = failure;
      job_ = nullptr;
    }
    changed_.notify_all();
  }
}

void RenderThread::Post(const std::function<void(const EglContext&)>& job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (posted_) throw Error("RenderThread: a job was posted before the last one was waited for");
    posted_ = true;
    job_ = &job;
    failure_ = nullptr;
  }
  changed_.notify_all();
}

void RenderThread::Wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return job_ == nullptr; });
  posted_ = false;
  if (failure_) {
    const std::exception_ptr failure = failure_;
    failure_ = nullptr;
    std::rethrow_exception(failure);
  }
}

void RenderThread::Run(const std::function<void(const EglContext&)>& job) {
  Post(job);
  Wait();
}

}  // namespace handpose
