#include "lib/common/helper_thread.h"

#include <atomic>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace unveil {
namespace {

// Each call runs half 0 on the caller and half 1 on the one helper thread
// (the same thread every call), and returns once both are done.
TEST(HelperThread, RunsBothHalvesOnTwoThreadsEveryCall) {
  HelperThread helper;
  std::thread::id first_helper;
  for (int call = 0; call < 200; ++call) {
    int done[2] = {0, 0};
    std::thread::id ids[2];
    helper.RunPair([&](int half) {
      ids[half] = std::this_thread::get_id();
      done[half] = call + 1;
    });
    EXPECT_EQ(done[0], call + 1);
    EXPECT_EQ(done[1], call + 1);
    EXPECT_EQ(ids[0], std::this_thread::get_id());
    EXPECT_NE(ids[1], std::this_thread::get_id());
    if (call == 0) first_helper = ids[1];
    EXPECT_EQ(ids[1], first_helper);
  }
}

// An exception of either half is rethrown once both have returned, and the
// helper serves the next call.
TEST(HelperThread, RethrowsEitherHalfsException) {
  HelperThread helper;
  for (const int failing : {0, 1}) {
    std::atomic<int> finished{0};
    try {
      helper.RunPair([&](int half) {
        if (half == failing) throw std::runtime_error("half " + std::to_string(half));
        ++finished;
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "half " + std::to_string(failing));
    }
    EXPECT_EQ(finished.load(), 1);  // the other half ran to its end
  }
  int sum = 0;
  helper.RunPair([&](int half) {
    if (half == 1) sum += 2;
  });
  EXPECT_EQ(sum, 2);
}

}  // namespace
}  // namespace unveil
