#pragma once
/// @file
/// One persistent helper thread for work split in two halves: RunPair(body)
/// runs body(0) on the calling thread and body(1) on the helper and returns
/// when both have. The thread starts on the first call and waits, idle, for
/// the next; nothing is allocated per call (unlike starting threads per
/// call, as ParallelFor does). The first exception of either half is
/// rethrown once both have returned. If the thread cannot be started, both
/// halves run on the caller. One caller at a time.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>

namespace unveil {

class HelperThread {
 public:
  HelperThread() = default;
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;
  ~HelperThread() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }

  template <typename Body>
  void RunPair(const Body& body) {
    Dispatch([](const void* context, int half) { (*static_cast<const Body*>(context))(half); }, &body);
  }

 private:
  using Function = void (*)(const void*, int);

  void Dispatch(Function function, const void* context) {
    if (!thread_.joinable() && !failed_to_start_) {
      try {
        thread_ = std::thread([this]() { Serve(); });
      } catch (...) {
        failed_to_start_ = true;
      }
    }
    if (!thread_.joinable()) {  // no helper: both halves here
      function(context, 0);
      function(context, 1);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      function_ = function;
      context_ = context;
      ++posted_;
    }
    wake_.notify_one();
    std::exception_ptr mine;
    try {
      function(context, 0);
    } catch (...) {
      mine = std::current_exception();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this]() { return finished_ == posted_; });
    std::exception_ptr theirs = helper_failure_;
    helper_failure_ = nullptr;
    lock.unlock();
    if (mine) std::rethrow_exception(mine);
    if (theirs) std::rethrow_exception(theirs);
  }

  void Serve() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this]() { return stop_ || posted_ != finished_; });
      if (stop_) return;
      const Function function = function_;
      const void* context = context_;
      lock.unlock();
      std::exception_ptr failure;
      try {
        function(context, 1);
      } catch (...) {
        failure = std::current_exception();
      }
      lock.lock();
      helper_failure_ = failure;
      finished_ = posted_;
      done_.notify_one();
    }
  }

  std::thread thread_;
  bool failed_to_start_{false};
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  Function function_{nullptr};
  const void* context_{nullptr};
  std::uint64_t posted_{0}, finished_{0};
  bool stop_{false};
  std::exception_ptr helper_failure_;
};

}  // namespace unveil
