#pragma once
/// @file
/// A mesh file as assimp reads it (triangulated, its node transforms and
/// units applied, points and lines dropped), in plain arrays, read in a
/// child process: assimp 5.2 crashes on some malformed files (fuzzing found
/// an OBJ whose trailing bytes make it dereference a bad pointer), and such
/// a file must be refused with one line, not take the program down. The
/// child sends what it read through a pipe; a crash, a hang (no answer in
/// 10 s and 2 s a megabyte of the file), a PLY header without its end (on
/// which assimp loops for ever) or a read error is an InputError.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace unveil {

struct ImportedMaterial {
  std::string name;
  std::optional<Eigen::Vector3f> diffuse_rgb;
  std::string diffuse_texture, opacity_texture;  ///< as the file names them ("" for none)
};

struct ImportedPart {
  std::string name;
  std::uint32_t material{0};
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uv;  ///< per position, or empty
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

struct ImportedScene {
  std::vector<ImportedMaterial> materials;
  std::vector<ImportedPart> parts;
};

/// Throws InputError "WHO: cannot read the mesh file: WHY".
ImportedScene ImportWithAssimp(const std::string& path, const std::string& who);

}  // namespace unveil
