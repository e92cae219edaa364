// Writes the fuzz targets' seed inputs (test/fuzz/corpus/TARGET/seed_*):
// small valid files of every kind the parsers read, made by unveil's own
// writers, so that the fuzzers start from inputs that parse. Usage:
//   write_seeds CORPUS_DIR DATA_DIR   (DATA_DIR: the repository's data/)
// The rest of each corpus is what the fuzzers kept (scripts/fuzz.sh --keep).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "lib/calibration/hand_eye_file.h"
#include "lib/common/yaml_reader.h"
#include "lib/controller/task_params_file.h"
#include "lib/lcm/channels.h"
#include "lib/lcm/log_event.h"
#include "lib/lcm/translators.h"
#include "lib/lcm/twist_translator.h"
#include "lib/perception/pcd_file.h"
#include "lib/perception/segmentation.h"
#include "lib/perception/rgbd_frame_file.h"
#include "lib/perception/rgbd_frame_stream.h"
#include "lib/ur/bridge_records.h"
#include "test/fuzz/fuzz_input.h"

namespace fs = std::filesystem;
using namespace unveil;

namespace {

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void Write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}
void Copy(const fs::path& from, const fs::path& to) { Write(to, Read(from)); }
template <typename Message>
std::string Bytes(const Message& m) {
  const std::vector<char> b = Encode(m);
  return std::string(b.begin(), b.end());
}

LabelledCloud SmallCloud() {
  LabelledCloud cloud;
  for (int i = 0; i < 4; ++i) {
    pcl::PointXYZRGBL p;
    p.x = 0.01f * static_cast<float>(i);
    p.y = -0.02f;
    p.z = 0.5f + 0.1f * static_cast<float>(i);
    p.r = i == 0 ? 230 : 20;
    p.g = p.b = 20;
    p.label = i == 0 ? kLabelOoi : kLabelOther;
    cloud.push_back(p);
  }
  return cloud;
}

