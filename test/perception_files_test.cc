// The perception stage's files: PCD clouds (pcd_file), RGB-D frames
// (rgbd_frame_file) and the listing of a replay's inputs (replay_inputs).
#include "lib/perception/pcd_file.h"
#include "lib/perception/replay_inputs.h"
#include "lib/perception/rgbd_frame_file.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "test/error_message.h"
#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "lib/common/check.h"

namespace unveil {
namespace {
namespace fs = std::filesystem;

class CloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("unveil_cloud_io_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string ErrorOf(const std::function<void()>& f) { return ErrorMessageOf(f); }
  fs::path dir_;
};

LabelledCloud ThreePoints() {
  LabelledCloud cloud;
  pcl::PointXYZRGBL p;
  p.x = 0.1f; p.y = -0.25f; p.z = 1.5f; p.r = 200; p.g = 10; p.b = 20; p.a = 255; p.label = 1;
  cloud.push_back(p);
  p.x = 1e-3f; p.y = 3.0f; p.z = 0.123456789f; p.r = 1; p.g = 2; p.b = 3; p.a = 255; p.label = 0;
  cloud.push_back(p);
  p.x = -2.5f; p.y = 0.0f; p.z = 2.75f; p.r = 0; p.g = 255; p.b = 0; p.a = 255; p.label = 1;
  cloud.push_back(p);
  return cloud;
}

void ExpectSameCloud(const LabelledCloud& a, const LabelledCloud& b, float tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].x, b[i].x, tolerance);
    EXPECT_NEAR(a[i].y, b[i].y, tolerance);
    EXPECT_NEAR(a[i].z, b[i].z, tolerance);
    EXPECT_EQ(a[i].rgba, b[i].rgba) << i;
    EXPECT_EQ(a[i].label, b[i].label) << i;
  }
}

TEST_F(CloudIo, RoundTripKeepsEveryField) {
  const LabelledCloud cloud = ThreePoints();
  SaveLabelledPcd(Path("b.pcd"), cloud, PcdFormat::kBinary);
  SaveLabelledPcd(Path("a.pcd"), cloud, PcdFormat::kAscii);
  ExpectSameCloud(*LoadLabelledPcd(Path("b.pcd")), cloud, 0.0f);   // bit for bit
  ExpectSameCloud(*LoadLabelledPcd(Path("a.pcd")), cloud, 1e-6f);  // ASCII decimals
}

// Our files load in PCL's own loader, with the fields PCL's tools expect.
TEST_F(CloudIo, OurFileLoadsInPcl) {
  SaveLabelledPcd(Path("ours.pcd"), ThreePoints(), PcdFormat::kBinary);
  LabelledCloud theirs;
  ASSERT_EQ(pcl::io::loadPCDFile(Path("ours.pcd"), theirs), 0);
  ExpectSameCloud(theirs, ThreePoints(), 0.0f);
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(Path("ours.pcd"), blob), 0);
  std::string fields;
  for (const auto& f : blob.fields) fields += f.name + " ";
  EXPECT_EQ(fields, "x y z rgba label ");
}

// PCL's files load in ours, including the float "rgb" spelling of colour.
TEST_F(CloudIo, PclFileLoadsInOurs) {
  ASSERT_EQ(pcl::io::savePCDFileASCII(Path("pcl.pcd"), ThreePoints()), 0);
  ExpectSameCloud(*LoadLabelledPcd(Path("pcl.pcd")), ThreePoints(), 1e-6f);
  // Hand-written, FIELDS x y z rgb label with rgb a packed float
  // (0x00C80A14 = r 200, g 10, b 20).
  std::uint32_t packed = 0x00C80A14;
  float rgb;
  std::memcpy(&rgb, &packed, 4);
  std::ofstream(Path("rgb.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb label\n"
                                    "SIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
                                    "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\n"
                                    "DATA ascii\n0.5 0.25 2 "
                                 << std::setprecision(9) << rgb << " 1\n";
  const auto cloud = LoadLabelledPcd(Path("rgb.pcd"));
  ASSERT_EQ(cloud->size(), 1u);
  EXPECT_EQ((*cloud)[0].r, 200);
  EXPECT_EQ((*cloud)[0].g, 10);
  EXPECT_EQ((*cloud)[0].b, 20);
  EXPECT_EQ((*cloud)[0].label, 1u);
}

TEST_F(CloudIo, BadPcdFilesGiveOneClearLine) {
  // Truncated: a binary file cut in the middle of its data.
  SaveLabelledPcd(Path("whole.pcd"), ThreePoints(), PcdFormat::kBinary);
  const auto size = fs::file_size(Path("whole.pcd"));
  fs::copy_file(Path("whole.pcd"), Path("cut.pcd"));
  fs::resize_file(Path("cut.pcd"), size - 30);
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("cut.pcd")); }),
            Path("cut.pcd") + ": truncated or corrupt data (the header declares 3 points)");
  // Corrupt: not a PCD at all.
  std::ofstream(Path("junk.pcd")) << "this is not a point cloud\n\x01\x02\x03";
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("junk.pcd")); }),
            Path("junk.pcd") + ": not a PCD file (its header does not parse)");
  // No label field.
  pcl::PointCloud<pcl::PointXYZRGB> unlabelled;
  pcl::PointXYZRGB q;
  q.x = 1; q.y = 2; q.z = 3;
  unlabelled.push_back(q);
  ASSERT_EQ(pcl::io::savePCDFileBinary(Path("nolabel.pcd"), unlabelled), 0);
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("nolabel.pcd")); }),
            Path("nolabel.pcd") + ": missing field 'label' (fields: x y z rgb)");
  // A NaN coordinate.
  LabelledCloud with_nan = ThreePoints();
  with_nan[1].y = std::numeric_limits<float>::quiet_NaN();
  SaveLabelledPcd(Path("nan.pcd"), with_nan, PcdFormat::kBinary);
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("nan.pcd")); }),
            Path("nan.pcd") + ": point 1 has a non-finite coordinate (0.001, nan, 0.123457)");
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("missing.pcd")); }),
            Path("missing.pcd") + ": cannot open: no such file");
}

