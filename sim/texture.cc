#include "sim/texture.h"

#include <cmath>
#include <vector>

#include <stb_image.h>
#include <stb_image_write.h>

#include "lib/common/check.h"

namespace unveil {

Texture LoadTexture(const std::string& path) {
  int width = 0, height = 0, channels = 0;
  std::uint8_t* pixels = stbi_load(path.c_str(), &width, &height, &channels, 4);
  UNVEIL_THROW_UNLESS(pixels != nullptr, path << ": cannot read the texture: " << stbi_failure_reason());
  Texture texture;
  texture.path = path;
  texture.width = width;
  texture.height = height;
  texture.rgba.assign(pixels, pixels + static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  stbi_image_free(pixels);
  for (std::size_t i = 3; i < texture.rgba.size() && !texture.has_alpha; i += 4) {
    texture.has_alpha = texture.rgba[i] < 255;
  }
  return texture;
}

void SaveTexture(const Texture& texture, const std::string& path) {
  UNVEIL_THROW_UNLESS(texture.width > 0 && texture.height > 0 &&
                          texture.rgba.size() == static_cast<std::size_t>(texture.width) *
                                                     static_cast<std::size_t>(texture.height) * 4,
                      path << ": texture of " << texture.width << "x" << texture.height << " has "
                           << texture.rgba.size() << " bytes");
  const std::string extension = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  int written = 0;
  if (extension == ".png") {
    written = stbi_write_png(path.c_str(), texture.width, texture.height, 4, texture.rgba.data(), texture.width * 4);
  } else if (extension == ".tga") {
    written = stbi_write_tga(path.c_str(), texture.width, texture.height, 4, texture.rgba.data());
  } else if (extension == ".jpg") {
    std::vector<std::uint8_t> rgb;
    for (std::size_t i = 0; i < texture.rgba.size(); i += 4) rgb.insert(rgb.end(), &texture.rgba[i], &texture.rgba[i] + 3);
    written = stbi_write_jpg(path.c_str(), texture.width, texture.height, 3, rgb.data(), 95);
  } else {
    UNVEIL_THROW_UNLESS(false, path << ": cannot write a texture as '" << extension << "' (.png, .tga or .jpg)");
  }
  UNVEIL_THROW_UNLESS(written != 0, path << ": cannot write the image file");
}

}  // namespace unveil
