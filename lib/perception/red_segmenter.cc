#include "lib/perception/red_segmenter.h"

#include <algorithm>
#include <array>
#include <memory>
#include <mutex>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"
#include "lib/common/yaml_fields.h"

namespace unveil {
namespace {

std::vector<YamlField> Fields(RedSegmentationParams* p) {
  return {{"hue_low_max", &p->hue_low_max},       {"hue_high_min", &p->hue_high_min},
          {"saturation_min", &p->saturation_min}, {"value_min", &p->value_min},
          {"open_kernel", &p->open_kernel},       {"close_kernel", &p->close_kernel},
          {"min_blob_area", &p->min_blob_area}};
}

void Morph(int operation, int size, cv::Mat* mask) {
  if (size <= 1) return;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
  cv::morphologyEx(*mask, *mask, operation, kernel);
}

}  // namespace

void RedSegmentationParams::Validate() const {
  UNVEIL_THROW_UNLESS(hue_low_max >= 0 && hue_low_max < 90,
                      "hue_low_max must be in [0, 90), got " << hue_low_max);
  UNVEIL_THROW_UNLESS(hue_high_min >= 90 && hue_high_min <= 180,
                      "hue_high_min must be in [90, 180] (180: no second band), got "
                          << hue_high_min);
  UNVEIL_THROW_UNLESS(saturation_min >= 0 && saturation_min <= 255,
                      "saturation_min must be in [0, 255], got " << saturation_min);
  UNVEIL_THROW_UNLESS(value_min >= 0 && value_min <= 255,
                      "value_min must be in [0, 255], got " << value_min);
  UNVEIL_THROW_UNLESS(open_kernel >= 1 && open_kernel % 2 == 1 && open_kernel <= 31,
                      "open_kernel must be odd in [1, 31], got " << open_kernel);
  UNVEIL_THROW_UNLESS(close_kernel >= 1 && close_kernel % 2 == 1 && close_kernel <= 31,
                      "close_kernel must be odd in [1, 31], got " << close_kernel);
  UNVEIL_THROW_UNLESS(min_blob_area >= 0, "min_blob_area must be >= 0, got " << min_blob_area);
}

RedSegmentationParams LoadRedSegmentationParams(const std::string& path,
                                                const RedSegmentationParams& base) {
  RedSegmentationParams p = base;
  ReadYamlFields(path, Fields(&p), [&p]() { p.Validate(); });
  return p;
}

void SaveRedSegmentationParams(const std::string& path, const RedSegmentationParams& params) {
  RedSegmentationParams copy = params;
  WriteYamlFields(path, Fields(&copy));
}

cv::Mat ThresholdRedHsv(const cv::Mat& bgr, const RedSegmentationParams& params) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int s = params.saturation_min, v = params.value_min;
  cv::Mat mask, high;
  cv::inRange(hsv, cv::Scalar(0, s, v), cv::Scalar(params.hue_low_max, 255, 255), mask);
  if (params.hue_high_min <= 179) {
    cv::inRange(hsv, cv::Scalar(params.hue_high_min, s, v), cv::Scalar(179, 255, 255), high);
    mask |= high;
  }
  return mask;
}

namespace {

// The thresholds' verdict on every 8-bit BGR colour, index (b << 16 | g << 8 | r),
// computed once per set of thresholds by ThresholdRedHsv itself (so the two
// agree exactly) on a 4096x4096 image holding each colour once: 16 MB, about
// 0.1 s the first time. Per frame a lookup then replaces cvtColor and the two
// inRange passes (unveil-perception-benchmark).
std::shared_ptr<const cv::Mat> ColourTable(const RedSegmentationParams& params) {
  using Key = std::array<int, 4>;
  static std::mutex mutex;
  // The most recently used first; at most 4 tables (64 MB) are kept, so a
  // sweep over thresholds does not grow without bound.
  static std::vector<std::pair<Key, std::shared_ptr<const cv::Mat>>> cache;
  const Key key{params.hue_low_max, params.hue_high_min, params.saturation_min, params.value_min};
  std::lock_guard<std::mutex> lock(mutex);
  auto found = std::find_if(cache.begin(), cache.end(), [&](const auto& e) { return e.first == key; });
  if (found != cache.end()) {
    std::rotate(cache.begin(), found, found + 1);  // move to the front
    return cache.front().second;
  }
  std::shared_ptr<const cv::Mat> table;
  {
    cv::Mat all(4096, 4096, CV_8UC3);
    for (int row = 0; row < 4096; ++row) {
      cv::Vec3b* pixel = all.ptr<cv::Vec3b>(row);
      for (int col = 0; col < 4096; ++col) {
        const std::uint32_t i = static_cast<std::uint32_t>(row) * 4096u + static_cast<std::uint32_t>(col);
        pixel[col] = cv::Vec3b(static_cast<std::uint8_t>(i >> 16), static_cast<std::uint8_t>(i >> 8),
                               static_cast<std::uint8_t>(i));
      }
    }
    table = std::make_shared<const cv::Mat>(ThresholdRedHsv(all, params));
  }
  cache.insert(cache.begin(), {key, table});
  if (cache.size() > 4) cache.pop_back();
  return table;
}

}  // namespace

cv::Mat SegmentRed(const cv::Mat& bgr, const RedSegmentationParams& params) {
  UNVEIL_THROW_UNLESS(!bgr.empty() && bgr.type() == CV_8UC3,
                      "the colour image must be 8-bit BGR (CV_8UC3), got type "
                          << bgr.type() << " of " << bgr.cols << "x" << bgr.rows);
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
    // Connected components only inside the bounding box of the red pixels:
    // the OOI is small in the frame, and labelling the whole 1280x720 image
    // took 5 ms of the stage's 8 (unveil-perception-benchmark).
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
