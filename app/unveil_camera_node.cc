/// unveil-camera-node: the C++ half of unveil-camera. The camera script
/// (scripts/unveil_camera.py, on pyrealsense2) starts it and writes the
/// camera's frames to its standard input (lib/perception/rgbd_frame_stream.h):
///
///   unveil-camera-node [--lcm-url URL] [--log FILE] [--segmentation FILE] [--stride N] ...
///                      [--camera-pose X Y Z ROLL PITCH YAW] [--pose-wait S]
///
/// Each frame goes through perception and out on UNVEIL_CLOUD, with the
/// camera's pose at its exposure from UNVEIL_ROBOT_STATE (or --camera-pose,
/// a camera that does not move). One line per second and a summary on
/// stderr; it ends when its standard input does.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/cli.h"
#include "app/lcm_process.h"
#include "app/perception_flags.h"
#include "lib/camera/camera_node.h"
#include "lib/common/yaml_reader.h"

namespace {

struct Flags {
  std::string lcm_url{unveil::kDefaultLcmUrl};
  std::optional<std::string> log;
  std::optional<std::vector<double>> camera_pose;
  unveil::PerceptionFlags perception;
  unveil::CameraNodeConfig node;
};

int Run(Flags flags) {
  unveil::ApplyPerceptionFlags(flags.perception, &flags.node.segmentation, &flags.node.cloud);
  if (flags.camera_pose) flags.node.fixed_X_WC = unveil::PoseFromXyzRpyDegrees(*flags.camera_pose, "--camera-pose");
  auto bus = unveil::OpenBus(flags.lcm_url);
  unveil::CameraNode node(bus.get(), flags.node);
  std::optional<std::ofstream> log_file;
  std::optional<unveil::CsvTableWriter<unveil::CameraFrameRecord>> log;
  if (flags.log) {
    log_file.emplace(unveil::OpenOutputFile(*flags.log));
    log.emplace(&*log_file, unveil::CameraFrameFields(), *flags.log);
  }
  unveil::InstallStopHandlers();
  std::fprintf(stderr, "unveil-camera-node: ready: frames from standard input, clouds on %s\n", flags.lcm_url.c_str());
  unveil::RgbdFrameStreamReader frames = unveil::RgbdFrameStreamReader::FromDescriptor(0, "camera pipe");
  const long long n = unveil::RunCameraNode(&frames, &node, log ? &*log : nullptr, [&]() {
    const auto& c = node.counters();
    std::fprintf(stderr, "unveil-camera-node: frames %lld  published %lld  dropped %lld  lost %lld  states %lld\n",
                 c.frames, c.published, c.dropped, c.lost, c.states);
  });
  const auto& c = node.counters();
  std::fprintf(stderr,
               "unveil-camera-node: %lld frames read, %lld clouds published, %lld dropped for want of a pose, %lld "
               "lost before the node (gaps in the camera's counter); %lld robot states (%lld refused)\n",
               n, c.published, c.dropped, c.lost, c.states, c.bad_states);
  if (!node.last_error().empty()) std::fprintf(stderr, "unveil-camera-node: last refused: %s\n", node.last_error().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  const unveil::CameraNodeConfig defaults;
  CLI::App app{"unveil-camera-node: camera frames from standard input through perception onto UNVEIL_CLOUD"};
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default on this host, 4 MB receive buffer)");
  app.add_option("--log", flags.log, "write each frame's times, points and fate here (CSV)");
  unveil::AddPerceptionFlags(app, &flags.perception, defaults.cloud, ", the paper's");
  app.add_option("--camera-pose", flags.camera_pose,
                 "a camera that does not move: its pose in the world, x y z (m) roll pitch yaw (degrees); "
                 "default: from UNVEIL_ROBOT_STATE at each exposure")
      ->expected(6);
  app.add_option("--pose-wait", flags.node.pose_wait,
                 "how long a frame waits for the robot state after its exposure (s, default " +
                     unveil::FormatNumber(defaults.pose_wait, 0) + ")");
  return unveil::RunCli("unveil-camera-node", app, argc, argv, [&flags]() { return Run(flags); });
}
