#include "lib/calibration/hand_eye_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "lib/common/field_table.h"
#include "lib/common/yaml_fields.h"
#include "lib/common/yaml_reader.h"

namespace unveil {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string List(const Eigen::Vector3d& v, const char* format) {
  char text[128];
  std::snprintf(text, sizeof(text), format, v.x(), v.y(), v.z());
  return text;
}

// To the micrometre and the ten-thousandth of a degree: far below what a
// calibration resolves, and a line a person can read and edit.
std::string PoseMap(const Eigen::Isometry3d& X) {
  return "{position: " + List(X.translation(), "[%.6f, %.6f, %.6f]") +
         ", rpy: " + List(RpyDegreesFromRotation(X.rotation()), "[%.4f, %.4f, %.4f]") + "}";
}

// A name as a YAML scalar that reads back as itself, whatever it holds.
std::string Quoted(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

}  // namespace

HandEyePairsFile LoadHandEyePairs(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "hand-eye pairs file");
  const YamlReader reader{path};
  reader.OnlyKeys(root, {"intrinsics", "board", "poses"}, "pairs file");
  HandEyePairsFile file;
  const YAML::Node intrinsics = reader.Required(root, "intrinsics", "pairs file");
  reader.OnlyKeys(intrinsics, {"fx", "fy", "cx", "cy"}, "intrinsics");
  for (const char* key : {"fx", "fy", "cx", "cy"}) reader.Required(intrinsics, key, "intrinsics");
  file.intrinsics.fx = reader.Number(intrinsics["fx"], "intrinsics: fx");
  file.intrinsics.fy = reader.Number(intrinsics["fy"], "intrinsics: fy");
  file.intrinsics.cx = reader.Number(intrinsics["cx"], "intrinsics: cx");
  file.intrinsics.cy = reader.Number(intrinsics["cy"], "intrinsics: cy");
  try {
    file.intrinsics.Validate();
  } catch (const InputError& e) {
    RethrowWithContext(e, reader.At(intrinsics) + ": ");
  }
  const YAML::Node board = reader.Required(root, "board", "pairs file");
  reader.OnlyKeys(board, {"inner_corners", "square"}, "board");
  const YAML::Node corners = reader.Required(board, "inner_corners", "board");
  UNVEIL_THROW_UNLESS(corners.IsSequence() && corners.size() == 2,
                      reader.At(corners) << ": board: inner_corners: expected [per row, per column]");
  const auto corner_count = [&](int k) {
    const double n = reader.Number(corners[k], "board: inner_corners");
    UNVEIL_THROW_UNLESS(n == std::floor(n) && n >= 3 && n <= 100,
                        reader.At(corners[k]) << ": board: inner_corners must be integers in [3, 100], got "
                                              << corners[k].Scalar());
    return static_cast<int>(n);
  };
  file.board.cols = corner_count(0);
  file.board.rows = corner_count(1);
  file.board.square = reader.Number(reader.Required(board, "square", "board"), "board: square");
  try {
    file.board.Validate();
  } catch (const InputError& e) {
    RethrowWithContext(e, reader.At(board) + ": ");
  }
  const YAML::Node poses = reader.Required(root, "poses", "pairs file");
  UNVEIL_THROW_UNLESS(poses.IsSequence(), reader.At(poses) << ": poses: expected a list");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const Ur5eModel arm;  // the flange in the base: the mount and the base play no part
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const YAML::Node entry = poses[i];
    const std::string where = "poses[" + std::to_string(i) + "]";
    reader.OnlyKeys(entry, {"joints", "flange", "tcp_pose", "image"}, where);
    HandEyePose pose;
    pose.image = reader.Text(reader.Required(entry, "image", where), where + ": image");
    pose.image_path = (folder / pose.image).string();
    const int given = static_cast<int>(entry["joints"].IsDefined()) + static_cast<int>(entry["flange"].IsDefined()) +
                      static_cast<int>(entry["tcp_pose"].IsDefined());
    UNVEIL_THROW_UNLESS(given == 1, reader.At(entry) << ": " << where
                                                     << ": give one of joints, flange or tcp_pose, got " << given);
    if (entry["joints"].IsDefined()) {
      const Eigen::Matrix<double, 6, 1> degrees = reader.Vector<6>(entry["joints"], where + ": joints");
      pose.joints = degrees * kDeg;
      pose.X_BE = FlangePose(arm, *pose.joints);
    } else if (entry["flange"].IsDefined()) {
      pose.X_BE = reader.Pose(entry["flange"], where + ": flange");
    } else {
      // UR's [x, y, z, rx, ry, rz]: m, and a rotation vector in rad.
      const Eigen::Matrix<double, 6, 1> tcp = reader.Vector<6>(entry["tcp_pose"], where + ": tcp_pose");
      UNVEIL_THROW_UNLESS(tcp.head<3>().cwiseAbs().maxCoeff() <= 1000.0,
                          reader.At(entry["tcp_pose"])
                              << ": " << where << ": tcp_pose: the position must be within 1 km");
      const Eigen::Vector3d rotation = tcp.tail<3>();
      pose.X_BE.translation() = tcp.head<3>();
      if (rotation.norm() > 0.0) {
        pose.X_BE.linear() = Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix();
      }
    }
    file.poses.push_back(pose);
  }
  UNVEIL_THROW_UNLESS(file.poses.size() >= 3,
                      reader.At(poses) << ": poses: need at least 3 (about 15 is usual), got " << file.poses.size());
  return file;
}

