#include "lib/perception/replay_inputs.h"

#include <algorithm>
#include <filesystem>

#include "lib/common/check.h"

namespace unveil {
namespace fs = std::filesystem;

std::vector<ReplayInput> ListReplayInputs(const std::string& path) {
  UNVEIL_THROW_UNLESS(fs::exists(path), path << ": no such file or folder");
  auto stem_of = [](const fs::path& p) { return p.stem().string(); };
  std::vector<ReplayInput> inputs;
  if (fs::is_regular_file(path)) {
    UNVEIL_THROW_UNLESS(fs::path(path).extension() == ".pcd",
                        path << ": expected a .pcd file or a folder of frames");
    ReplayInput input;
    input.name = stem_of(path);
    input.is_pcd = true;
    input.pcd = path;
    inputs.push_back(input);
    return inputs;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(path)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  const std::string color_suffix = "_color.png";
  int pcd_count = 0, frame_count = 0;
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    if (file.extension() == ".pcd") {
      ReplayInput input;
      input.name = stem_of(file);
      input.is_pcd = true;
      input.pcd = file.string();
      inputs.push_back(input);
      ++pcd_count;
    } else if (name.size() > color_suffix.size() &&
               name.compare(name.size() - color_suffix.size(), color_suffix.size(), color_suffix) == 0) {
      const std::string stem = name.substr(0, name.size() - color_suffix.size());
      const fs::path folder = file.parent_path();
      ReplayInput input;
      input.name = stem;
      input.rgbd.color = file.string();
      input.rgbd.depth = (folder / (stem + "_depth.png")).string();
      const fs::path own = folder / (stem + "_intrinsics.yaml");
      input.rgbd.intrinsics = fs::exists(own) ? own.string() : (folder / "intrinsics.yaml").string();
      inputs.push_back(input);
      ++frame_count;
    }
  }
  UNVEIL_THROW_UNLESS(!inputs.empty(),
                      path << ": no .pcd files and no RGB-D frames (*_color.png) in this folder");
  UNVEIL_THROW_UNLESS(pcd_count == 0 || frame_count == 0,
                      path << ": holds both .pcd files and RGB-D frames; give a folder of one kind");
  return inputs;
}

}  // namespace unveil
