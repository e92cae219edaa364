#include "lib/perception/segmentation_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

#include <Eigen/Cholesky>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"

namespace unveil {
namespace {

constexpr std::uint8_t kObject = 255, kOther = 0;

double FBetaOf(double tp, double fp, double fn, double beta) {
  const double b2 = beta * beta;
  const double denominator = (1.0 + b2) * tp + b2 * fn + fp;
  return denominator > 0.0 ? (1.0 + b2) * tp / denominator : 0.0;
}

// Pixel counts of one class over hue x saturation x value, as a summed-volume
// table: Sum(h0, h1, s0, s1, v0, v1) counts the pixels in that box (bounds
// inclusive) in 8 lookups.
class HsvCounts {
 public:
  HsvCounts() : table_(static_cast<std::size_t>(kH) * kS * kV, 0) {}
  void Add(int h, int s, int v) { ++At(h + 1, s + 1, v + 1); }
  void Integrate() {
    for (int h = 1; h < kH; ++h)
      for (int s = 1; s < kS; ++s)
        for (int v = 1; v < kV; ++v)
          At(h, s, v) += At(h - 1, s, v) + At(h, s - 1, v) + At(h, s, v - 1) - At(h - 1, s - 1, v) -
                         At(h - 1, s, v - 1) - At(h, s - 1, v - 1) + At(h - 1, s - 1, v - 1);
  }
  std::int64_t Sum(int h0, int h1, int s0, int s1, int v0, int v1) const {
    if (h1 < h0 || s1 < s0 || v1 < v0) return 0;
    ++h1, ++s1, ++v1;  // to the table's padded indices; the lower bounds stay (exclusive)
    return At(h1, s1, v1) - At(h0, s1, v1) - At(h1, s0, v1) - At(h1, s1, v0) + At(h0, s0, v1) + At(h0, s1, v0) +
           At(h1, s0, v0) - At(h0, s0, v0);
  }

