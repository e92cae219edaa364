// Mesh scenes end to end: a COLLADA and an OBJ plant the test writes, loaded
// through a scene file and rendered by the Embree camera: the diffuse
// texture's colour, a hole where the alpha cut says so, the OOI by material,
// COLLADA's units, node matrix and up axis, and the errors.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/mesh_file.h"
#include "sim/raycast_camera.h"
#include "sim/scene_file.h"
#include "sim/texture.h"
#include "test/error_message.h"
#include "test/fuzz/fuzz_input.h"
#include "test/temp_path.h"

namespace unveil {
namespace {

namespace fs = std::filesystem;

// The camera at the origin looking along world +y (x right, z up in the image).
Eigen::Isometry3d LookAlongY() {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = Eigen::Vector3d::UnitX();
  X_WC.linear().col(1) = -Eigen::Vector3d::UnitZ();
  X_WC.linear().col(2) = Eigen::Vector3d::UnitY();
  return X_WC;
}

// A texture of w x h texels of one colour; `hole(col, row)` texels (row 0 at
// the image's top) get alpha `hole_alpha`.
Texture Filled(int w, int h, std::array<std::uint8_t, 4> rgba, const std::function<bool(int, int)>& hole,
               std::uint8_t hole_alpha = 0) {
  Texture t;
  t.width = w;
  t.height = h;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      for (int k = 0; k < 4; ++k) t.rgba.push_back(k == 3 && hole(c, r) ? hole_alpha : rgba[static_cast<std::size_t>(k)]);
    }
  }
  return t;
}

// Two quads in the plane y = 1 m (world, Z up), as the files give them:
// the leaf x ∈ [−0.195, 0.005], the fruit x ∈ [0.055, 0.255], both
// z ∈ [−0.095, 0.105] (edges half a pixel off the pixel centres). The
// leaf's texture coordinates run u = 0 → 1 left to right. The camera (80x60,
// f = 100, centre (40, 30)) sees the leaf at columns 21-40 (its left half,
// u < 1/2, at 21-30), the fruit at 46-65, rows 20-39; a wall at y = 2 m
// behind them.
constexpr int kLeafCutColumn = 25, kLeafColumn = 35, kFruitColumn = 55, kRow = 30;

// The camera's Lambert shading of colour channel `value` (0-255) at pixel
// (column, row) of a surface facing it along world y.
double Shaded(double value, int column, int row) {
  const double cosine = 1.0 / Eigen::Vector3d((column - 40) / 100.0, (row - 30) / 100.0, 1.0).norm();
  return value * (0.3 + 0.7 * cosine);
}

// The two quads as OBJ: the leaf (material "leaf") and the fruit ("frt_red"),
// their materials in plant.mtl.
const std::string kPlantObj =
    "mtllib plant.mtl\n"
    "v -0.195 1 -0.095\nv 0.005 1 -0.095\nv 0.005 1 0.105\nv -0.195 1 0.105\n"
    "v 0.055 1 -0.095\nv 0.255 1 -0.095\nv 0.255 1 0.105\nv 0.055 1 0.105\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "usemtl leaf\nf 1/1 2/2 3/3 4/4\n"
    "usemtl frt_red\nf 5/1 6/2 7/3 8/4\n";

// The mesh entry's end: materials matching "frt" are the OOI.
const std::string kFruitIsOoi = "    materials: [{match: frt, ooi: true}]}\n";

class MeshScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempPath("unveil_mesh_scene");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  // A scene file with the wall, the camera above, and `meshes` (YAML list items).
  std::string Scene(const std::string& meshes, const std::string& extra_primitive = "") {
    return Write("scene.yaml",
                 "roi: {center: [0, 1, 0], radius: 0.5}\n"
                 "robot: {start_joints: [0, -90, 90, -90, -90, 0]}\n"
                 "camera: {width: 80, height: 60, fx: 100, fy: 100, cx: 40, cy: 30, stride: 1, max_depth: 3}\n"
                 "primitives:\n"
                 "  - {name: wall, shape: box, position: [0, 2.05, 0], half_extents: [5, 0.05, 5],"
                 " color: [0.5, 0.5, 0.5]}\n" +
                     extra_primitive + "meshes:\n" + meshes);
  }
  RenderedFrame Render(const std::string& scene_path, std::optional<RayEngine> engine = std::nullopt) {
    const SceneDescription scene = LoadSceneFile(scene_path);
    EXPECT_EQ(scene.camera.engine, RayEngine::kEmbree);  // the default with meshes
    RaycastCameraParams params = scene.camera;
    if (engine) params.engine = *engine;
    RaycastCamera camera(scene.geometry, params);
    return camera.Render(LookAlongY());
  }
  // The COLLADA file: inches (unit 0.0254) and a node matrix that scales by 2,
  // so the vertices are the metres / 0.0508; up axis `up` (Z_UP: as the
  // world; Y_UP: the file's y is the world's z, its z the world's −y).
  std::string Collada(const std::string& up, const std::string& leaf_transparent) {
    auto p = [&](double x, double y, double z) {
      std::ostringstream s;
      const double k = 1.0 / 0.0508;
      if (up == "Y_UP") s << x * k << " " << z * k << " " << -y * k << " ";
      else s << x * k << " " << y * k << " " << z * k << " ";
      return s.str();
    };
    const std::string positions = p(-0.195, 1, -0.095) + p(0.005, 1, -0.095) + p(0.005, 1, 0.105) +
                                  p(-0.195, 1, 0.105) + p(0.055, 1, -0.095) + p(0.255, 1, -0.095) +
                                  p(0.255, 1, 0.105) + p(0.055, 1, 0.105);
    return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="inch" meter="0.0254"/><up_axis>)" + up + R"(</up_axis></asset>
  <library_images>
    <image id="leaf_png"><init_from>leaf.png</init_from></image>
    <image id="leaf_a_png"><init_from>leaf_a.png</init_from></image>
  </library_images>
  <library_effects>
    <effect id="leaf_fx"><profile_COMMON>
      <newparam sid="leaf_surface"><surface type="2D"><init_from>leaf_png</init_from></surface></newparam>
      <newparam sid="leaf_sampler"><sampler2D><source>leaf_surface</source></sampler2D></newparam>
      <newparam sid="leaf_a_surface"><surface type="2D"><init_from>leaf_a_png</init_from></surface></newparam>
      <newparam sid="leaf_a_sampler"><sampler2D><source>leaf_a_surface</source></sampler2D></newparam>
      <technique sid="common"><lambert>
        <diffuse><texture texture="leaf_sampler" texcoord="UVMap"/></diffuse>
        )" + leaf_transparent + R"(
      </lambert></technique>
    </profile_COMMON></effect>
    <effect id="fruit_fx"><profile_COMMON><technique sid="common"><lambert>
      <diffuse><color>0.8 0.1 0.1 1</color></diffuse>
    </lambert></technique></profile_COMMON></effect>
  </library_effects>
  <library_materials>
    <material id="leaf_mat" name="leaf"><instance_effect url="#leaf_fx"/></material>
    <material id="frt_mat" name="frt_red"><instance_effect url="#fruit_fx"/></material>
  </library_materials>
  <library_geometries><geometry id="quads"><mesh>
    <source id="pos"><float_array id="pos_a" count="24">)" + positions + R"(</float_array>
      <technique_common><accessor source="#pos_a" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <source id="uv"><float_array id="uv_a" count="16">0 0 1 0 1 1 0 1 0 0 1 0 1 1 0 1</float_array>
      <technique_common><accessor source="#uv_a" count="8" stride="2">
        <param name="S" type="float"/><param name="T" type="float"/>
      </accessor></technique_common></source>
    <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles material="leaf_sym" count="2">
      <input semantic="VERTEX" source="#verts" offset="0"/><input semantic="TEXCOORD" source="#uv" offset="0" set="0"/>
      <p>0 1 2 0 2 3</p></triangles>
    <triangles material="frt_sym" count="2">
      <input semantic="VERTEX" source="#verts" offset="0"/><input semantic="TEXCOORD" source="#uv" offset="0" set="0"/>
      <p>4 5 6 4 6 7</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="plant">
    <matrix>2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1</matrix>
    <instance_geometry url="#quads"><bind_material><technique_common>
      <instance_material symbol="leaf_sym" target="#leaf_mat">
        <bind_vertex_input semantic="UVMap" input_semantic="TEXCOORD" input_set="0"/></instance_material>
      <instance_material symbol="frt_sym" target="#frt_mat"/>
    </technique_common></bind_material></instance_geometry>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  }
  // The test plant's COLLADA file (Collada()), its leaf's <transparent> of
  // `mode` over `sampler`'s texture.
  void WriteCollada(const std::string& up, const std::string& mode, const std::string& sampler) {
    Write("plant.dae", Collada(up, "<transparent opaque=\"" + mode + "\"><texture texture=\"" + sampler +
                                       "\" texcoord=\"UVMap\"/></transparent>"));
  }
  // The scene of the plant in `file`, its fruit the OOI; `fields`: more of the mesh's.
  std::string PlantScene(const std::string& file, const std::string& fields = "") {
    return Scene("  - {name: plant, file: " + file + "," + fields + "\n" + kFruitIsOoi);
  }
  void WriteLeafTextures() {
    // Diffuse: green, its left half (u < 1/2) with alpha 0.
    SaveTexture(Filled(8, 8, {30, 160, 40, 255}, [](int c, int) { return c < 4; }), dir_ + "/leaf.png");
    // The separate opacity map: white (opaque) right half, black left half; no alpha.
    Texture a = Filled(8, 8, {255, 255, 255, 255}, [](int, int) { return false; });
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 4; ++c) {
        for (int k = 0; k < 3; ++k) a.rgba[static_cast<std::size_t>((r * 8 + c) * 4 + k)] = 0;
      }
    }
    SaveTexture(a, dir_ + "/leaf_a.png");
  }
  void ExpectLeafCutFruitOoi(const RenderedFrame& f) {
    // The leaf's transparent half: the wall behind, at 2 m, grey.
    EXPECT_NEAR(f.depth.at<float>(kRow, kLeafCutColumn), 2.0f, 1e-5f);
    const cv::Vec3b wall = f.bgr.at<cv::Vec3b>(kRow, kLeafCutColumn);
    EXPECT_EQ(wall[0], wall[2]);
    // The leaf's opaque half: the texture's green (shaded by cos ≈ 0.999), at 1 m.
    EXPECT_NEAR(f.depth.at<float>(kRow, kLeafColumn), 1.0f, 1e-5f);
    const cv::Vec3b leaf = f.bgr.at<cv::Vec3b>(kRow, kLeafColumn);
    EXPECT_NEAR(leaf[2], Shaded(30, kLeafColumn, kRow), 0.5);
    EXPECT_NEAR(leaf[1], Shaded(160, kLeafColumn, kRow), 0.5);
    EXPECT_NEAR(leaf[0], Shaded(40, kLeafColumn, kRow), 0.5);
    EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(kRow, kLeafColumn), 0);
    // The fruit: the OOI by its material's name, its diffuse colour.
    EXPECT_NEAR(f.depth.at<float>(kRow, kFruitColumn), 1.0f, 1e-5f);
    EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(kRow, kFruitColumn), 255);
    const cv::Vec3b fruit = f.bgr.at<cv::Vec3b>(kRow, kFruitColumn);
    EXPECT_NEAR(fruit[2], Shaded(0.8 * 255, kFruitColumn, kRow), 0.5);
    EXPECT_NEAR(fruit[1], Shaded(0.1 * 255, kFruitColumn, kRow), 0.5);
    EXPECT_EQ(cv::countNonZero(f.ooi_mask), 20 * 20);
  }
  std::string dir_;
};

