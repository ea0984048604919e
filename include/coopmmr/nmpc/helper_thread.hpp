#pragma once
// One persistent helper thread that runs a task while the caller runs
// another, then waits for it. The NMPC's evaluations split in two halves
// many times per solve; a std::thread per call cost a kernel thread start
// (and its stack) each time.

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace coopmmr::nmpc {

class HelperThread {
 public:
  HelperThread() : thread_([this] { Loop(); }) {}
  ~HelperThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;

  /// Runs `theirs` on the helper and `mine` here; returns when both are done.
  void RunBoth(const std::function<void()>& theirs, const std::function<void()>& mine) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = &theirs;
    }
    wake_.notify_one();
    mine();
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return task_ == nullptr; });
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || task_ != nullptr; });
      if (stop_) return;
      const std::function<void()>* task = task_;
      lock.unlock();
      (*task)();
      lock.lock();
      task_ = nullptr;
      done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void()>* task_ = nullptr;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace coopmmr::nmpc