std::string Header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, int points, const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type +
         "\nCOUNT " + count + "\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\n" +
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

// PCL reads what it can of short or garbled data, and fills fields it cannot
// match with zeros: each of these is refused with its own line.
TEST_F(CloudIo, MalformedDataAndFieldTypes) {
  const std::string good = Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1", 2, "ascii");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
    return Path(name);
  };
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(write("ok.pcd", good + "0 0 1 255 1\n0 1 1 255 0\n")); }),
            "no error");
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(write("cut.pcd", good + "0 0 1 255 1\n0 1\n")); }),
            Path("cut.pcd") + ":13: expected 5 values, got 2");
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(write("words.pcd", good + "0 0 1 255 1\nfoo bar baz qux 1\n")); }),
            Path("words.pcd") + ":13: 'foo' is not a number");
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(write("short.pcd", good + "0 0 1 255 1\n")); }),
            Path("short.pcd") + ": truncated data: 1 of the 2 declared points");
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(write("long.pcd", good + "0 0 1 255 1\n0 1 1 255 0\n1 1 1 255 0\n")); }),
            Path("long.pcd") + ": 1 points after the 2 declared ones");
  EXPECT_EQ(ErrorOf([&] {
              LoadLabelledPcd(write("flabel.pcd", Header("x y z rgba label", "4 4 4 4 4", "F F F U F",
                                                         "1 1 1 1 1", 1, "ascii") + "0 0 1 255 1\n"));
            }),
            Path("flabel.pcd") + ": field 'label' is F 4 with count 1, expected U 4 with count 1");
  EXPECT_EQ(ErrorOf([&] {
              LoadLabelledPcd(write("dx.pcd", Header("x y z rgba label", "8 4 4 4 4", "F F F U U",
                                                     "1 1 1 1 1", 1, "ascii") + "0 0 1 255 1\n"));
            }),
            Path("dx.pcd") + ": field 'x' is F 8 with count 1, expected F 4 with count 1");
  // Binary with bytes beyond the declared points.
  SaveLabelledPcd(Path("b.pcd"), ThreePoints(), PcdFormat::kBinary);
  std::ofstream(Path("b.pcd"), std::ios::app | std::ios::binary) << std::string(20, '\0');
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("b.pcd")); }),
            Path("b.pcd") + ": 20 bytes after the 3 declared points");
}

// Fuzzing found a header for which PCL's readHeader throws (a DATA line
// without its space, as fuzz_pcd_file's corpus/pcd_file/finding_header_throws.pcd
// has it): it ended the program. It is refused with the others' line.
TEST_F(CloudIo, FuzzFindingHeaderThatMakesPclThrow) {
  std::string text = Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1", 1, "ascii");
  text.replace(text.find("DATA ascii"), 10, "DATA(\x10inary_compressed");
  std::ofstream(Path("throws.pcd"), std::ios::binary) << text << std::string(12, '\0');
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("throws.pcd")); }),
            Path("throws.pcd") + ": not a PCD file (its header does not parse)");
}

