// PCD files (ASCII, binary, binary_compressed), as unveil-replay reads them.
#include <cmath>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "lib/perception/pcd_file.h"
#include "test/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace unveil;
  fuzz::ParseFile(fuzz::WriteInput("cloud.pcd", data, size), [](const std::string& path) {
    const LabelledCloudPtr cloud = LoadLabelledPcd(path);
    // What was accepted is a cloud of finite points, as documented.
    for (const auto& p : cloud->points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    }
  });
  return 0;
}