TEST_F(MeshScene, ColladaTextureAlphaCutAndOoiByMaterial) {
  WriteLeafTextures();
  WriteCollada("Z_UP", "A_ONE", "leaf_sampler");
  ExpectLeafCutFruitOoi(Render(PlantScene("plant.dae")));
}

// Bullet's ray test (the reference engine) on the same meshes: the same
// pixels, its cut in its ray callback.
TEST_F(MeshScene, BulletReferenceRendersTheSame) {
  WriteLeafTextures();
  WriteCollada("Z_UP", "A_ONE", "leaf_sampler");
  const std::string scene = PlantScene("plant.dae");
  const RenderedFrame bullet = Render(scene, RayEngine::kBullet), embree = Render(scene);
  ExpectLeafCutFruitOoi(bullet);
  int differing = 0;
  for (int r = 0; r < bullet.depth.rows; ++r) {
    for (int c = 0; c < bullet.depth.cols; ++c) {
      differing += std::abs(bullet.depth.at<float>(r, c) - embree.depth.at<float>(r, c)) > 1e-5f ||
                   bullet.ooi_mask.at<std::uint8_t>(r, c) != embree.ooi_mask.at<std::uint8_t>(r, c);
    }
  }
  EXPECT_EQ(differing, 0);
}

TEST_F(MeshScene, ColladaYUpIsTurnedToTheScenesZUp) {
  WriteLeafTextures();
  WriteCollada("Y_UP", "A_ONE", "leaf_sampler");
  ExpectLeafCutFruitOoi(Render(PlantScene("plant.dae")));
}

