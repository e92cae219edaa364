#include "lib/perception/segmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include <Eigen/Cholesky>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "lib/common/check.h"
#include "lib/common/yaml_fields.h"
#include "lib/common/yaml_reader.h"

namespace unveil {
namespace {

constexpr std::size_t kMaxComponents = 64;

// A mixture ready to evaluate: each component's log(weight / Σ weights) −
// ½·log det(2πΣ), its mean, and Σ⁻¹.
struct PreparedMixture {
  struct Component {
    double log_scale;
    Eigen::Vector3d mean;
    Eigen::Matrix3d inverse;
  };
  std::vector<Component> components;

  explicit PreparedMixture(const std::vector<GaussianComponent>& mixture) {
    double total = 0.0;
    for (const auto& c : mixture) total += c.weight;
    for (const auto& c : mixture) {
      const Eigen::LLT<Eigen::Matrix3d> llt(c.covariance);
      const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      components.push_back({std::log(c.weight / total) - 0.5 * (3.0 * std::log(2.0 * M_PI) + log_det), c.mean,
                            llt.solve(Eigen::Matrix3d::Identity())});
    }
  }
  double LogDensity(const Eigen::Vector3d& x) const {
    // log Σ exp(t_k), by the largest term.
    double terms[kMaxComponents];
    double best = -std::numeric_limits<double>::infinity();
    const std::size_t n = components.size();  // <= kMaxComponents (ValidateMixture)
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d d = x - components[k].mean;
      terms[k] = components[k].log_scale - 0.5 * d.dot(components[k].inverse * d);
      best = std::max(best, terms[k]);
    }
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) sum += std::exp(terms[k] - best);
    return best + std::log(sum);
  }
};

void ValidateMixture(const std::vector<GaussianComponent>& mixture, const char* name) {
  UNVEIL_THROW_UNLESS(!mixture.empty() && mixture.size() <= kMaxComponents,
                      "gmm " << name << " must have 1 to " << kMaxComponents << " components, got "
                             << mixture.size());
  // Bounds that keep every log density finite: weights of a finite sum,
  // means near the colour space (8-bit Lab is 0..255), variances <= 1e8.
  for (std::size_t k = 0; k < mixture.size(); ++k) {
    const GaussianComponent& c = mixture[k];
    UNVEIL_THROW_UNLESS(std::isfinite(c.weight) && c.weight > 0.0 && c.weight <= 1e6,
                        "gmm " << name << "[" << k << "] weight must be in (0, 1e6], got " << c.weight);
    UNVEIL_THROW_UNLESS(c.mean.allFinite() && c.mean.cwiseAbs().maxCoeff() <= 1e4,
                        "gmm " << name << "[" << k << "] mean must be within 1e4 of 0, got " << c.mean.transpose());
    const Eigen::Matrix3d& s = c.covariance;
    const bool symmetric = s.allFinite() && s.cwiseAbs().maxCoeff() <= 1e8 &&
                           (s - s.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * s.cwiseAbs().maxCoeff();
    UNVEIL_THROW_UNLESS(symmetric && Eigen::LLT<Eigen::Matrix3d>(s).info() == Eigen::Success &&
                            s.diagonal().minCoeff() > 1e-6,
                        "gmm " << name << "[" << k
                               << "] covariance must be symmetric positive definite (variances in (1e-6, 1e8]), got ["
                               << s(0, 0) << ", " << s(0, 1) << ", " << s(0, 2) << ", " << s(1, 1) << ", "
                               << s(1, 2) << ", " << s(2, 2) << "]");
  }
}

std::vector<GaussianComponent> ReadMixture(const YAML::Node& node, const YamlReader& reader,
                                           const std::string& where) {
  UNVEIL_THROW_UNLESS(node.IsSequence(), reader.At(node) << ": " << where << ": expected a list of components");
  std::vector<GaussianComponent> mixture;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node c = node[k];
    const std::string at = where + "[" + std::to_string(k) + "]";
    reader.OnlyKeys(c, {"weight", "mean", "covariance"}, at);
    GaussianComponent g;
    g.weight = reader.Number(reader.Required(c, "weight", at), at + ": weight");
    g.mean = reader.Vector<3>(reader.Required(c, "mean", at), at + ": mean");
    const Eigen::Matrix<double, 6, 1> s = reader.Vector<6>(reader.Required(c, "covariance", at), at + ": covariance");
    g.covariance << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
    mixture.push_back(g);
  }
  return mixture;
}

