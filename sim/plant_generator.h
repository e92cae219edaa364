#pragma once
/// @file
/// Procedural plants of the project's own, seeded: stems and petioles as
/// tubes, leaves as curved quads cut out by the alpha of a leaf texture the
/// generator draws, fruits on peduncles. Two species:
/// - kCapsicum: a bushy pepper plant about 0.5 m tall, its stem forking
///   three to four times, a leaf (ovate, 7-12 cm) at each node of the
///   branches, pendant blocky fruits at the forks; one fruit is ripe (red,
///   material "frt_red", the OOI), the others unripe (green, "frt_green").
/// - kVine: a horizontal vine cane (about 1 m) on a wire, shoots with large
///   palmate leaves (12-18 cm) and grape clusters of berries on rachises
///   hanging below it; one cluster's stalk is covered by the paper's red
///   tube (8 mm across, 4 cm long, material "stalk_red", the OOI).
/// The plant is in its own frame: z up, the OOI's centre at the origin.
/// SavePlantObj() writes it as OBJ + MTL + PNG textures, for any mesh viewer
/// and for scene files (sim/mesh_file.h reads it back).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "sim/triangle_mesh.h"

namespace unveil {

enum class PlantSpecies { kCapsicum, kVine };

/// "capsicum" or "vine"; nothing for another word.
std::optional<PlantSpecies> ParsePlantSpecies(const std::string& name);
const char* PlantSpeciesName(PlantSpecies species);

struct PlantParams {
  PlantSpecies species{PlantSpecies::kCapsicum};
  std::uint64_t seed{1};
  /// Quads across a leaf (twice as many along it): the leaves' share of the
  /// triangles (4: about 20k triangles a capsicum plant; 12: about 120k).
  int leaf_grid{4};
  int tube_sides{8};  ///< around each stem, petiole and peduncle
  void Validate() const;
};

struct GeneratedPlant {
  TriangleMesh mesh;                                   ///< in the plant's frame
  Eigen::Vector3d ooi_center{Eigen::Vector3d::Zero()};  ///< the origin, by construction
  double ooi_radius{0.0};  ///< its farthest vertex from the origin (m)
  int leaves{0}, fruits{0};
};

/// The plant of `params` (the same params: the same plant, to the bit).
GeneratedPlant GeneratePlant(const PlantParams& params);

/// Writes DIR/STEM.obj, DIR/STEM.mtl and one PNG per texture
/// (DIR/STEM_<material>.png); throws InputError naming a file it cannot write.
void SavePlantObj(const TriangleMesh& mesh, const std::string& dir, const std::string& stem);

}  // namespace unveil