// Fuzzing found a 267-byte binary_compressed file whose block said it
// unpacks to 4 GB, which PCL allocated before reading on: the sizes are
// checked against the header first.
TEST_F(CloudIo, FuzzFindingCompressedBlockOf4GbIsRefused) {
  pcl::PCDWriter().writeBinaryCompressed(Path("c.pcd"), ThreePoints());
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("c.pcd")); }), "no error");
  std::string bytes;
  {
    std::ifstream in(Path("c.pcd"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t block = bytes.find("binary_compressed\n") + 18;
  const std::uint32_t huge = 0xffff0050u;
  std::string bad = bytes;
  std::memcpy(&bad[block + 4], &huge, 4);
  std::ofstream(Path("huge.pcd"), std::ios::binary) << bad;
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("huge.pcd")); }),
            Path("huge.pcd") + ": corrupt data: the compressed block unpacks to 4294901840 bytes, "
                               "the header's 3 points take 60");
  std::ofstream(Path("cut.pcd"), std::ios::binary) << bytes.substr(0, bytes.size() - 5);
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("cut.pcd")); }).find(Path("cut.pcd") + ": truncated or corrupt data"),
            0u);
}

// Fuzzing found a header whose SIZE (4222...2) made PCL's readHeader
// allocate 8 GB: the header's numbers are checked before PCL reads it.
TEST_F(CloudIo, FuzzFindingHeaderSizesOf8GbAreRefused) {
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text << "0 0 1 255 1\n";
    return Path(name);
  };
  EXPECT_EQ(ErrorOf([&] {
              LoadLabelledPcd(write("size.pcd", Header("x y z rgba label", "4 4 4222222222222 4 4", "F F F U U",
                                                       "1 1 1 1 1", 1, "binary_compressed")));
            }),
            Path("size.pcd") + ":4: SIZE: '4222222222222' is not a whole number below 2^32");
  EXPECT_EQ(ErrorOf([&] {
              LoadLabelledPcd(write("size3.pcd", Header("x y z rgba label", "4 4 3 4 4", "F F F U U",
                                                        "1 1 1 1 1", 1, "ascii")));
            }),
            Path("size3.pcd") + ":4: SIZE: 3 is not 1, 2, 4 or 8");
  const std::string many = write("many.pcd", Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1",
                                                    100000000, "binary"));
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(many); }),
            many + ": the header declares 100000000x1 points of 20 bytes, more than its " +
                std::to_string(fs::file_size(many)) + " bytes can hold");
}

// Fuzzing found a header from which PCL made so many points that its 32-bit
// width x height wrapped and its copy ran past the data (UBSan: a reference
// to a null point). The sizes PCL parsed are checked before it converts.
TEST_F(CloudIo, FuzzFindingWidthTimesHeightThatWraps) {
  const std::string bytes("# \x01""\x00""`\xb0""\x00""\x0b""\x81""%.PCD v0.7 - Point Cloud D,ata file format\x0a""VERSION 0.7\x0a""FIELDS x y z rgba label\x0a""SIZE 4 4 4 4 4\x0a""TYPE F F F U U\x0a""DATAT 1 1 1 1\xa0""9999999 4279505940NT 1 1 1 1 9999999 440 0\x0a""", 175);
  std::ofstream(Path("wraps.pcd"), std::ios::binary) << bytes;
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("wraps.pcd")); }),
            Path("wraps.pcd") + ": the header has no WIDTH line of one number");
  // A cloud of no point loads as an empty cloud (PCL is not asked to convert it).
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
    return Path(name);
  };
  EXPECT_EQ(LoadLabelledPcd(write("empty.pcd", Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1", 0,
                                                      "ascii")))->size(), 0u);
}

// Fuzzing found a header with a second SIZE line (PCL read it as "SIZET"):
// PCL laid the points out by one SIZE and typed the fields by the other,
// and copied past the end of its data (ASan: heap-buffer-overflow).
TEST_F(CloudIo, FuzzFindingSecondSizeLine) {
  std::string text = Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1", 1, "ascii");
  text.insert(text.find("COUNT"), "SIZET 1 1 1 1 1\n");
  std::ofstream(Path("two.pcd")) << text << "0 0 1 255 1\n";
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("two.pcd")); }), Path("two.pcd") + ":6: a second SIZE line");
}

// Fuzzing found a header with no DATA line and a POINTS of 4279505940, for
// which PCL's readHeader, reading to the end of the file, allocated 85 GB.
TEST_F(CloudIo, FuzzFindingHeaderWithoutData) {
  std::string text = Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1", 1, "ascii");
  text = text.substr(0, text.find("POINTS")) + "POINTS 4279505940\n0 0 1 255 1\n";
  std::ofstream(Path("nodata.pcd")) << text;
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("nodata.pcd")); }),
            Path("nodata.pcd") + ": not a PCD file (its header does not parse)");
  // ... and one with the POINTS line after its DATA line, which PCL reads too.
  std::string after = Header("x y z rgba label", "4 4 4 4 4", "F F F U U", "1 1 1 1 1", 1, "ascii");
  after += "# a comment\nPOINTS 4279505940\n0 0 1 255 1\n";
  std::ofstream(Path("after.pcd")) << after;
  EXPECT_EQ(ErrorOf([&] { LoadLabelledPcd(Path("after.pcd")); }),
            Path("after.pcd") + ":13: a POINTS line after the DATA line");
}