 private:
  static constexpr int kH = 181, kS = 257, kV = 257;  // one row of zeros before each axis
  std::int64_t& At(int h, int s, int v) { return table_[(static_cast<std::size_t>(h) * kS + s) * kV + v]; }
  std::int64_t At(int h, int s, int v) const { return table_[(static_cast<std::size_t>(h) * kS + s) * kV + v]; }
  std::vector<std::int64_t> table_;
};

struct HsvBox {
  std::array<int, 6> x;  // hue_low_max, hue_high_min, s0, s1, v0, v1
};

std::int64_t CountIn(const HsvCounts& counts, const HsvBox& b) {
  const auto& x = b.x;
  return counts.Sum(0, x[0], x[2], x[3], x[4], x[5]) + counts.Sum(x[1], 179, x[2], x[3], x[4], x[5]);
}

SegmentationParams FitHsv(const std::vector<LabelledImage>& images, double beta, const SegmentationParams& base,
                          SegmentationFitReport* report) {
  auto object = std::make_unique<HsvCounts>(), other = std::make_unique<HsvCounts>();
  for (const LabelledImage& image : images) {
    cv::Mat hsv;
    cv::cvtColor(image.bgr, hsv, cv::COLOR_BGR2HSV);
    for (int r = 0; r < hsv.rows; ++r) {
      const cv::Vec3b* p = hsv.ptr<cv::Vec3b>(r);
      const std::uint8_t* m = image.mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < hsv.cols; ++c) {
        if (m[c] == kObject) object->Add(p[c][0], p[c][1], p[c][2]);
        if (m[c] == kOther) other->Add(p[c][0], p[c][1], p[c][2]);
      }
    }
  }
  object->Integrate();
  other->Integrate();
  const std::int64_t total_object = object->Sum(0, 179, 0, 255, 0, 255);
  auto score = [&](const HsvBox& b) {
    const double tp = static_cast<double>(CountIn(*object, b));
    return FBetaOf(tp, static_cast<double>(CountIn(*other, b)), static_cast<double>(total_object) - tp, beta);
  };
  // Coordinate descent: each threshold in turn over its whole range, the
  // others held, until a sweep changes nothing; from the base and 24 starts (two hue
  // widths x three saturation minima x two value minima x two hue-band
  // layouts), the best end kept. Ranges: hue_low_max [0, 89], hue_high_min
  // [90, 180] (180: no band), min <= max for saturation and value.
  const std::array<int, 6> lo{0, 90, 0, 0, 0, 0}, hi{89, 180, 255, 255, 255, 255};
  HsvBox best{{base.hue_low_max, base.hue_high_min, base.saturation_min, base.saturation_max, base.value_min,
               base.value_max}};
  double best_score = score(best);
  std::vector<HsvBox> starts{best};
  for (int width : {10, 25})
    for (int s0 : {30, 80, 140})
      for (int v0 : {30, 100})
        for (bool both : {true, false})
          starts.push_back({{both ? width : 0, both ? 180 - width : 180 - 2 * width, s0, 255, v0, 255}});
  for (HsvBox x : starts) {
    double current = score(x);
    for (bool changed = true; changed;) {
      changed = false;
      for (int i = 0; i < 6; ++i) {
        // min <= max for the saturation (2, 3) and value (4, 5) pairs.
        const int from = i == 3 || i == 5 ? x.x[i - 1] : lo[i];
        const int to = i == 2 || i == 4 ? x.x[i + 1] : hi[i];
        for (int value = from; value <= to; ++value) {
          HsvBox y = x;
          y.x[i] = value;
          const double s = score(y);
          if (s > current) {
            current = s;
            x = y;
            changed = true;
          }
        }
      }
    }
    if (current > best_score) {
      best_score = current;
      best = x;
    }
  }
  SegmentationParams p = base;
  p.model = "hsv";
  p.hue_low_max = best.x[0];
  p.hue_high_min = best.x[1];
  p.saturation_min = best.x[2];
  p.saturation_max = best.x[3];
  p.value_min = best.x[4];
  p.value_max = best.x[5];
  if (report != nullptr) {
    report->objective = best_score;
    report->object_pixels = total_object;
    report->other_pixels = other->Sum(0, 179, 0, 255, 0, 255);
  }
  return p;
}

// The count of each class's pixels in each colour cell.
struct CellCounts {
  std::vector<std::int64_t> object = std::vector<std::int64_t>(kColourCells, 0);
  std::vector<std::int64_t> other = std::vector<std::int64_t>(kColourCells, 0);
};

CellCounts CountCells(const std::vector<LabelledImage>& images) {
  CellCounts counts;
  for (const LabelledImage& image : images) {
    for (int r = 0; r < image.bgr.rows; ++r) {
      const cv::Vec3b* p = image.bgr.ptr<cv::Vec3b>(r);
      const std::uint8_t* m = image.mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < image.bgr.cols; ++c) {
        const std::size_t cell = static_cast<std::size_t>(ColourCell(p[c][0], p[c][1], p[c][2]));
        if (m[c] == kObject) ++counts.object[cell];
        if (m[c] == kOther) ++counts.other[cell];
      }
    }
  }
  return counts;
}

// Points with weights: the occupied colour cells (Lab), weighted by their pixel counts.
struct WeightedPoints {
  std::vector<Eigen::Vector3d> x;
  std::vector<double> w;
  double total{0.0};
  std::size_t size() const { return x.size(); }
};

// Index i with probability weights[i] / their sum.
std::size_t Draw(const std::vector<double>& weights, std::mt19937_64* rng) {
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  double target = std::uniform_real_distribution<double>(0.0, sum)(*rng);
  for (std::size_t i = 0; i < weights.size(); ++i) {
    target -= weights[i];
    if (target <= 0.0) return i;
  }
  return weights.size() - 1;
}