HandEyeFileResult CalibrateFromPairs(const HandEyePairsFile& file, const std::string& path) {
  HandEyeFileResult out;
  std::vector<HandEyePair> pairs;
  for (std::size_t i = 0; i < file.poses.size(); ++i) {
    const HandEyePose& pose = file.poses[i];
    // (Checked before imread, which would print a warning of its own.)
    UNVEIL_THROW_UNLESS(std::filesystem::is_regular_file(pose.image_path),
                        pose.image_path << ": cannot read the image: no such file (poses[" << i << "] of " << path
                                        << ")");
    const cv::Mat image = cv::imread(pose.image_path, cv::IMREAD_COLOR);
    UNVEIL_THROW_UNLESS(!image.empty(), pose.image_path << ": cannot read the image (poses[" << i << "] of " << path
                                                        << ")");
    out.views.push_back(DetectChessboard(image, file.intrinsics, file.board));
    if (!out.views.back()) continue;
    out.used.push_back(i);
    pairs.push_back({pose.X_BE, out.views.back()->X_CT});
  }
  UNVEIL_THROW_UNLESS(pairs.size() >= 3, path << ": the board was found in " << pairs.size() << " of "
                                              << file.poses.size() << " images, at least 3 needed");
  out.result = CalibrateHandEye(pairs);
  return out;
}

void SaveHandEyePairs(const std::string& path, const HandEyePairsFile& pairs) {
  std::ostringstream out;
  out << "# hand-eye pairs (lib/calibration/hand_eye_file.h): unveil-handeye --pairs " << path << "\n";
  out << "intrinsics: {fx: " << YamlNumber(pairs.intrinsics.fx) << ", fy: " << YamlNumber(pairs.intrinsics.fy)
      << ", cx: " << YamlNumber(pairs.intrinsics.cx) << ", cy: " << YamlNumber(pairs.intrinsics.cy) << "}\n";
  out << "board: {inner_corners: [" << pairs.board.cols << ", " << pairs.board.rows
      << "], square: " << YamlNumber(pairs.board.square) << "}\n";
  out << "poses:\n";
  for (const HandEyePose& pose : pairs.poses) {
    if (pose.joints) {
      const Joints degrees = *pose.joints / kDeg;
      out << "  - {joints: [";
      for (int k = 0; k < 6; ++k) out << (k > 0 ? ", " : "") << YamlNumber(degrees[k]);
      out << "], image: " << Quoted(pose.image) << "}\n";
    } else {
      out << "  - {flange: " << PoseMap(pose.X_BE) << ", image: " << Quoted(pose.image) << "}\n";
    }
  }
  internal::WriteTextFile(path, out.str());  // (the tables' own writer: the same errors)
}

void SaveMountFile(const std::string& path, const Eigen::Isometry3d& X_EC, const HandEyeResiduals& residuals,
                   const std::string& pairs_path, int poses, int boards_found) {
  std::ostringstream out;
  out << "# the camera's mount on the flange (unveil-handeye): copy `camera` into a scene or experiment file\n";
  out << "camera:\n  mount: " << PoseMap(X_EC) << "   # m, degrees, in the flange frame\n";
  out << "calibration:\n";
  out << "  pairs: " << Quoted(pairs_path) << "\n";
  out << "  poses: " << poses << "\n";
  out << "  boards_found: " << boards_found << "\n";
  out << "  translation_rms_mm: " << FormatNumber(1e3 * residuals.translation_rms, 4) << "\n";
  out << "  translation_max_mm: " << FormatNumber(1e3 * residuals.translation_max, 4) << "\n";
  out << "  rotation_rms_deg: " << FormatNumber(residuals.rotation_rms / kDeg, 4) << "\n";
  out << "  rotation_max_deg: " << FormatNumber(residuals.rotation_max / kDeg, 4) << "\n";
  internal::WriteTextFile(path, out.str());  // (the tables' own writer: the same errors)
}

}  // namespace unveil
