#include "sim/mesh_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>


#include "lib/common/check.h"
#include "sim/assimp_import.h"

namespace unveil {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return Lower(path.substr(dot + 1));
}

std::string Directory(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// The value of attribute `name` in the tag text `tag` ("<effect id="x" ...>"), or "".
std::string Attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size(), end = tag.find('"', begin);
  return end == std::string::npos ? "" : tag.substr(begin, end - begin);
}

// The opening tags `<element ...>` of a text, with the text up to the
// element's end (or the next such element), in order.
std::vector<std::pair<std::string, std::string>> Elements(const std::string& text, const std::string& element) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string open = "<" + element, close = "</" + element + ">";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const char next = at + open.size() < text.size() ? text[at + open.size()] : '\0';
    if (!std::isspace(static_cast<unsigned char>(next)) && next != '>' && next != '/') continue;
    const std::size_t tag_end = text.find('>', at);
    if (tag_end == std::string::npos) break;
    const std::size_t body_end = std::min(text.find(close, tag_end), text.find(open, tag_end));
    out.emplace_back(text.substr(at, tag_end - at + 1),
                     text.substr(tag_end + 1, (body_end == std::string::npos ? text.size() : body_end) - tag_end - 1));
  }
  return out;
}

// COLLADA's <transparent opaque="..."> mode of each material (by id and by
// name), which assimp does not pass on for a texture: A_ONE (the default),
// A_ZERO, RGB_ONE or RGB_ZERO.
std::map<std::string, std::string> ColladaOpaqueModes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::map<std::string, std::string> effect_mode;
  for (const auto& [tag, body] : Elements(text, "effect")) {
    std::string mode = "A_ONE";
    for (const auto& transparent : Elements(body, "transparent")) {
      const std::string given = Attribute(transparent.first, "opaque");
      if (!given.empty()) mode = given;
    }
    effect_mode[Attribute(tag, "id")] = mode;
  }
  std::map<std::string, std::string> modes;
  for (const auto& [tag, body] : Elements(text, "material")) {
    const auto instance = Elements(body, "instance_effect");
    if (instance.empty()) continue;
    std::string url = Attribute(instance.front().first, "url");
    if (!url.empty() && url[0] == '#') url = url.substr(1);
    const auto mode = effect_mode.find(url);
    if (mode == effect_mode.end()) continue;
    for (const char* key : {"id", "name"}) {
      const std::string value = Attribute(tag, key);
      if (!value.empty()) modes[value] = mode->second;
    }
  }
  return modes;
}

class MaterialReader {
 public:
  MaterialReader(std::string path, std::string who) : path_(std::move(path)), who_(std::move(who)) {}

  // The texture the file names `name` for `material`, or null for "".
  std::shared_ptr<const Texture> TextureOf(const std::string& name, const std::string& material) {
    if (name.empty()) return nullptr;
    std::string file = name;
    std::replace(file.begin(), file.end(), '\\', '/');
    if (file.rfind("file://", 0) == 0) file = file.substr(7);
    UNVEIL_THROW_UNLESS(!file.empty() && file[0] != '*',
                        who_ << ": material '" << material << "': embedded textures ('" << name
                             << "') are not supported: save the texture beside the mesh");
    if (file[0] != '/') file = Directory(path_) + "/" + file;
    auto& cached = textures_[file];
    if (!cached) {
      try {
        cached = std::make_shared<const Texture>(LoadTexture(file));
      } catch (const InputError& e) {
        RethrowWithContext(e, who_ + ": material '" + material + "': ");
      }
    }
    return cached;
  }

 private:
  std::string path_, who_;
  std::map<std::string, std::shared_ptr<const Texture>> textures_;
};

MeshMaterial ReadMaterial(const ImportedMaterial& m, bool collada, const std::map<std::string, std::string>& modes,
                          MaterialReader* textures) {
  MeshMaterial material;
  material.name = m.name;
  if (m.diffuse_rgb && m.diffuse_rgb->allFinite()) {
    material.color_rgb = m.diffuse_rgb->cast<double>().cwiseMax(0.0).cwiseMin(1.0);
  }
  material.diffuse = textures->TextureOf(m.diffuse_texture, material.name);
  material.opacity = textures->TextureOf(m.opacity_texture, material.name);
  if (material.opacity) {
    bool alpha = material.opacity->has_alpha;  // OBJ's map_d: its alpha where it has one
    if (collada) {
      const auto mode = modes.find(material.name);
      const std::string given = mode == modes.end() ? "A_ONE" : mode->second;
      alpha = given.rfind("A_", 0) == 0;
      material.opaque_at_zero = given == "A_ZERO" || given == "RGB_ZERO";
    }
    material.opacity_source = alpha ? OpacitySource::kOpacityAlpha : OpacitySource::kOpacityLuminance;
  } else if (material.diffuse && material.diffuse->has_alpha) {
    material.opacity_source = OpacitySource::kDiffuseAlpha;
  }
  return material;
}

