// Intrinsics YAML files (a recorded frame's, or a folder's).
#include "lib/perception/intrinsics.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("intrinsics.yaml", data, size),
                  [](const std::string& path) { LoadIntrinsics(path).Validate(); });
  return 0;
}
