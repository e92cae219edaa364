#include "sim/assimp_import.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "lib/common/check.h"

namespace unveil {
namespace {

// The reader's time: 10 s, and 2 s a megabyte (assimp reads an OBJ at
// tens of megabytes a second; a file it loops on is refused in seconds).
double TimeoutSeconds(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const double megabytes = in ? static_cast<double>(in.tellg()) / 1e6 : 0.0;
  return 10.0 + 2.0 * megabytes;
}

// assimp 5.2.5 loops for ever on a PLY file whose header never ends
// (fuzzing found one): such a header is refused before assimp sees it.
std::string CheckPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(65536, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("ply", 0) != 0) return "";  // (not a PLY file: assimp decides)
  if (head.find("\nend_header") == std::string::npos) {
    return "its PLY header has no end_header in its first 64 KB";
  }
  return "";
}

// --- The wire format: counts and raw arrays, in this machine's byte order.

class Writer {
 public:
  void U32(std::uint32_t v) { Bytes(&v, sizeof(v)); }
  void Text(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size()));
    Bytes(s.data(), s.size());
  }
  template <typename T>
  void Array(const std::vector<T>& v) {
    U32(static_cast<std::uint32_t>(v.size()));
    Bytes(v.data(), v.size() * sizeof(T));
  }
  void Bytes(const void* p, std::size_t n) {
    if (n > 0) out.append(static_cast<const char*>(p), n);
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  std::uint32_t U32() {
    std::uint32_t v = 0;
    Bytes(&v, sizeof(v));
    return v;
  }
  std::string Text() {
    const std::uint32_t n = U32();
    Need(n);
    std::string s = in_.substr(at_, n);
    at_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> Array() {
    const std::uint32_t n = U32();
    Need(static_cast<std::size_t>(n) * sizeof(T));
    std::vector<T> v(n);
    Bytes(v.data(), static_cast<std::size_t>(n) * sizeof(T));
    return v;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  void Need(std::size_t n) const {
    if (n > in_.size() - at_) throw std::runtime_error("truncated");
  }
  void Bytes(void* p, std::size_t n) {
    Need(n);
    if (n > 0) std::memcpy(p, in_.data() + at_, n);  // (an empty vector's data() may be null)
    at_ += n;
  }
  const std::string& in_;
  std::size_t at_{0};
};

std::string Serialise(const ImportedScene& scene) {
  Writer w;
  w.U32(static_cast<std::uint32_t>(scene.materials.size()));
  for (const ImportedMaterial& m : scene.materials) {
    w.Text(m.name);
    w.U32(m.diffuse_rgb ? 1 : 0);
    const Eigen::Vector3f rgb = m.diffuse_rgb.value_or(Eigen::Vector3f::Zero());
    w.Bytes(rgb.data(), sizeof(float) * 3);
    w.Text(m.diffuse_texture);
    w.Text(m.opacity_texture);
  }
  w.U32(static_cast<std::uint32_t>(scene.parts.size()));
  for (const ImportedPart& p : scene.parts) {
    w.Text(p.name);
    w.U32(p.material);
    w.Array(p.positions);
    w.Array(p.uv);
    w.Array(p.triangles);
  }
  return w.out;
}

ImportedScene Deserialise(const std::string& bytes) {
  Reader r(bytes);
  ImportedScene scene;
  const std::uint32_t materials = r.U32();
  for (std::uint32_t i = 0; i < materials; ++i) {
    ImportedMaterial m;
    m.name = r.Text();
    const bool has_rgb = r.U32() != 0;
    Eigen::Vector3f rgb;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t bits = r.U32();
      std::memcpy(&rgb[c], &bits, sizeof(float));
    }
    if (has_rgb) m.diffuse_rgb = rgb;
    m.diffuse_texture = r.Text();
    m.opacity_texture = r.Text();
    scene.materials.push_back(std::move(m));
  }
  const std::uint32_t parts = r.U32();
  for (std::uint32_t i = 0; i < parts; ++i) {
    ImportedPart p;
    p.name = r.Text();
    p.material = r.U32();
    p.positions = r.Array<Eigen::Vector3f>();
    p.uv = r.Array<Eigen::Vector2f>();
    p.triangles = r.Array<std::array<std::uint32_t, 3>>();
    scene.parts.push_back(std::move(p));
  }
  if (!r.done()) throw std::runtime_error("longer than its contents");
  return scene;
}

std::string TextureName(const aiMaterial& m, aiTextureType type) {
  aiString name;
  if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &name) != AI_SUCCESS) return "";
  return name.C_Str();
}