void WriteMixture(std::ostream& out, const char* name, const std::vector<GaussianComponent>& mixture) {
  out << "  " << name << ":  # weight, mean [L, a, b], covariance [LL, La, Lb, aa, ab, bb] (OpenCV 8-bit Lab)\n";
  for (const auto& c : mixture) {
    const Eigen::Matrix3d& s = c.covariance;
    out << "    - {weight: " << YamlNumber(c.weight) << ", mean: [" << YamlNumber(c.mean[0]) << ", "
        << YamlNumber(c.mean[1]) << ", " << YamlNumber(c.mean[2]) << "], covariance: [" << YamlNumber(s(0, 0)) << ", "
        << YamlNumber(s(0, 1)) << ", " << YamlNumber(s(0, 2)) << ", " << YamlNumber(s(1, 1)) << ", "
        << YamlNumber(s(1, 2)) << ", " << YamlNumber(s(2, 2)) << "]}\n";
  }
}

// `gmm` as a block of the file: read over what is there, written whole.
YamlBlock GmmBlock(ColourGmm* gmm) {
  YamlBlock block;
  block.read = [gmm](const YAML::Node& node, const std::string& path) {
    const YamlReader reader{path};
    reader.OnlyKeys(node, {"log_ratio_min", "object", "other"}, "gmm");
    gmm->log_ratio_min = reader.Number(node, "log_ratio_min", "gmm", gmm->log_ratio_min);
    for (const std::string name : {"object", "other"}) {
      const YAML::Node list = node[name];
      if (!list.IsDefined()) continue;
      std::vector<GaussianComponent>& mixture = name == "object" ? gmm->object : gmm->other;
      mixture = ReadMixture(list, reader, "gmm: " + name);
      try {  // checked here, so that the error carries the list's line
        ValidateMixture(mixture, name.c_str());
      } catch (const InputError& e) {
        RethrowWithContext(e, reader.At(list) + ": ");
      }
    }
  };
  block.write = [gmm](std::ostream& out) {
    out << "  log_ratio_min: " << YamlNumber(gmm->log_ratio_min) << '\n';
    WriteMixture(out, "object", gmm->object);
    WriteMixture(out, "other", gmm->other);
  };
  return block;
}

std::vector<YamlField> Fields(SegmentationParams* p, const YamlBlock* gmm, bool all) {
  std::vector<YamlField> fields{{"model", &p->model}};
  if (all || p->model == "hsv") {
    fields.insert(fields.end(), {{"hue_low_max", &p->hue_low_max},       {"hue_high_min", &p->hue_high_min},
                                 {"saturation_min", &p->saturation_min}, {"saturation_max", &p->saturation_max},
                                 {"value_min", &p->value_min},           {"value_max", &p->value_max}});
  }
  fields.insert(fields.end(), {{"open_kernel", &p->open_kernel},
                               {"close_kernel", &p->close_kernel},
                               {"min_blob_area", &p->min_blob_area}});
  if (all || p->model == "gmm") fields.push_back({"gmm", gmm});
  return fields;
}

void Morph(int operation, int size, cv::Mat* mask) {
  if (size <= 1) return;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
  cv::morphologyEx(*mask, *mask, operation, kernel);
}

}  // namespace

void ColourGmm::Validate() const {
  ValidateMixture(object, "object");
  ValidateMixture(other, "other");
  UNVEIL_THROW_UNLESS(std::isfinite(log_ratio_min), "gmm log_ratio_min must be finite, got " << log_ratio_min);
}

double ColourGmm::LogRatio(const Eigen::Vector3d& lab) const {
  Validate();
  return PreparedMixture(object).LogDensity(lab) - PreparedMixture(other).LogDensity(lab);
}