// k-means++ (each next centre drawn with probability weight x squared
// distance to the nearest centre so far), then 10 Lloyd iterations: the
// nearest centre of each point.
std::vector<int> KMeans(const WeightedPoints& points, int k, std::mt19937_64* rng) {
  const std::size_t n = points.size();
  const auto& x = points.x;
  std::vector<Eigen::Vector3d> centres{x[Draw(points.w, rng)]};
  std::vector<double> d2(n);
  while (static_cast<int>(centres.size()) < k) {
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& c : centres) best = std::min(best, (x[i] - c).squaredNorm());
      d2[i] = points.w[i] * best;
    }
    centres.push_back(x[Draw(d2, rng)]);
  }
  std::vector<int> nearest(n, 0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    std::vector<Eigen::Vector3d> sum(static_cast<std::size_t>(k), Eigen::Vector3d::Zero());
    std::vector<double> mass(static_cast<std::size_t>(k), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = (x[i] - centres[static_cast<std::size_t>(c)]).squaredNorm();
        if (d < best) best = d, nearest[i] = c;
      }
      sum[static_cast<std::size_t>(nearest[i])] += points.w[i] * x[i];
      mass[static_cast<std::size_t>(nearest[i])] += points.w[i];
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(k); ++c) {
      if (mass[c] > 0.0) centres[c] = sum[c] / mass[c];
    }
  }
  return nearest;
}

// The M step: each component from the responsibilities r (n x k); an empty
// component gets no weight (dropped at the end).
void Maximise(const WeightedPoints& points, const Eigen::MatrixXd& r, std::vector<GaussianComponent>* mixture) {
  const std::size_t n = points.size();
  for (Eigen::Index c = 0; c < r.cols(); ++c) {
    double mass = 0.0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const double q = points.w[i] * r(static_cast<Eigen::Index>(i), c);
      mass += q;
      mean += q * points.x[i];
    }
    GaussianComponent& g = (*mixture)[static_cast<std::size_t>(c)];
    if (mass <= 0.0) {
      g.weight = 0.0;
      continue;
    }
    mean /= mass;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d = points.x[i] - mean;
      covariance += (points.w[i] * r(static_cast<Eigen::Index>(i), c)) * d * d.transpose();
    }
    g.weight = mass / points.total;
    g.mean = mean;
    covariance = (0.5 * (covariance + covariance.transpose())).eval();  // exactly symmetric: the file holds one triangle
    g.covariance = covariance / mass + Eigen::Matrix3d::Identity();
  }
}

// The E step: the responsibilities of the components of positive weight
// (the others' columns 0); returns the mean log-likelihood.
double Expect(const WeightedPoints& points, const std::vector<GaussianComponent>& mixture, Eigen::MatrixXd* r) {
  std::vector<const GaussianComponent*> live;
  std::vector<Eigen::Index> index;
  for (std::size_t c = 0; c < mixture.size(); ++c) {
    if (mixture[c].weight > 0.0) live.push_back(&mixture[c]), index.push_back(static_cast<Eigen::Index>(c));
  }
  std::vector<double> log_scale;
  std::vector<Eigen::Matrix3d> inverse;
  for (const GaussianComponent* g : live) {
    const Eigen::LLT<Eigen::Matrix3d> llt(g->covariance);
    const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    log_scale.push_back(std::log(g->weight) - 0.5 * (3.0 * std::log(2.0 * M_PI) + log_det));
    inverse.push_back(llt.solve(Eigen::Matrix3d::Identity()));
  }
  double log_likelihood = 0.0;
  std::vector<double> t(live.size());
  r->setZero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < live.size(); ++c) {
      const Eigen::Vector3d d = points.x[i] - live[c]->mean;
      t[c] = log_scale[c] - 0.5 * d.dot(inverse[c] * d);
      best = std::max(best, t[c]);
    }
    double sum = 0.0;
    for (double& v : t) sum += (v = std::exp(v - best));
    for (std::size_t c = 0; c < live.size(); ++c) (*r)(static_cast<Eigen::Index>(i), index[c]) = t[c] / sum;
    log_likelihood += points.w[i] * (best + std::log(sum));
  }
  return log_likelihood / points.total;
}