void ApplyRules(const MeshFileOptions& options, const std::string& who, std::vector<MeshMaterial>* materials) {
  for (MeshMaterial& m : *materials) {
    m.ooi = options.ooi;
    if (options.object_class) m.object_class = options.object_class;
    if (options.invert_opacity) m.opaque_at_zero = !m.opaque_at_zero;
  }
  for (std::size_t r = 0; r < options.materials.size(); ++r) {
    const MaterialRule& rule = options.materials[r];
    const std::string where = who + ": materials[" + std::to_string(r) + "]";
    std::regex pattern;
    try {
      pattern = std::regex(rule.pattern, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      UNVEIL_THROW_UNLESS(false, where << ": match '" << rule.pattern << "' is not a regular expression: " << e.what());
    }
    bool any = false;
    std::string names;
    for (MeshMaterial& m : *materials) {
      names += (names.empty() ? "'" : ", '") + m.name + "'";
      if (!std::regex_search(m.name, pattern)) continue;
      any = true;
      if (rule.ooi) m.ooi = *rule.ooi;
      if (rule.object_class) m.object_class = rule.object_class;
      if (rule.color_rgb) {
        m.color_rgb = *rule.color_rgb;
        m.diffuse = m.opacity_source == OpacitySource::kDiffuseAlpha ? m.diffuse : nullptr;
        if (m.diffuse) {  // the colour replaces the texture's, the alpha cut stays
          auto recoloured = std::make_shared<Texture>(*m.diffuse);
          for (std::size_t i = 0; i < recoloured->rgba.size(); i += 4) {
            for (int c = 0; c < 3; ++c) {
              recoloured->rgba[i + static_cast<std::size_t>(c)] =
                  static_cast<std::uint8_t>(std::lround(255.0 * (*rule.color_rgb)[c]));
            }
          }
          m.diffuse = recoloured;
        }
      }
    }
    UNVEIL_THROW_UNLESS(any, where << ": match '" << rule.pattern << "' matches none of the materials "
                                   << (names.empty() ? "(there are none)" : names));
  }
}

}  // namespace

TriangleMesh LoadMeshFile(const std::string& path, const MeshFileOptions& options) {
  const std::string who = path + ": mesh '" + options.name + "'";
  UNVEIL_THROW_UNLESS(options.scale > 0.0 && std::isfinite(options.scale),
                      who << ": scale must be > 0, got " << options.scale);
  UNVEIL_THROW_UNLESS(std::ifstream(path).good(), who << ": cannot open the mesh file");
  const ImportedScene scene = ImportWithAssimp(path, who);
  const bool collada = Extension(path) == "dae";

  TriangleMesh mesh;
  mesh.name = options.name;
  mesh.path = path;
  MaterialReader textures(path, who);
  const auto modes = collada ? ColladaOpaqueModes(path) : std::map<std::string, std::string>{};
  for (const ImportedMaterial& m : scene.materials) mesh.materials.push_back(ReadMaterial(m, collada, modes, &textures));
  if (mesh.materials.empty()) mesh.materials.emplace_back();
  ApplyRules(options, who, &mesh.materials);

  bool any_uv = false;
  for (const ImportedPart& part : scene.parts) any_uv = any_uv || !part.uv.empty();
  // COLLADA comes out of assimp Y up (it turns a Z-up file so): back to the scene's Z up.
  Eigen::Matrix3d R_up = Eigen::Matrix3d::Identity();
  if (collada) R_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::Matrix3d A = options.X_WM.linear() * options.scale * R_up;
  const Eigen::Vector3d b = options.X_WM.translation();
  for (const ImportedPart& part : scene.parts) {
    const auto first = static_cast<std::uint32_t>(mesh.vertices_W.size());
    const std::uint32_t material = std::min<std::uint32_t>(part.material, mesh.materials.size() - 1);
    const MeshMaterial& m = mesh.materials[material];
    UNVEIL_THROW_UNLESS(!part.uv.empty() || !(m.diffuse || m.opacity),
                        who << ": part '" << part.name << "': its material '" << m.name
                            << "' has a texture, but the part has no texture coordinates");
    UNVEIL_THROW_UNLESS(part.uv.empty() || part.uv.size() == part.positions.size(),
                        who << ": part '" << part.name << "': " << part.uv.size() << " texture coordinates for "
                            << part.positions.size() << " vertices");
    for (std::size_t v = 0; v < part.positions.size(); ++v) {
      mesh.vertices_W.push_back((A * part.positions[v].cast<double>() + b).cast<float>());
      if (any_uv) mesh.uv.push_back(part.uv.empty() ? Eigen::Vector2f::Zero() : part.uv[v]);
    }
    for (const auto& t : part.triangles) {
      UNVEIL_THROW_UNLESS(t[0] < part.positions.size() && t[1] < part.positions.size() && t[2] < part.positions.size(),
                          who << ": part '" << part.name << "': a triangle names a vertex beyond its "
                              << part.positions.size());
      mesh.triangles.push_back({first + t[0], first + t[1], first + t[2]});
      mesh.material.push_back(material);
    }
  }
  UNVEIL_THROW_UNLESS(!mesh.triangles.empty(), who << ": the file has no triangles");
  try {
    ValidateMesh(mesh);
  } catch (const InputError& e) {
    RethrowWithContext(e, path + ": ");
  }
  return mesh;
}

}  // namespace unveil