void SegmentationParams::Validate() const {
  UNVEIL_THROW_UNLESS(model == "hsv" || model == "gmm", "model must be hsv or gmm, got '" << model << "'");
  UNVEIL_THROW_UNLESS(hue_low_max >= 0 && hue_low_max < 90,
                      "hue_low_max must be in [0, 90), got " << hue_low_max);
  UNVEIL_THROW_UNLESS(hue_high_min >= 90 && hue_high_min <= 180,
                      "hue_high_min must be in [90, 180] (180: no second band), got "
                          << hue_high_min);
  UNVEIL_THROW_UNLESS(saturation_min >= 0 && saturation_min <= 255,
                      "saturation_min must be in [0, 255], got " << saturation_min);
  UNVEIL_THROW_UNLESS(saturation_max >= saturation_min && saturation_max <= 255,
                      "saturation_max must be in [saturation_min (" << saturation_min << "), 255], got "
                                                                    << saturation_max);
  UNVEIL_THROW_UNLESS(value_min >= 0 && value_min <= 255,
                      "value_min must be in [0, 255], got " << value_min);
  UNVEIL_THROW_UNLESS(value_max >= value_min && value_max <= 255,
                      "value_max must be in [value_min (" << value_min << "), 255], got " << value_max);
  UNVEIL_THROW_UNLESS(open_kernel >= 1 && open_kernel % 2 == 1 && open_kernel <= 31,
                      "open_kernel must be odd in [1, 31], got " << open_kernel);
  UNVEIL_THROW_UNLESS(close_kernel >= 1 && close_kernel % 2 == 1 && close_kernel <= 31,
                      "close_kernel must be odd in [1, 31], got " << close_kernel);
  UNVEIL_THROW_UNLESS(min_blob_area >= 0, "min_blob_area must be >= 0, got " << min_blob_area);
  if (model == "gmm") gmm.Validate();
}

SegmentationParams LoadSegmentationParams(const std::string& path, const SegmentationParams& base,
                                          DepthCleaning* cleaning) {
  SegmentationParams p = base;
  DepthCleaning c = cleaning != nullptr ? *cleaning : DepthCleaning();
  const YamlBlock gmm = GmmBlock(&p.gmm);
  std::vector<YamlField> fields = Fields(&p, &gmm, true);
  for (const YamlField& f : DepthCleaningFields(&c)) fields.push_back(f);
  // The mixtures are checked when the model is known (the end of the file).
  // As each field is read: each on its own (a maximum may come before its
  // minimum); the pairs, and the mixtures, at the end.
  ReadYamlFields(path, fields, [&p, &c]() {
    SegmentationParams flat = p;
    flat.model = flat.model == "gmm" ? "hsv" : flat.model;
    flat.saturation_min = std::min(flat.saturation_min, flat.saturation_max);
    flat.value_min = std::min(flat.value_min, flat.value_max);
    flat.Validate();
    c.Validate();
  });
  try {
    p.Validate();
  } catch (const InputError& e) {
    RethrowWithContext(e, path + ": ");
  }
  if (cleaning != nullptr) *cleaning = c;
  return p;
}

void SaveSegmentationParams(const std::string& path, const SegmentationParams& params,
                            const DepthCleaning* cleaning) {
  params.Validate();
  SegmentationParams copy = params;
  DepthCleaning c = cleaning != nullptr ? *cleaning : DepthCleaning();
  c.Validate();
  const YamlBlock gmm = GmmBlock(&copy.gmm);
  std::vector<YamlField> fields = Fields(&copy, &gmm, false);
  if (cleaning != nullptr) {
    for (const YamlField& f : DepthCleaningFields(&c)) fields.push_back(f);
  }
  WriteYamlFields(path, fields);
}

const std::vector<Eigen::Vector3f>& ColourCellLab() {
  static const std::vector<Eigen::Vector3f> lab = [] {
    // Each cell's centre (4·i + 1.5 of 255) through OpenCV's float
    // conversion (L in 0..100, a and b about ±127), then to the 8-bit scale.
    cv::Mat centres(64 * 64, 64, CV_32FC3);
    for (int cell = 0; cell < kColourCells; ++cell) {
      const int b = cell >> 12, g = (cell >> 6) & 63, r = cell & 63;
      centres.at<cv::Vec3f>(cell / 64, cell % 64) =
          cv::Vec3f((4 * b + 1.5f) / 255.0f, (4 * g + 1.5f) / 255.0f, (4 * r + 1.5f) / 255.0f);
    }
    cv::Mat converted;
    cv::cvtColor(centres, converted, cv::COLOR_BGR2Lab);
    std::vector<Eigen::Vector3f> out(kColourCells);
    for (int cell = 0; cell < kColourCells; ++cell) {
      const cv::Vec3f v = converted.at<cv::Vec3f>(cell / 64, cell % 64);
      out[static_cast<std::size_t>(cell)] = Eigen::Vector3f(v[0] * 255.0f / 100.0f, v[1] + 128.0f, v[2] + 128.0f);
    }
    return out;
  }();
  return lab;
}