// A Gaussian mixture fitted by EM to weighted points (each occupied colour
// cell, weighted by its pixel count: every labelled pixel counts, none is
// sampled). Initialised by k-means++ (seeded) and 10 Lloyd iterations; EM
// stops when the mean log-likelihood gains less than 1e-7 or after 300
// iterations. The identity (Lab units²: about a 4x4x4 cell's own spread) is
// added to each covariance, so that a class of few colours stays regular.
// (OpenCV's ml::EM took 29 s on 20 000 samples of one 1920x1080 image, in
// per-sample Mat allocations; the whole gmm fit of that image, reading
// included, takes 1.5 s with this.)
std::vector<GaussianComponent> TrainMixture(const std::vector<std::int64_t>& counts, int components,
                                            std::uint64_t seed) {
  const std::vector<Eigen::Vector3f>& lab = ColourCellLab();
  WeightedPoints points;
  for (std::size_t cell = 0; cell < counts.size(); ++cell) {
    if (counts[cell] == 0) continue;
    points.x.push_back(lab[cell].cast<double>());
    points.w.push_back(static_cast<double>(counts[cell]));
  }
  points.total = std::accumulate(points.w.begin(), points.w.end(), 0.0);
  const std::size_t n = points.size();
  const int k = std::max(1, std::min<int>(components, static_cast<int>(n)));
  std::mt19937_64 rng(seed);
  const std::vector<int> nearest = KMeans(points, k, &rng);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), k);
  for (std::size_t i = 0; i < n; ++i) r(static_cast<Eigen::Index>(i), nearest[i]) = 1.0;
  std::vector<GaussianComponent> mixture(static_cast<std::size_t>(k));
  Maximise(points, r, &mixture);
  double previous = -std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 300; ++iteration) {
    const double log_likelihood = Expect(points, mixture, &r);
    Maximise(points, r, &mixture);
    if (log_likelihood - previous < 1e-7) break;
    previous = log_likelihood;
  }
  mixture.erase(std::remove_if(mixture.begin(), mixture.end(), [](const GaussianComponent& g) { return g.weight <= 0.0; }),
                mixture.end());
  return mixture;
}

SegmentationParams FitGmm(const std::vector<LabelledImage>& images, const SegmentationFitOptions& options,
                          const SegmentationParams& base, SegmentationFitReport* report) {
  const CellCounts counts = CountCells(images);
  SegmentationParams p = base;
  p.model = "gmm";
  p.gmm.object = TrainMixture(counts.object, options.object_components, options.seed);
  p.gmm.other = TrainMixture(counts.other, options.other_components, options.seed + 1);
  // The threshold: every cell in order of its log ratio, the best F_β of "this
  // ratio and above" kept (cells of equal ratio taken together).
  const std::vector<float> ratio = ColourCellLogRatios(p.gmm);
  std::vector<int> order(kColourCells);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ratio[static_cast<std::size_t>(a)] > ratio[static_cast<std::size_t>(b)]; });
  const double total_object = static_cast<double>(std::accumulate(counts.object.begin(), counts.object.end(), std::int64_t{0}));
  double tp = 0.0, fp = 0.0, best = -1.0;
  float threshold = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t cell = static_cast<std::size_t>(order[i]);
    tp += static_cast<double>(counts.object[cell]);
    fp += static_cast<double>(counts.other[cell]);
    if (i + 1 < order.size() && ratio[static_cast<std::size_t>(order[i + 1])] == ratio[cell]) continue;
    const double s = FBetaOf(tp, fp, total_object - tp, options.beta);
    if (s > best) {
      best = s;
      threshold = ratio[cell];
    }
  }
  p.gmm.log_ratio_min = static_cast<double>(threshold);
  if (report != nullptr) {
    report->objective = best;
    report->object_pixels = static_cast<std::int64_t>(total_object);
    report->other_pixels = std::accumulate(counts.other.begin(), counts.other.end(), std::int64_t{0});
  }
  return p;
}

}  // namespace