// What assimp reads (in the child): the error message on failure.
std::string Import(const std::string& path, ImportedScene* out) {
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode) {
    const std::string error = importer.GetErrorString();
    return error.empty() ? "assimp read nothing" : error;
  }
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial& m = *scene->mMaterials[i];
    ImportedMaterial material;
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material.name = name.C_Str();
    aiColor3D diffuse;
    if (m.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) material.diffuse_rgb = Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b);
    material.diffuse_texture = TextureName(m, aiTextureType_DIFFUSE);
    material.opacity_texture = TextureName(m, aiTextureType_OPACITY);
    out->materials.push_back(material);
  }
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh& mesh = *scene->mMeshes[i];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    ImportedPart part;
    part.name = mesh.mName.C_Str();
    part.material = mesh.mMaterialIndex;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      part.positions.emplace_back(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z);
      if (mesh.HasTextureCoords(0)) part.uv.emplace_back(mesh.mTextureCoords[0][v].x, mesh.mTextureCoords[0][v].y);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 3) part.triangles.push_back({face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    out->parts.push_back(std::move(part));
  }
  return "";
}

[[noreturn]] void RunChild(const std::string& path, int fd) {
  // The child's own diagnostics (a sanitizer's report of assimp's crash)
  // stay out of the program's output: the parent reports the failure.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDERR_FILENO);
  // A crash ends the child by its signal, not through the handlers it
  // inherited (a sanitizer's or a fuzzer's, which would report it as theirs).
  for (const int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(signal, SIG_DFL);
  std::string message;
  try {
    ImportedScene scene;
    const std::string error = Import(path, &scene);
    message = error.empty() ? std::string(1, '\0') + Serialise(scene) : std::string(1, '\1') + error;
  } catch (const std::exception& e) {
    message = std::string(1, '\1') + e.what();
  } catch (...) {
    message = std::string(1, '\1') + "assimp threw";
  }
  std::size_t sent = 0;
  while (sent < message.size()) {
    const ssize_t n = ::write(fd, message.data() + sent, message.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  ::_exit(0);
}

}  // namespace

ImportedScene ImportWithAssimp(const std::string& path, const std::string& who) {
  const std::string bad_header = CheckPlyHeader(path);
  UNVEIL_THROW_UNLESS(bad_header.empty(), who << ": cannot read the mesh file: " << bad_header);
  const double timeout = TimeoutSeconds(path);
  int fds[2];
  UNVEIL_THROW_UNLESS(::pipe(fds) == 0, who << ": cannot read the mesh file: pipe: " << std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    RunChild(path, fds[1]);
  }
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    UNVEIL_THROW_UNLESS(false, who << ": cannot read the mesh file: fork: " << std::strerror(errno));
  }
  std::string bytes;
  char buffer[1 << 16];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                             std::chrono::duration<double>(timeout));
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  UNVEIL_THROW_UNLESS(!timed_out, who << ": cannot read the mesh file: assimp did not finish in " << timeout
                                      << " s (10 s and 2 s a megabyte): the file is malformed");
  // (A crash is a signal, or under a sanitizer its exit status: the same message.)
  UNVEIL_THROW_UNLESS(!bytes.empty() && WIFEXITED(status) && WEXITSTATUS(status) == 0,
                      who << ": cannot read the mesh file: assimp crashed on it: the file is malformed");
  UNVEIL_THROW_UNLESS(bytes[0] == '\0', who << ": cannot read the mesh file: " << bytes.substr(1));
  try {
    return Deserialise(bytes.substr(1));
  } catch (const std::exception& e) {
    UNVEIL_THROW_UNLESS(false, who << ": cannot read the mesh file: the reader's answer is " << e.what());
  }
  return {};
}

}  // namespace unveil
