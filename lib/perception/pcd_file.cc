#include "lib/perception/pcd_file.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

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

// PCL's readHeader trusts the sizes a header declares and allocates their
// product before it reads the data (fuzzing found an 8 GB allocation from a
// SIZE of 4222...2 in a 267-byte file). The header's numbers are checked
// here first: SIZE 1, 2, 4 or 8, COUNT, WIDTH, HEIGHT and POINTS whole
// numbers below 2^32, and the data they declare no more than the file can
// hold (LZF unpacks to at most about 100 times its size; the other encodings
// take at least a byte per byte). WIDTH, HEIGHT, POINTS (= WIDTH x HEIGHT)
// and DATA must all be there, in the first 64 lines: PCL makes a cloud of no
// point of a header without them (fuzzing found one).
// The header line a first word starts, as PCL reads it (by its first
// letters: "DATAT" is a DATA line; COLUMNS is FIELDS), or "" for none.
std::string HeaderKey(const std::string& word) {
  for (const char* name : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT",
                           "POINTS", "DATA"}) {
    if (word.rfind(name, 0) == 0) return std::string(name) == "COLUMNS" ? "FIELDS" : name;
  }
  return "";
}

void CheckHeaderSizes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int line_number = 0;
  std::vector<unsigned long long> sizes, counts;
  std::optional<unsigned long long> width, height, points;
  std::set<std::string> seen;
  bool data = false;
  while (std::getline(in, line) && line_number < 64) {
    ++line_number;
    std::istringstream tokens(line);
    std::string key;
    tokens >> key;
    // PCL takes a line by its first letters ("DATAT" is a DATA line).
    key = HeaderKey(key);
    if (key == "DATA") {
      data = true;
      break;
    }
    // PCL takes the last of two such lines, and computes the layout from one
    // SIZE line and the fields' types from another (fuzzing found it).
    if (key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT" || key == "WIDTH" || key == "HEIGHT" ||
        key == "POINTS") {
      UNVEIL_THROW_UNLESS(seen.insert(key).second, path << ":" << line_number << ": a second " << key << " line");
    }
    if (key != "SIZE" && key != "COUNT" && key != "WIDTH" && key != "HEIGHT" && key != "POINTS") continue;
    std::vector<unsigned long long> values;
    std::string token;
    while (tokens >> token) {
      const bool digits = !token.empty() && token.size() <= 10 &&
                          token.find_first_not_of("0123456789") == std::string::npos;
      const unsigned long long value = digits ? std::stoull(token) : 0;
      UNVEIL_THROW_UNLESS(digits && value <= std::numeric_limits<std::uint32_t>::max(),
                          path << ":" << line_number << ": " << key << ": '" << token
                               << "' is not a whole number below 2^32");
      UNVEIL_THROW_UNLESS(key != "SIZE" || value == 1 || value == 2 || value == 4 || value == 8,
                          path << ":" << line_number << ": SIZE: " << value << " is not 1, 2, 4 or 8");
      values.push_back(value);
    }
    if (key == "SIZE") sizes = values;
    if (key == "COUNT") counts = values;
    if (key == "WIDTH" && values.size() == 1) width = values[0];
    if (key == "HEIGHT" && values.size() == 1) height = values[0];
    if (key == "POINTS" && values.size() == 1) points = values[0];
  }
  // (PCL reads a header without one to the end of the file, and allocates
  // for its POINTS all the same: fuzzing found 85 GB.)
  UNVEIL_THROW_UNLESS(data, path << ": not a PCD file (its header does not parse)");
  // PCL goes on reading header lines after DATA, up to the first line that
  // is none (fuzzing found a POINTS line of 4279505940 there: 85 GB).
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream tokens(line);
    std::string word;
    if (!(tokens >> word) || word[0] == '#') continue;
    UNVEIL_THROW_UNLESS(HeaderKey(word).empty(), path << ":" << line_number << ": a " << HeaderKey(word)
                                                      << " line after the DATA line");
    break;
  }
  for (const auto& [key, value] : {std::pair{"WIDTH", width}, std::pair{"HEIGHT", height}, std::pair{"POINTS", points}}) {
    UNVEIL_THROW_UNLESS(value.has_value(), path << ": the header has no " << key << " line of one number");
  }
  UNVEIL_THROW_UNLESS(*points == *width * *height, path << ": the header declares POINTS " << *points << ", not WIDTH x HEIGHT = "
                                                        << *width << " x " << *height);
  long double step = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    step += static_cast<long double>(sizes[i]) * static_cast<long double>(i < counts.size() ? std::max(1ULL, counts[i]) : 1ULL);
  }
  const long double bytes = step * static_cast<long double>(*width) * static_cast<long double>(*height);
  const auto file = static_cast<long double>(fs::file_size(path));
  UNVEIL_THROW_UNLESS(bytes <= 100.0L * file,
                      path << ": the header declares " << *width << "x" << *height << " points of "
                           << static_cast<double>(step) << " bytes, more than its " << fs::file_size(path)
                           << " bytes can hold");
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
  // The layout PCL copies by: each field where the ones before it end, the
  // point as long as its fields (a type whose SIZE disagrees would be copied
  // past the end of the data).
  std::size_t offset = 0;
  for (const auto& f : header.fields) {
    UNVEIL_THROW_UNLESS(pcl::getFieldSize(f.datatype) > 0 && f.offset == offset,
                        path << ": field '" << f.name << "' has no valid SIZE and TYPE");
    offset += pcl::getFieldSize(f.datatype) * std::max<std::uint32_t>(1, f.count);
  }
  UNVEIL_THROW_UNLESS(offset == header.point_step, path << ": the fields take " << offset << " bytes, the point "
                                                        << header.point_step);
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
  std::size_t step = 0;
  for (const auto& f : header.fields) step += pcl::getFieldSize(f.datatype) * std::max<std::uint32_t>(1, f.count);
  // (No file of 4 GB of points is a cloud of one camera frame.)
  UNVEIL_THROW_UNLESS(points <= std::numeric_limits<std::uint32_t>::max() / std::max<std::size_t>(step, 1),
                      path << ": the header declares " << points << " points of " << step
                           << " bytes: over 4 GB");
  if (data_type == 2) {
    // binary_compressed: the compressed and uncompressed sizes (uint32, the
    // machine's order, as PCL writes them), then the LZF data. PCL allocates
    // the uncompressed size it reads before it looks further (fuzzing found
    // a 4 GB allocation from a 267-byte file): it must be the header's
    // points × point_step, and the compressed data must be in the file.
    const std::size_t size = fs::file_size(path);
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(data_index));
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    UNVEIL_THROW_UNLESS(in.good() && data_index + sizeof(sizes) <= size,
                        path << ": truncated or corrupt data (no compressed block after the header)");
    UNVEIL_THROW_UNLESS(sizes[1] == points * step,
                        path << ": corrupt data: the compressed block unpacks to " << sizes[1]
                             << " bytes, the header's " << points << " points take " << points * step);
    UNVEIL_THROW_UNLESS(sizes[0] <= size - data_index - sizeof(sizes),
                        path << ": truncated or corrupt data (the compressed block of " << sizes[0]
                             << " bytes is longer than the file)");
  } else if (data_type == 1) {  // binary: exactly points × point_step bytes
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
  CheckHeaderSizes(path);
  // PCL's readHeader accepts some garbage with no fields at all, and throws
  // for other garbage (a DATA line without its space: found by fuzzing).
  int header_status = -1;
  try {
    header_status = reader.readHeader(path, header, origin, orientation, version, data_type, data_index);
  } catch (const std::exception&) {
    header_status = -1;
  }
  UNVEIL_THROW_UNLESS(header_status == 0 && !header.fields.empty(),
                      path << ": not a PCD file (its header does not parse)");
  // The sizes PCL made of the header, whatever lines it took them from:
  // its conversion to points multiplies width by height in 32 bits and
  // copies point by point from there (fuzzing found a header it read as
  // 9999999 x 440 points: the product wraps, the copy runs past the data),
  // and takes the address of the first point of an empty cloud.
  const unsigned long long declared = static_cast<unsigned long long>(header.width) * header.height;
  UNVEIL_THROW_UNLESS(declared <= std::numeric_limits<std::uint32_t>::max() &&
                          static_cast<long double>(declared) * header.point_step <=
                              100.0L * static_cast<long double>(fs::file_size(path)),
                      path << ": the header declares " << header.width << "x" << header.height << " points of "
                           << header.point_step << " bytes, more than its " << fs::file_size(path)
                           << " bytes can hold");
  for (const char* name : {"x", "y", "z", "label"}) {
    UNVEIL_THROW_UNLESS(HasField(header, name), path << ": missing field '" << name
                                                     << "' (fields: " << FieldList(header) << ")");
  }
  UNVEIL_THROW_UNLESS(HasField(header, "rgb") || HasField(header, "rgba"),
                      path << ": missing field 'rgb' or 'rgba' (fields: " << FieldList(header) << ")");
  CheckFieldTypes(path, header);
  CheckData(path, header, data_type, data_index);
  auto cloud = std::make_shared<LabelledCloud>();
  if (declared == 0) return cloud;  // a frame in which nothing was seen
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