LabelledImage LoadLabelledImage(const std::string& image_path, const std::string& mask_path) {
  LabelledImage image;
  image.name = image_path;
  // (Checked first: OpenCV prints a warning of its own for a missing file.)
  UNVEIL_THROW_UNLESS(std::filesystem::is_regular_file(image_path), image_path << ": cannot read the image (no such file)");
  UNVEIL_THROW_UNLESS(std::filesystem::is_regular_file(mask_path), mask_path << ": cannot read the mask (no such file)");
  image.bgr = cv::imread(image_path, cv::IMREAD_COLOR);
  UNVEIL_THROW_UNLESS(!image.bgr.empty(), image_path << ": cannot read the image");
  image.mask = cv::imread(mask_path, cv::IMREAD_UNCHANGED);
  UNVEIL_THROW_UNLESS(!image.mask.empty(), mask_path << ": cannot read the mask");
  UNVEIL_THROW_UNLESS(image.mask.type() == CV_8UC1,
                      mask_path << ": the mask must be 8-bit single-channel (255 object, 0 not, other ignored), got "
                                << image.mask.channels() << " channels of depth " << image.mask.depth());
  UNVEIL_THROW_UNLESS(image.mask.size() == image.bgr.size(),
                      mask_path << ": the mask is " << image.mask.cols << "x" << image.mask.rows << " but "
                                << image_path << " is " << image.bgr.cols << "x" << image.bgr.rows);
  UNVEIL_THROW_UNLESS(cv::countNonZero(image.mask == kObject) > 0, mask_path << ": no object pixel (255)");
  UNVEIL_THROW_UNLESS(cv::countNonZero(image.mask == kOther) > 0, mask_path << ": no non-object pixel (0)");
  return image;
}

double SegmentationScore::Precision() const {
  const std::int64_t n = true_positive + false_positive;
  return n > 0 ? static_cast<double>(true_positive) / static_cast<double>(n) : std::nan("");
}

double SegmentationScore::Recall() const {
  const std::int64_t n = true_positive + false_negative;
  return n > 0 ? static_cast<double>(true_positive) / static_cast<double>(n) : std::nan("");
}

double SegmentationScore::FBeta(double beta) const {
  return FBetaOf(static_cast<double>(true_positive), static_cast<double>(false_positive),
                 static_cast<double>(false_negative), beta);
}

SegmentationScore& SegmentationScore::operator+=(const SegmentationScore& o) {
  true_positive += o.true_positive;
  false_positive += o.false_positive;
  false_negative += o.false_negative;
  labelled += o.labelled;
  return *this;
}

SegmentationScore ScoreSegmentation(const cv::Mat& labels, const cv::Mat& mask) {
  UNVEIL_THROW_UNLESS(labels.type() == CV_8UC1 && mask.type() == CV_8UC1 && labels.size() == mask.size(),
                      "the labelling (" << labels.cols << "x" << labels.rows << ") and the mask (" << mask.cols << "x"
                                        << mask.rows << ") must be 8-bit images of one size");
  SegmentationScore s;
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint8_t* l = labels.ptr<std::uint8_t>(r);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) {
      const bool labelled = l[c] != 0;
      s.labelled += labelled ? 1 : 0;
      s.true_positive += labelled && m[c] == kObject ? 1 : 0;
      s.false_positive += labelled && m[c] == kOther ? 1 : 0;
      s.false_negative += !labelled && m[c] == kObject ? 1 : 0;
    }
  }
  return s;
}

