// ROI files (unveil-servo --roi: a scene or an experiment file's roi map).
#include "lib/loop/roi_file.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("roi.yaml", data, size), [](const std::string& path) {
    const RoiDescription roi = LoadRoiFile(path);
    if (!roi.center_W.allFinite() || !(roi.radius > 0) || !std::isfinite(roi.radius)) std::abort();
  });
  return 0;
}