// A float "rgb" field has no alpha: the points are made opaque.
TEST_F(CloudIo, RgbFieldGivesOpaquePoints) {
  std::ofstream(Path("rgb.pcd")) << Header("x y z rgb label", "4 4 4 4 4", "F F F F U", "1 1 1 1 1", 1, "ascii")
                                 << "0.5 0.25 2 4.2e-39 1\n";
  const auto cloud = LoadLabelledPcd(Path("rgb.pcd"));
  EXPECT_EQ((*cloud)[0].a, 255);
}

class RgbdFrameIo : public CloudIo {
 protected:
  RgbdFramePaths Frame(const std::string& stem) {
    return {Path(stem + "_color.png"), Path(stem + "_depth.png"), Path(stem + "_intrinsics.yaml")};
  }
  void WriteGood(const std::string& stem) {
    RgbdFrame frame{cv::Mat(36, 64, CV_8UC3, cv::Scalar(1, 2, 3)),
                    cv::Mat(36, 64, CV_16UC1, cv::Scalar(777)),
                    CameraIntrinsics{45.5, 45.5, 32, 18, 0.001}};
    SaveRgbdFrame(Frame(stem), frame);
  }
};

TEST_F(RgbdFrameIo, RoundTrip) {
  WriteGood("f");
  const RgbdFrame frame = LoadRgbdFrame(Frame("f"));
  EXPECT_EQ(frame.bgr.at<cv::Vec3b>(5, 5), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(frame.depth.at<std::uint16_t>(5, 5), 777);
  EXPECT_EQ(frame.intrinsics.fx, 45.5);
}

TEST_F(RgbdFrameIo, BadFramesGiveOneClearLine) {
  WriteGood("f");
  // Depth of another size.
  cv::imwrite(Path("f_depth.png"), cv::Mat(18, 32, CV_16UC1, cv::Scalar(500)));
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("f")); }),
            Path("f_depth.png") + ": the depth image is 32x18 but the colour image " +
                Path("f_color.png") + " is 64x36");
  // An 8-bit colour image where the depth should be.
  cv::imwrite(Path("f_depth.png"), cv::Mat(36, 64, CV_8UC3, cv::Scalar(9, 9, 9)));
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("f")); }),
            Path("f_depth.png") +
                ": the depth image must be 16-bit single-channel, got 8-bit 3-channel");
  // A file that is not an image.
  WriteGood("g");
  std::ofstream(Path("g_color.png")) << "not a png";
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("g")); }),
            Path("g_color.png") + ": not an image (unknown format)");
  // A PNG cut short.
  WriteGood("h");
  fs::resize_file(Path("h_color.png"), 40);
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("h")); }),
            Path("h_color.png") + ": not a readable image (truncated or corrupt)");
  // Bad intrinsics.
  WriteGood("i");
  std::ofstream(Path("i_intrinsics.yaml")) << "fx: 455\nfy: -1\ncx: 32\ncy: 18\n";
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("i")); }),
            Path("i_intrinsics.yaml") + ":2: fy must be a finite number > 0, got -1");
  // Intrinsics must all be given (defaults for another resolution would skew
  // every point), and must fit the image.
  std::ofstream(Path("i_intrinsics.yaml")) << "fx: 45.5\nfy: 45.5\ncy: 18\n";
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("i")); }),
            Path("i_intrinsics.yaml") + ": missing field 'cx'");
  std::ofstream(Path("i_intrinsics.yaml")) << "fx: 910\nfy: 910\ncx: 640\ncy: 360\n";
  EXPECT_EQ(ErrorOf([&] { LoadRgbdFrame(Frame("i")); }),
            Path("i_intrinsics.yaml") + ": the principal point (640, 360) is outside the 64x36 image");
}

TEST_F(RgbdFrameIo, ListsInputsInNameOrder) {
  WriteGood("b");
  WriteGood("a");
  const auto inputs = ListReplayInputs(dir_.string());
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(inputs[0].name, "a");
  EXPECT_EQ(inputs[1].name, "b");
  EXPECT_FALSE(inputs[0].is_pcd);
  SaveLabelledPcd(Path("c.pcd"), ThreePoints(), PcdFormat::kBinary);
  EXPECT_EQ(ErrorOf([&] { ListReplayInputs(dir_.string()); }),
            dir_.string() + ": holds both .pcd files and RGB-D frames; give a folder of one kind");
  EXPECT_EQ(ListReplayInputs(Path("c.pcd")).size(), 1u);
}

}  // namespace
}  // namespace unveil
