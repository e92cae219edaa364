#pragma once
/// @file
/// Runs body(i) for i in [0, count) on `threads` threads (the caller's
/// among them), each index once, in no particular order. The first
/// exception (of body or on_done) stops the others taking new indices and
/// is rethrown once all have returned. `on_done(done, count)` is called after each index,
/// serialised.

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace unveil {

inline void ParallelFor(int count, int threads, const std::function<void(int)>& body,
                        const std::function<void(int, int)>& on_done = {}) {
  std::atomic<int> next{0};
  std::mutex mutex;
  int done = 0;
  std::exception_ptr failure;
  auto worker = [&]() {
    for (int i = next++; i < count; i = next++) {
      try {
        body(i);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (on_done) on_done(done, count);
      } catch (...) {  // body's or on_done's: never out of a std::thread
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  } catch (...) {  // could not start a thread: run on the ones we have
  }
  worker();
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace unveil
