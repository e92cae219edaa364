#include "lib/perception/pcd_file.h"

#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "lib/common/check.h"

namespace unveil {
namespace fs = std::filesystem;
namespace {

// PCL prints its own warnings; our errors say it in one line.
void SilencePcl() {
  static std::once_flag once;
  std::call_once(once, []() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

std::string FieldList(const pcl::PCLPointCloud2& header) {
  std::string names;
  for (const auto& f : header.fields) names += (names.empty() ? "" : " ") + f.name;
  return names;
}

bool HasField(const pcl::PCLPointCloud2& header, const std::string& name) {
  return std::any_of(header.fields.begin(), header.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == name; });
}

// "F 4", "U 1", ... as in a PCD header.
std::string PcdType(const pcl::PCLPointField& f) {
  using F = pcl::PCLPointField;
  switch (f.datatype) {
    case F::INT8: return "I 1";
    case F::UINT8: return "U 1";
    case F::INT16: return "I 2";
    case F::UINT16: return "U 2";
    case F::INT32: return "I 4";
    case F::UINT32: return "U 4";
    case F::FLOAT32: return "F 4";
    case F::FLOAT64: return "F 8";
    default: return "?";
  }
}

// PCL fills a field it cannot match with zeros, silently: check the types.
void CheckFieldTypes(const std::string& path, const pcl::PCLPointCloud2& header) {
  for (const auto& f : header.fields) {
    std::string expected;
    bool ok = true;
    if (f.name == "x" || f.name == "y" || f.name == "z") {
      ok = f.datatype == pcl::PCLPointField::FLOAT32;
      expected = "F 4";
    } else if (f.name == "label" || f.name == "rgba") {
      ok = f.datatype == pcl::PCLPointField::UINT32;
      expected = "U 4";
    } else if (f.name == "rgb") {
      ok = f.datatype == pcl::PCLPointField::FLOAT32 || f.datatype == pcl::PCLPointField::UINT32;
      expected = "F 4 or U 4";
    } else {
      continue;  // other fields are ignored
    }
    ok = ok && f.count <= 1;
    UNVEIL_THROW_UNLESS(ok, path << ": field '" << f.name << "' is " << PcdType(f) << " with count "
                                 << f.count << ", expected " << expected << " with count 1");
  }
}

// PCL reads what it can of short or garbled data: check the data ourselves.
void CheckData(const std::string& path, const pcl::PCLPointCloud2& header, int data_type,
               unsigned int data_index) {
  const std::size_t points = static_cast<std::size_t>(header.width) * header.height;
  if (data_type == 1) {  // binary: exactly points × point_step bytes
    std::size_t step = 0;
    for (const auto& f : header.fields) step += pcl::getFieldSize(f.datatype) * std::max<std::uint32_t>(1, f.count);
    const std::size_t size = fs::file_size(path);
    const std::size_t expected = data_index + points * step;
    UNVEIL_THROW_UNLESS(size >= expected, path << ": truncated or corrupt data (the header declares "
                                                << points << " points)");
    UNVEIL_THROW_UNLESS(size == expected, path << ": " << size - expected << " bytes after the "
                                                << points << " declared points");
  } else if (data_type == 0) {  // ASCII: one line per point, one value per field element
    std::size_t values = 0;
    for (const auto& f : header.fields) values += std::max<std::uint32_t>(1, f.count);
    std::ifstream in(path);
    std::string line;
    std::size_t line_number = 0, read = 0;
    while (line_number < data_index && std::getline(in, line)) {
      ++line_number;
      if (line.rfind("DATA", 0) == 0) break;
    }
    while (std::getline(in, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::istringstream tokens(line);
      std::string token;
      std::size_t count = 0;
      while (tokens >> token) {
        char* end = nullptr;
        std::strtod(token.c_str(), &end);
        UNVEIL_THROW_UNLESS(end != token.c_str() && *end == '\0',
                            path << ":" << line_number << ": '" << token << "' is not a number");
        ++count;
      }
      UNVEIL_THROW_UNLESS(count == values, path << ":" << line_number << ": expected " << values
                                                << " values, got " << count);
      ++read;
    }
    UNVEIL_THROW_UNLESS(read >= points, path << ": truncated data: " << read << " of the " << points
                                             << " declared points");
    UNVEIL_THROW_UNLESS(read == points, path << ": " << read - points << " points after the "
                                             << points << " declared ones");
  }
}

}  // namespace

LabelledCloudPtr LoadLabelledPcd(const std::string& path) {
  SilencePcl();
  UNVEIL_THROW_UNLESS(fs::is_regular_file(path), path << ": cannot open: no such file");
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  // PCL's readHeader accepts some garbage with no fields at all.
  UNVEIL_THROW_UNLESS(reader.readHeader(path, header, origin, orientation, version, data_type,
                                        data_index) == 0 &&
                          !header.fields.empty(),
                      path << ": not a PCD file (its header does not parse)");
  for (const char* name : {"x", "y", "z", "label"}) {
    UNVEIL_THROW_UNLESS(HasField(header, name), path << ": missing field '" << name
                                                     << "' (fields: " << FieldList(header) << ")");
  }
  UNVEIL_THROW_UNLESS(HasField(header, "rgb") || HasField(header, "rgba"),
                      path << ": missing field 'rgb' or 'rgba' (fields: " << FieldList(header) << ")");
  CheckFieldTypes(path, header);
  CheckData(path, header, data_type, data_index);
  auto cloud = std::make_shared<LabelledCloud>();
  int status = -1;
  try {
    status = reader.read(path, *cloud);
  } catch (const std::exception&) {
    status = -1;
  }
  const std::size_t expected = static_cast<std::size_t>(header.width) * header.height;
  UNVEIL_THROW_UNLESS(status == 0 && cloud->size() == expected,
                      path << ": truncated or corrupt data (the header declares " << expected
                           << " points)");
  // A float "rgb" field carries no alpha: make the points opaque.
  const bool opaque = !HasField(header, "rgba");
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    auto& p = (*cloud)[i];
    if (opaque) p.a = 255;
    UNVEIL_THROW_UNLESS(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
                        path << ": point " << i << " has a non-finite coordinate (" << p.x << ", "
                             << p.y << ", " << p.z << ")");
  }
  return cloud;
}

void SaveLabelledPcd(const std::string& path, const LabelledCloud& cloud, PcdFormat format) {
  SilencePcl();
  pcl::PCDWriter writer;
  int status = -1;
  try {
    status = writer.write(path, cloud, format == PcdFormat::kBinary);
  } catch (const std::exception&) {
    status = -1;
  }
  UNVEIL_THROW_UNLESS(status == 0, path << ": cannot write the PCD file");
}

}  // namespace unveil