TEST_F(MeshScene, ColladaOpacityMapModes) {
  WriteLeafTextures();
  // RGB_ONE: the separate map's luminance, white opaque: the same cut.
  WriteCollada("Z_UP", "RGB_ONE", "leaf_a_sampler");
  ExpectLeafCutFruitOoi(Render(PlantScene("plant.dae")));
  // RGB_ZERO: white is transparent (the COLLADA specification): the other half is cut...
  WriteCollada("Z_UP", "RGB_ZERO", "leaf_a_sampler");
  const RenderedFrame zero = Render(PlantScene("plant.dae"));
  EXPECT_NEAR(zero.depth.at<float>(kRow, kLeafCutColumn), 1.0f, 1e-5f);
  EXPECT_NEAR(zero.depth.at<float>(kRow, kLeafColumn), 2.0f, 1e-5f);
  // A_ZERO: the alpha is a transparency: the diffuse texture's alpha-0 half is the opaque one.
  WriteCollada("Z_UP", "A_ZERO", "leaf_sampler");
  const RenderedFrame a_zero = Render(PlantScene("plant.dae"));
  EXPECT_NEAR(a_zero.depth.at<float>(kRow, kLeafCutColumn), 1.0f, 1e-5f);
  EXPECT_NEAR(a_zero.depth.at<float>(kRow, kLeafColumn), 2.0f, 1e-5f);
  // RGB_ZERO again; invert_opacity, for the exporters that mean white opaque, brings the cut back.
  WriteCollada("Z_UP", "RGB_ZERO", "leaf_a_sampler");
  ExpectLeafCutFruitOoi(Render(PlantScene("plant.dae", " invert_opacity: true,")));
}

TEST_F(MeshScene, ColladaUnitsAndNodeMatrixGiveMetres) {
  WriteLeafTextures();
  const std::string path = Write("plant.dae", Collada("Z_UP", ""));
  MeshFileOptions options;
  options.name = "plant";
  const TriangleMesh mesh = LoadMeshFile(path, options);
  Eigen::Vector3f lo, hi;
  ASSERT_TRUE(mesh.Bounds(&lo, &hi));
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(-0.195f, 1.0f, -0.095f), 1e-5f)) << lo.transpose();
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(0.255f, 1.0f, 0.105f), 1e-5f)) << hi.transpose();
  EXPECT_EQ(mesh.triangles.size(), 4u);
  // The scene's scale and pose after the file's own.
  options.scale = 2.0;
  options.X_WM.translation() = Eigen::Vector3d(0, 0, 1);
  const TriangleMesh moved = LoadMeshFile(path, options);
  ASSERT_TRUE(moved.Bounds(&lo, &hi));
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(-0.39f, 2.0f, 0.81f), 1e-5f)) << lo.transpose();
}