std::vector<float> ColourCellLogRatios(const ColourGmm& gmm) {
  gmm.Validate();
  const PreparedMixture object(gmm.object), other(gmm.other);
  const std::vector<Eigen::Vector3f>& lab = ColourCellLab();
  std::vector<float> ratio(kColourCells);
  for (int cell = 0; cell < kColourCells; ++cell) {
    const Eigen::Vector3d x = lab[static_cast<std::size_t>(cell)].cast<double>();
    ratio[static_cast<std::size_t>(cell)] = static_cast<float>(object.LogDensity(x) - other.LogDensity(x));
  }
  return ratio;
}

cv::Mat ClassifyColours(const cv::Mat& bgr, const SegmentationParams& params) {
  UNVEIL_THROW_UNLESS(!bgr.empty() && bgr.type() == CV_8UC3,
                      "the colour image must be 8-bit BGR (CV_8UC3), got type "
                          << bgr.type() << " of " << bgr.cols << "x" << bgr.rows);
  params.Validate();
  cv::Mat mask;
  if (params.model == "gmm") {
    const std::vector<float> ratio = ColourCellLogRatios(params.gmm);
    const float threshold = static_cast<float>(params.gmm.log_ratio_min);
    mask.create(bgr.size(), CV_8UC1);
    for (int r = 0; r < bgr.rows; ++r) {
      const cv::Vec3b* pixel = bgr.ptr<cv::Vec3b>(r);
      std::uint8_t* m = mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < bgr.cols; ++c) {
        m[c] = ratio[static_cast<std::size_t>(ColourCell(pixel[c][0], pixel[c][1], pixel[c][2]))] >= threshold ? 255 : 0;
      }
    }
    return mask;
  }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int s0 = params.saturation_min, v0 = params.value_min;
  const int s1 = params.saturation_max, v1 = params.value_max;
  cv::Mat high;
  cv::inRange(hsv, cv::Scalar(0, s0, v0), cv::Scalar(params.hue_low_max, s1, v1), mask);
  if (params.hue_high_min <= 179) {
    cv::inRange(hsv, cv::Scalar(params.hue_high_min, s0, v0), cv::Scalar(179, s1, v1), high);
    mask |= high;
  }
  return mask;
}