void SegmentationFitOptions::Validate() const {
  UNVEIL_THROW_UNLESS(model == "hsv" || model == "gmm", "--model must be hsv or gmm, got '" << model << "'");
  UNVEIL_THROW_UNLESS(std::isfinite(beta) && beta > 0.0, "--beta must be > 0, got " << beta);
  UNVEIL_THROW_UNLESS(object_components >= 1 && object_components <= 64,
                      "--object-components must be in [1, 64], got " << object_components);
  UNVEIL_THROW_UNLESS(other_components >= 1 && other_components <= 64,
                      "--other-components must be in [1, 64], got " << other_components);
}

SegmentationParams FitSegmentation(const std::vector<LabelledImage>& images, const SegmentationFitOptions& options,
                                   const SegmentationParams& base, SegmentationFitReport* report) {
  options.Validate();
  base.Validate();
  UNVEIL_THROW_UNLESS(!images.empty(), "no labelled image to fit on");
  std::int64_t object = 0, other = 0;
  for (const LabelledImage& image : images) {
    UNVEIL_THROW_UNLESS(image.bgr.type() == CV_8UC3 && image.mask.type() == CV_8UC1 &&
                            image.mask.size() == image.bgr.size(),
                        image.name << ": needs an 8-bit BGR image and an 8-bit mask of its size");
    object += cv::countNonZero(image.mask == kObject);
    other += cv::countNonZero(image.mask == kOther);
  }
  UNVEIL_THROW_UNLESS(object > 0 && other > 0, "the masks hold " << object << " object (255) and " << other
                                                                 << " non-object (0) pixels: a fit needs both");
  SegmentationParams fitted =
      options.model == "hsv" ? FitHsv(images, options.beta, base, report) : FitGmm(images, options, base, report);
  fitted.Validate();
  return fitted;
}

CrossValidation CrossValidateSegmentation(const std::vector<LabelledImage>& images,
                                          const SegmentationFitOptions& options, const SegmentationParams& base) {
  UNVEIL_THROW_UNLESS(images.size() >= 2, "a leave-one-image-out cross-validation needs at least two images, got "
                                              << images.size());
  CrossValidation result;
  for (std::size_t held_out = 0; held_out < images.size(); ++held_out) {
    std::vector<LabelledImage> others;  // (cv::Mat copies share the pixels)
    for (std::size_t i = 0; i < images.size(); ++i) {
      if (i != held_out) others.push_back(images[i]);
    }
    const SegmentationParams fitted = FitSegmentation(others, options, base);
    const LabelledImage& image = images[held_out];
    CrossValidationFold fold{image.name, ScoreSegmentation(Segment(image.bgr, fitted), image.mask)};
    result.pooled += fold.score;
    result.folds.push_back(std::move(fold));
  }
  return result;
}

cv::Mat SegmentationOverlay(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& labels) {
  UNVEIL_THROW_UNLESS(bgr.type() == CV_8UC3 && mask.size() == bgr.size() && labels.size() == bgr.size(),
                      "the overlay needs an image, a mask and a labelling of one size");
  cv::Mat out = bgr.clone();
  const cv::Vec3b green(60, 220, 60), magenta(255, 0, 255), cyan(255, 255, 0), grey(160, 200, 160);
  for (int r = 0; r < out.rows; ++r) {
    cv::Vec3b* p = out.ptr<cv::Vec3b>(r);
    const std::uint8_t* l = labels.ptr<std::uint8_t>(r);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      const bool labelled = l[c] != 0;
      const cv::Vec3b* tint = nullptr;
      if (labelled) tint = m[c] == kObject ? &green : m[c] == kOther ? &magenta : &grey;
      if (!labelled && m[c] == kObject) tint = &cyan;
      if (tint != nullptr) {
        for (int k = 0; k < 3; ++k) p[c][k] = static_cast<std::uint8_t>((p[c][k] + 2 * (*tint)[k]) / 3);
      }
    }
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask == kObject, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, cv::Scalar(0, 230, 255), std::max(1, out.cols / 640));
  return out;
}

}  // namespace unveil