// The OBJ: the leaf's diffuse PNG with alpha cuts it (no map_d); the fruit
// named "frt_red"; a colour override recolours the leaf but keeps its cut.
TEST_F(MeshScene, ObjDiffuseAlphaCutsAndColourOverride) {
  WriteLeafTextures();
  Write("plant.mtl",
        "newmtl leaf\nKd 1 1 1\nmap_Kd leaf.png\n"
        "newmtl frt_red\nKd 0.8 0.1 0.1\n");
  Write("plant.obj", kPlantObj);
  ExpectLeafCutFruitOoi(Render(PlantScene("plant.obj")));
  const RenderedFrame blue = Render(Scene(
      "  - {name: plant, file: plant.obj,\n"
      "    materials: [{match: frt, ooi: true}, {match: '^leaf$', color: [0, 0, 1]}]}\n"));
  EXPECT_NEAR(blue.depth.at<float>(kRow, kLeafCutColumn), 2.0f, 1e-5f);
  EXPECT_NEAR(blue.bgr.at<cv::Vec3b>(kRow, kLeafColumn)[0], 255, 1);
  EXPECT_EQ(blue.bgr.at<cv::Vec3b>(kRow, kLeafColumn)[1], 0);
  // map_d on a grey image: its luminance, white opaque.
  Write("plant.mtl",
        "newmtl leaf\nKd 0.2 0.6 0.2\nmap_d leaf_a.png\n"
        "newmtl frt_red\nKd 0.8 0.1 0.1\n");
  const RenderedFrame grey = Render(PlantScene("plant.obj"));
  EXPECT_NEAR(grey.depth.at<float>(kRow, kLeafCutColumn), 2.0f, 1e-5f);
  EXPECT_NEAR(grey.depth.at<float>(kRow, kLeafColumn), 1.0f, 1e-5f);
}

// TGA and JPEG textures (stb_image reads both): the TGA's alpha cuts, the
// JPEG's colour shows (within its compression's error).
TEST_F(MeshScene, TgaAndJpegTextures) {
  SaveTexture(Filled(8, 8, {30, 160, 40, 255}, [](int c, int) { return c < 4; }), dir_ + "/leaf.tga");
  SaveTexture(Filled(8, 8, {200, 40, 30, 255}, [](int, int) { return false; }), dir_ + "/fruit.jpg");
  Write("plant.mtl",
        "newmtl leaf\nKd 1 1 1\nmap_Kd leaf.tga\n"
        "newmtl frt_red\nKd 1 1 1\nmap_Kd fruit.jpg\n");
  Write("plant.obj", kPlantObj);
  const RenderedFrame f = Render(PlantScene("plant.obj"));
  EXPECT_NEAR(f.depth.at<float>(kRow, kLeafCutColumn), 2.0f, 1e-5f);  // the TGA's alpha 0
  EXPECT_NEAR(f.bgr.at<cv::Vec3b>(kRow, kLeafColumn)[1], Shaded(160, kLeafColumn, kRow), 0.5);
  const cv::Vec3b fruit = f.bgr.at<cv::Vec3b>(kRow, kFruitColumn);
  EXPECT_NEAR(fruit[2], Shaded(200, kFruitColumn, kRow), 4.0);
  EXPECT_NEAR(fruit[1], Shaded(40, kFruitColumn, kRow), 4.0);
}