namespace {

// The colour model's verdict on every 8-bit BGR colour, index (b << 16 | g <<
// 8 | r): 16 MB, built once per colour model. hsv: by ClassifyColours itself
// on a 4096x4096 image holding each colour once (so the two agree exactly),
// about 0.1 s. gmm: from the 64^3 cell log ratios. Per frame a lookup then
// replaces the conversion and the thresholds (unveil-perception-benchmark).
std::shared_ptr<const cv::Mat> ColourTable(const SegmentationParams& params) {
  std::ostringstream key_stream;
  key_stream << std::setprecision(17) << params.model;
  if (params.model == "gmm") {
    key_stream << ' ' << params.gmm.log_ratio_min;
    for (const auto* mixture : {&params.gmm.object, &params.gmm.other}) {
      key_stream << " |";
      for (const auto& c : *mixture) {
        key_stream << ' ' << c.weight;
        for (int i = 0; i < 3; ++i) key_stream << ' ' << c.mean[i];
        for (int i = 0; i < 9; ++i) key_stream << ' ' << c.covariance(i);
      }
    }
  } else {
    key_stream << ' ' << params.hue_low_max << ' ' << params.hue_high_min << ' ' << params.saturation_min << ' '
               << params.saturation_max << ' ' << params.value_min << ' ' << params.value_max;
  }
  const std::string key = key_stream.str();
  static std::mutex mutex;
  // The most recently used first; at most 4 tables (64 MB) are kept, so a
  // sweep over thresholds does not grow without bound.
  static std::vector<std::pair<std::string, std::shared_ptr<const cv::Mat>>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto found = std::find_if(cache.begin(), cache.end(), [&](const auto& e) { return e.first == key; });
  if (found != cache.end()) {
    std::rotate(cache.begin(), found, found + 1);  // move to the front
    return cache.front().second;
  }
  cv::Mat table(4096, 4096, CV_8UC1);
  if (params.model == "gmm") {
    const std::vector<float> ratio = ColourCellLogRatios(params.gmm);
    const float threshold = static_cast<float>(params.gmm.log_ratio_min);
    std::uint8_t* out = table.ptr<std::uint8_t>(0);
    for (std::uint32_t i = 0; i < (1u << 24); ++i) {
      out[i] = ratio[static_cast<std::size_t>(ColourCell(static_cast<int>(i >> 16), static_cast<int>((i >> 8) & 255),
                                                         static_cast<int>(i & 255)))] >= threshold
                   ? 255
                   : 0;
    }
  } else {
    cv::Mat all(4096, 4096, CV_8UC3);
    for (int row = 0; row < 4096; ++row) {
      cv::Vec3b* pixel = all.ptr<cv::Vec3b>(row);
      for (int col = 0; col < 4096; ++col) {
        const std::uint32_t i = static_cast<std::uint32_t>(row) * 4096u + static_cast<std::uint32_t>(col);
        pixel[col] = cv::Vec3b(static_cast<std::uint8_t>(i >> 16), static_cast<std::uint8_t>(i >> 8),
                               static_cast<std::uint8_t>(i));
      }
    }
    table = ClassifyColours(all, params);
  }
  cache.insert(cache.begin(), {key, std::make_shared<const cv::Mat>(table)});
  if (cache.size() > 4) cache.pop_back();
  return cache.front().second;
}

}  // namespace

cv::Mat Segment(const cv::Mat& bgr, const SegmentationParams& params) {
  UNVEIL_THROW_UNLESS(!bgr.empty() && bgr.type() == CV_8UC3,
                      "the colour image must be 8-bit BGR (CV_8UC3), got type "
                          << bgr.type() << " of " << bgr.cols << "x" << bgr.rows);
  params.Validate();
  const std::shared_ptr<const cv::Mat> table = ColourTable(params);
  const std::uint8_t* lookup = table->ptr<std::uint8_t>(0);  // continuous, 2^24 bytes
  cv::Mat mask(bgr.size(), CV_8UC1);
  for (int r = 0; r < bgr.rows; ++r) {
    const cv::Vec3b* pixel = bgr.ptr<cv::Vec3b>(r);
    std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < bgr.cols; ++c) {
      m[c] = lookup[(static_cast<std::uint32_t>(pixel[c][0]) << 16) |
                    (static_cast<std::uint32_t>(pixel[c][1]) << 8) | pixel[c][2]];
    }
  }
  Morph(cv::MORPH_OPEN, params.open_kernel, &mask);
  Morph(cv::MORPH_CLOSE, params.close_kernel, &mask);
  if (params.min_blob_area > 1) {
    // Connected components only inside the bounding box of the labelled
    // pixels: the OOI is small in the frame, and labelling the whole
    // 1280x720 image took 5 ms of the stage's 8 (unveil-perception-benchmark).
    const cv::Rect box = cv::boundingRect(mask);
    if (box.area() > 0) {
      cv::Mat roi = mask(box);
      cv::Mat labels, stats, centroids;
      const int count = cv::connectedComponentsWithStats(roi, labels, stats, centroids, 8, CV_32S);
      std::vector<std::uint8_t> keep(static_cast<std::size_t>(count), 0);
      bool all_kept = true;
      for (int c = 1; c < count; ++c) {
        keep[static_cast<std::size_t>(c)] =
            stats.at<int>(c, cv::CC_STAT_AREA) >= params.min_blob_area ? 255 : 0;
        all_kept = all_kept && keep[static_cast<std::size_t>(c)] != 0;
      }
      for (int r = 0; r < roi.rows && !all_kept; ++r) {
        const int* label = labels.ptr<int>(r);
        std::uint8_t* m = roi.ptr<std::uint8_t>(r);
        for (int c = 0; c < roi.cols; ++c) m[c] = keep[static_cast<std::size_t>(label[c])];
      }
    }
  }
  return mask;
}

}  // namespace unveil
