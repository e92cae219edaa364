#pragma once
/// @file
/// A mesh material's image (a diffuse or an opacity texture) as RGBA bytes,
/// read with stb_image (PNG, JPEG, TGA, BMP), and its lookup at a texture
/// coordinate.
///
/// Texture coordinates follow assimp's (and OpenGL's) convention: (0, 0) is
/// the image's bottom-left corner, (1, 1) its top-right; outside [0, 1] the
/// image repeats. A lookup takes the nearest texel (no filtering), so that
/// an alpha cut is exactly where the texels say.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace unveil {

struct Texture {
  std::string path;
  int width{0}, height{0};
  std::vector<std::uint8_t> rgba;  ///< row 0 at the top, 4 bytes per texel
  bool has_alpha{false};           ///< some texel's alpha is below 255

  /// The texel nearest to texture coordinate uv.
  const std::uint8_t* At(const Eigen::Vector2f& uv) const {
    const auto wrap = [](float x, int n) {
      const float f = x - std::floor(x);  // [0, 1)
      const int i = static_cast<int>(f * static_cast<float>(n));
      return i < 0 ? 0 : (i >= n ? n - 1 : i);
    };
    const int col = wrap(uv.x(), width), row = height - 1 - wrap(uv.y(), height);
    return &rgba[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)) * 4];
  }
};

/// Reads an image file; throws InputError "PATH: cannot read the texture: WHY"
/// (a missing file, an unknown or corrupt format).
Texture LoadTexture(const std::string& path);

/// Writes `texture` as an image file of the format its extension names
/// (.png, .tga, or .jpg at quality 95, without the alpha); throws
/// InputError naming the path.
void SaveTexture(const Texture& texture, const std::string& path);

}  // namespace unveil