TEST_F(MeshScene, PlyAndStlLoad) {
  Write("fruit.stl",
        "solid fruit\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0.055 1 -0.095\nvertex 0.255 1 -0.095\nvertex 0.255 1 0.105\n"
        "endloop\nendfacet\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0.055 1 -0.095\nvertex 0.255 1 0.105\nvertex 0.055 1 0.105\n"
        "endloop\nendfacet\n"
        "endsolid fruit\n");
  Write("leaf.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "-0.195 1 -0.095\n0.005 1 -0.095\n0.005 1 0.105\n-0.195 1 0.105\n4 0 1 2 3\n");
  const RenderedFrame f = Render(Scene("  - {name: fruit, file: fruit.stl, ooi: true}\n"
                                       "  - {name: leaf, file: leaf.ply}\n"));
  EXPECT_EQ(cv::countNonZero(f.ooi_mask), 20 * 20);
  EXPECT_NEAR(f.depth.at<float>(kRow, kLeafCutColumn), 1.0f, 1e-5f);  // no texture: no cut
  EXPECT_EQ(f.ooi_mask.at<std::uint8_t>(kRow, kFruitColumn), 255);
}

TEST_F(MeshScene, ErrorsNameTheFileTheMeshAndWhat) {
  WriteLeafTextures();
  Write("plant.mtl", "newmtl leaf\nKd 1 1 1\nmap_Kd missing.png\nnewmtl frt_red\nKd 0.8 0.1 0.1\n");
  Write("plant.obj",
        "mtllib plant.mtl\nv -0.2 1 -0.1\nv 0 1 -0.1\nv 0 1 0.1\nvt 0 0\nvt 1 0\nvt 1 1\n"
        "usemtl leaf\nf 1/1 2/2 3/3\nusemtl frt_red\nf 1/1 3/3 2/2\n");
  const std::string scene = PlantScene("plant.obj");
  const std::string obj = dir_ + "/plant.obj";
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(scene); }),
            scene + ":7: meshes[0] 'plant': " + obj + ": mesh 'plant': material 'leaf': " + dir_ +
                "/missing.png: cannot read the texture: can't fopen");
  Write("plant.mtl", "newmtl leaf\nKd 1 1 1\nnewmtl frt_red\nKd 0.8 0.1 0.1\n");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: plant, file: plant.obj,\n"
                                                     "    materials: [{match: fruit, ooi: true}]}\n")); }),
            scene + ":7: meshes[0] 'plant': " + obj +
                ": mesh 'plant': materials[0]: match 'fruit' matches none of the materials 'DefaultMaterial', 'leaf', 'frt_red'");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: plant, file: plant.obj,\n"
                                                     "    materials: [{match: '(frt', ooi: true}]}\n")); })
                .rfind(scene + ":7: meshes[0] 'plant': " + obj + ": mesh 'plant': materials[0]: match '(frt' is not "
                               "a regular expression",
                       0),
            0u);
  Write("broken.obj", "this is not a mesh\n");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: b, file: broken.obj, ooi: true}\n")); })
                .rfind(scene + ":7: meshes[0] 'b': " + dir_ + "/broken.obj: mesh 'b': ", 0),
            0u);
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: n, file: none.obj, ooi: true}\n")); }),
            scene + ":7: meshes[0] 'n': " + dir_ + "/none.obj: mesh 'n': cannot open the mesh file");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: plant, file: plant.obj}\n")); }),
            scene + ":7: scene: nothing is the OOI: mark a primitive ooi: true, or a mesh or some of its materials");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: plant, file: plant.obj, scale: 0, ooi: true}\n")); }),
            scene + ":7: meshes[0] 'plant': scale must be > 0, got 0");
  // A file that crashes assimp 5.2.5 (found by fuzz_mesh_file: an OBJ whose
  // material library is a PNG's bytes) is refused, and the program goes on.
  const std::string crash = UNVEIL_FUZZ_CORPUS_DIR "/mesh_file/finding_obj_crashes_assimp";
  std::ifstream in(crash, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 100u);
  // The fuzz input's parts: its first byte picks the format, then the mesh and its plant.mtl.
  const auto parts = fuzz::SplitInput(reinterpret_cast<const std::uint8_t*>(bytes.data()) + 1, bytes.size() - 1, 3);
  fs::create_directories(dir_ + "/crash");
  Write("crash/plant.mtl", parts[1]);
  Write("crash/plant.obj", parts[0]);
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: c, file: crash/plant.obj, ooi: true}\n")); }),
            scene + ":7: meshes[0] 'c': " + dir_ + "/crash/plant.obj: mesh 'c': cannot read the mesh file: assimp "
                                                   "crashed on it: the file is malformed");
  // A PLY header without its end (assimp 5.2.5 loops for ever on one).
  Write("open.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(Scene("  - {name: p, file: open.ply, ooi: true}\n")); }),
            scene + ":7: meshes[0] 'p': " + dir_ + "/open.ply: mesh 'p': cannot read the mesh file: its PLY header "
                                                   "has no end_header in its first 64 KB");
  // An engine that renders primitives only.
  const std::string analytic = Write("analytic.yaml",
                                     "roi: {center: [0, 1, 0], radius: 0.5}\n"
                                     "robot: {start_joints: [0, -90, 90, -90, -90, 0]}\n"
                                     "camera: {engine: analytic}\n"
                                     "meshes:\n  - {name: plant, file: plant.obj, ooi: true}\n");
  EXPECT_EQ(ErrorMessageOf([&] { LoadSceneFile(analytic); }),
            analytic + ":3: camera: engine analytic renders primitives only, and the scene has 1 meshes: use engine "
                            "embree (or bullet, the reference)");
}

}  // namespace
}  // namespace unveil