StampedCloud SmallStampedCloud() {
  StampedCloud c;
  c.utime = 2000;
  c.frame = 3;
  c.width = 256;
  c.height = 144;
  c.intrinsics = CameraIntrinsics{182.0, 182.0, 128.0, 72.0, 0.001};
  c.points.ooi_C = Eigen::Matrix3Xd::Constant(3, 2, 0.5);
  c.points.obstacle_C = Eigen::Matrix3Xd::Constant(3, 3, 0.25);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR DATA_DIR\n", argv[0]);
    return 2;
  }
  const fs::path corpus(argv[1]), data(argv[2]), tmp = fs::temp_directory_path() / "unveil_write_seeds";
  fs::create_directories(tmp);

  // PCD, the three encodings.
  const LabelledCloud cloud = SmallCloud();
  SaveLabelledPcd((tmp / "a.pcd").string(), cloud, PcdFormat::kAscii);
  SaveLabelledPcd((tmp / "b.pcd").string(), cloud, PcdFormat::kBinary);
  pcl::PCDWriter().writeBinaryCompressed((tmp / "c.pcd").string(), cloud);
  Copy(tmp / "a.pcd", corpus / "pcd_file" / "seed_ascii.pcd");
  Copy(tmp / "b.pcd", corpus / "pcd_file" / "seed_binary.pcd");
  Copy(tmp / "c.pcd", corpus / "pcd_file" / "seed_binary_compressed.pcd");

  // An RGB-D frame of 8x6 pixels: colour, depth, intrinsics, in one input.
  RgbdFrame frame;
  frame.bgr = cv::Mat(6, 8, CV_8UC3, cv::Scalar(20, 20, 230));
  frame.depth = cv::Mat(6, 8, CV_16UC1, cv::Scalar(500));
  frame.depth.at<std::uint16_t>(2, 3) = 900;
  frame.intrinsics = CameraIntrinsics{6.0, 6.0, 4.0, 3.0, 0.001};
  const RgbdFramePaths paths{(tmp / "c.png").string(), (tmp / "d.png").string(), (tmp / "i.yaml").string()};
  SaveRgbdFrame(paths, frame);
  SaveIntrinsics(paths.intrinsics, frame.intrinsics);
  Write(corpus / "rgbd_frame" / "seed_frame",
        Read(paths.color) + fuzz::kSeparator + Read(paths.depth) + fuzz::kSeparator + Read(paths.intrinsics));
  Copy(paths.intrinsics, corpus / "intrinsics_yaml" / "seed_intrinsics.yaml");
  // The same frame twice on the camera pipe (lib/perception/rgbd_frame_stream.h).
  const StampedRgbdFrame stamped{frame, 1700000000000000, 1};
  Write(corpus / "rgbd_frame_stream" / "seed_two_frames", EncodeRgbdFrame(stamped) + EncodeRgbdFrame(stamped));
  Copy(data / "samples" / "frames" / "vine_000_intrinsics.yaml", corpus / "intrinsics_yaml" / "seed_vine.yaml");
  // Three arm states on unveil-ur's pipe, the last one protective-stopped.
  {
    UrState state;
    state.utime = 1700000000000000;
    state.q << -1.8, -1.66, 1.68, -0.44, -2.71, 2.75;
    state.qdot << 0.01, -0.02, 0.0, 0.05, 0.0, 0.1;
    std::string pipe = EncodeUrState(state);
    state.utime += 2000;
    pipe += EncodeUrState(state);
    state.utime += 2000;
    state.safety_mode = kUrSafetyProtectiveStop;
    pipe += EncodeUrState(state);
    Write(corpus / "ur_states" / "seed_three_states", pipe);
  }

  // Parameter files: the shipped ones and the writers' own.
  for (const char* name : {"paper_experiment.yaml", "paper_simulation.yaml"}) {
    Copy(data / "params" / name, corpus / "task_params_yaml" / (std::string("seed_") + name));
  }
  SaveTaskParams((tmp / "p.yaml").string(), UnveilTaskParams::PaperExperiment());
  Copy(tmp / "p.yaml", corpus / "task_params_yaml" / "seed_written.yaml");
  for (const char* name : {"red_segmentation.yaml", "red_segmentation_sim.yaml"}) {
    Copy(data / "params" / name, corpus / "segmentation_yaml" / (std::string("seed_") + name));
  }
  Copy(data / "scenes" / "vine.yaml", corpus / "scene_yaml" / "seed_vine.yaml");
  Copy(data / "scenes" / "vine.yaml", corpus / "roi_yaml" / "seed_vine.yaml");
  Copy(data / "params" / "paper_experiment.yaml", corpus / "roi_yaml" / "seed_experiment.yaml");

  // A hand-eye pairs file: joints, a flange pose, the board.
  {
    HandEyePairsFile pairs;
    pairs.board = {9, 6, 0.02};
    for (int i = 0; i < 3; ++i) {
      HandEyePose pose;
      pose.image = "view_" + std::to_string(i) + ".png";
      if (i == 2) {
        pose.X_BE.translation() = Eigen::Vector3d(0.3, 0.2, 0.4);
        pose.X_BE.linear() = RotationFromRpyDegrees({178, 12.5, -31});
      } else {
        pose.joints = Joints(-3.2 + 0.1 * i, -1.9, 2.4, -2.3, -1.0, -0.9);
      }
      pairs.poses.push_back(pose);
    }
    SaveHandEyePairs((tmp / "pairs.yaml").string(), pairs);
    Copy(tmp / "pairs.yaml", corpus / "handeye_pairs" / "seed_pairs.yaml");
  }

  // Mesh files (fuzz_mesh_file.cc): the format byte, the mesh, its
  // material library and a 4x4 leaf texture whose left half is transparent.
  cv::Mat leaf(4, 4, CV_8UC4, cv::Scalar(40, 160, 30, 255));
  leaf.colRange(0, 2).setTo(cv::Scalar(40, 160, 30, 0));
  std::vector<std::uint8_t> png;
  cv::imencode(".png", leaf, png);
  const std::string texture(png.begin(), png.end()), sep = fuzz::kSeparator;
  const std::string quad_v = "v -0.1 1 -0.1\nv 0.1 1 -0.1\nv 0.1 1 0.1\nv -0.1 1 0.1\n";
  Write(corpus / "mesh_file" / "seed_obj",
        "\x01mtllib plant.mtl\n" + quad_v + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl leaf\nf 1/1 2/2 3/3 4/4\n" + sep +
            "newmtl leaf\nKd 1 1 1\nmap_Kd leaf.png\nmap_d leaf.png\n" + sep + texture);
  Write(corpus / "mesh_file" / "seed_dae",
        std::string(1, '\0') + R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="inch" meter="0.0254"/><up_axis>Z_UP</up_axis></asset>
  <library_images><image id="leaf_png"><init_from>leaf.png</init_from></image></library_images>
  <library_effects><effect id="leaf_fx"><profile_COMMON>
    <newparam sid="s"><surface type="2D"><init_from>leaf_png</init_from></surface></newparam>
    <newparam sid="t"><sampler2D><source>s</source></sampler2D></newparam>
    <technique sid="common"><lambert>
      <diffuse><texture texture="t" texcoord="UVMap"/></diffuse>
      <transparent opaque="RGB_ZERO"><texture texture="t" texcoord="UVMap"/></transparent>
    </lambert></technique>
  </profile_COMMON></effect></library_effects>
  <library_materials><material id="leaf_mat" name="leaf"><instance_effect url="#leaf_fx"/></material></library_materials>
  <library_geometries><geometry id="quad"><mesh>
    <source id="pos"><float_array id="pa" count="12">-4 40 -4 4 40 -4 4 40 4 -4 40 4</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <source id="uv"><float_array id="ua" count="8">0 0 1 0 1 1 0 1</float_array>
      <technique_common><accessor source="#ua" count="4" stride="2">
        <param name="S" type="float"/><param name="T" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles material="m" count="2">
      <input semantic="VERTEX" source="#v" offset="0"/><input semantic="TEXCOORD" source="#uv" offset="0" set="0"/>
      <p>0 1 2 0 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="plant">
    <matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
    <instance_geometry url="#quad"><bind_material><technique_common>
      <instance_material symbol="m" target="#leaf_mat">
        <bind_vertex_input semantic="UVMap" input_semantic="TEXCOORD" input_set="0"/></instance_material>
    </technique_common></bind_material></instance_geometry>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)" + sep + sep + texture);
  Write(corpus / "mesh_file" / "seed_ply",
        "\x02ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property float s\nproperty float t\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "-0.1 1 -0.1 0 0\n0.1 1 -0.1 1 0\n0.1 1 0.1 1 1\n-0.1 1 0.1 0 1\n4 0 1 2 3\n" + sep + sep);
  Write(corpus / "mesh_file" / "seed_stl",
        "\x03solid fruit\nfacet normal 0 -1 0\nouter loop\nvertex 0 1 0\nvertex 0.1 1 0\nvertex 0.1 1 0.1\n"
        "endloop\nendfacet\nendsolid fruit\n" + sep + sep);

  // One message of each type, behind its selector byte (fuzz_lcm_messages.cc).
  RobotState state;
  state.utime = 3000;
  state.q << 0.25, -1.0, 1.2, -1.5, -1.57, 0.0;
  Twist V;
  V << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  ServoStatus status;
  status.utime = 4000;
  ServoParams params;
  params.utime = 5000;
  params.parameters_json = TaskParamsJson(UnveilTaskParams::PaperExperiment()).dump();
  const std::string messages[5] = {Bytes(ToCloudMessage(SmallStampedCloud())), Bytes(ToRobotStateMessage(state)),
                                   Bytes(ToTwistMessage(V, 1000)), Bytes(ToStatusMessage(status)),
                                   Bytes(ToParamsMessage(params))};
  const char* names[5] = {"cloud", "robot_state", "twist", "status", "params"};
  for (int k = 0; k < 5; ++k) {
    Write(corpus / "lcm_messages" / (std::string("seed_") + names[k]), std::string(1, static_cast<char>(k)) + messages[k]);
  }

  // An LCM log of a short run: a cloud, then robot states and the twists.
  {
    lcm::LogFile log((tmp / "run.lcm").string(), "w");
    WriteLogEvent(&log, kCloudChannel, messages[0].data(), static_cast<int>(messages[0].size()), 2000);
    for (int i = 0; i < 3; ++i) {
      state.utime = 3000 + 2000 * i;
      const std::string s = Bytes(ToRobotStateMessage(state));
      WriteLogEvent(&log, kRobotStateChannel, s.data(), static_cast<int>(s.size()), state.utime);
      const std::string t = Bytes(ToTwistMessage(V, state.utime));
      WriteLogEvent(&log, kTwistChannel, t.data(), static_cast<int>(t.size()), state.utime + 100);
    }
  }
  Copy(tmp / "run.lcm", corpus / "lcm_log" / "seed_run.lcm");
  fs::remove_all(tmp);
  std::printf("seeds written to %s\n", corpus.string().c_str());
  return 0;
}
