#include "sim/synthetic_frames.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace unveil {
namespace {

// Draws one object nearer than what is there: colour, depth and labels.
struct Canvas {
  SyntheticFrame* frame;
  void Fill(const cv::Mat& shape, const cv::Mat& color, double z_m, int label) {
    const std::uint16_t z = static_cast<std::uint16_t>(std::lround(z_m * 1000.0));
    for (int r = 0; r < shape.rows; ++r) {
      for (int c = 0; c < shape.cols; ++c) {
        if (!shape.at<std::uint8_t>(r, c)) continue;
        std::uint16_t& d = frame->depth.at<std::uint16_t>(r, c);
        if (d != 0 && d <= z) continue;  // something nearer is already there
        d = z;
        frame->bgr.at<cv::Vec3b>(r, c) = color.at<cv::Vec3b>(r, c);
        frame->ooi_mask.at<std::uint8_t>(r, c) = label == 1 ? 255 : 0;
        frame->distractor_mask.at<std::uint8_t>(r, c) = label == 2 ? 255 : 0;
      }
    }
  }
};

cv::Vec3b HsvToBgr(int h, int s, int v) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, s, v)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

}  // namespace

SyntheticFrame RenderSyntheticFrame(const SyntheticFrameSpec& spec) {
  const int w = spec.width, h = spec.height;
  const CameraIntrinsics& k = spec.intrinsics;
  SyntheticFrame frame;
  frame.bgr = cv::Mat(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  frame.depth = cv::Mat(h, w, CV_16UC1, cv::Scalar(0));
  frame.ooi_mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  frame.distractor_mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  Canvas canvas{&frame};
  auto px = [&](double x, double z) { return k.cx + k.fx * x / z; };
  auto py = [&](double y, double z) { return k.cy + k.fy * y / z; };
  auto flat = [&](cv::Vec3b color) { return cv::Mat(h, w, CV_8UC3, cv::Scalar(color[0], color[1], color[2])); };

  // Background: a grey-green hedge at 1.4 m, with a vertical gradient.
  {
    cv::Mat shape(h, w, CV_8UC1, cv::Scalar(255)), color(h, w, CV_8UC3);
    for (int r = 0; r < h; ++r) color.row(r).setTo(cv::Scalar(70 + r * 30 / h, 95, 85));
    canvas.Fill(shape, color, 1.4, 0);
  }
  // Vine cane: brown wood, a slanted band at 0.9 m (a red-ish distractor).
  {
    cv::Mat shape(h, w, CV_8UC1, cv::Scalar(0));
    const double z = 0.9;
    std::vector<cv::Point> band = {{0, static_cast<int>(py(-0.20, z))}, {w, static_cast<int>(py(-0.12, z))},
                                   {w, static_cast<int>(py(-0.08, z))}, {0, static_cast<int>(py(-0.16, z))}};
    cv::fillConvexPoly(shape, band, cv::Scalar(255));
    canvas.Fill(shape, flat(HsvToBgr(12, 150, 110)), z, 2);
  }
  // Grapes: purple berries at 0.6 m under the stalk.
  {
    const double z = 0.6;
    for (int i = 0; i < 9; ++i) {
      cv::Mat shape(h, w, CV_8UC1, cv::Scalar(0));
      const double x = -0.04 + 0.03 * (i % 3), y = 0.07 + 0.03 * (i / 3);
      cv::circle(shape, cv::Point(static_cast<int>(px(x, z)), static_cast<int>(py(y, z))),
                 static_cast<int>(k.fx * 0.013 / z), cv::Scalar(255), cv::FILLED);
      canvas.Fill(shape, flat(HsvToBgr(150, 170, 90 + 10 * (i % 3))), z - 0.005 * (i % 2), 2);
    }
  }
  // The stalk: a red tube 1 cm across, 6 cm long, at 0.45 m, Lambert-shaded
  // across its width (the normal turns from −x through −z to +x).
  {
    const double z = 0.45, radius = 0.005;
    const int c0 = static_cast<int>(std::floor(px(-radius, z))), c1 = static_cast<int>(std::ceil(px(radius, z)));
    const int r0 = static_cast<int>(py(-0.02, z)), r1 = static_cast<int>(py(0.04, z));
    cv::Mat shape(h, w, CV_8UC1, cv::Scalar(0)), color(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
    const cv::Vec3b base = HsvToBgr(spec.red_hue, 220, 230);
    for (int c = c0; c <= c1; ++c) {
      const double s = std::clamp(((c - k.cx) / k.fx * z) / radius, -1.0, 1.0);
      const double lambert = 0.55 + 0.45 * std::sqrt(1.0 - s * s);
      for (int r = r0; r <= r1; ++r) {
        if (r < 0 || r >= h || c < 0 || c >= w) continue;
        shape.at<std::uint8_t>(r, c) = 255;
        for (int ch = 0; ch < 3; ++ch) {
          color.at<cv::Vec3b>(r, c)[ch] = static_cast<std::uint8_t>(base[ch] * lambert);
        }
      }
    }
    canvas.Fill(shape, color, z, 1);
  }
  // The leaf: a green ellipse at 0.35 m covering the lower part of the tube.
  {
    const double z = 0.35;
    cv::Mat shape(h, w, CV_8UC1, cv::Scalar(0));
    cv::ellipse(shape, cv::Point(static_cast<int>(px(0.01 + spec.leaf_offset, z)), static_cast<int>(py(0.03, z))),
                cv::Size(static_cast<int>(k.fx * 0.03 / z), static_cast<int>(k.fy * 0.022 / z)), 20.0, 0, 360,
                cv::Scalar(255), cv::FILLED);
    canvas.Fill(shape, flat(HsvToBgr(60, 180, 140)), z, 0);
  }
  // Global brightness and seeded noise (the mask does not change).
  if (spec.brightness != 1.0 || spec.noise_sigma > 0.0) {
    cv::Mat f;
    frame.bgr.convertTo(f, CV_32FC3, spec.brightness);
    if (spec.noise_sigma > 0.0) {
      cv::Mat noise(f.size(), CV_32FC3);
      cv::RNG rng(spec.seed);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, spec.noise_sigma);
      f += noise;
    }
    f.convertTo(frame.bgr, CV_8UC3);  // saturates to [0, 255]
  }
  return frame;
}

FruitImage RenderFruitImage(const FruitImageSpec& spec) {
  cv::RNG rng(spec.seed);
  const int w = spec.width, h = spec.height;
  // The scene in HSV (OpenCV's ranges), back to front; `fruit` marks fruit pixels.
  cv::Mat hsv(h, w, CV_8UC3), fruit(h, w, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      // Sky above, grass below, with a gradient.
      hsv.at<cv::Vec3b>(r, c) = r < h / 2 ? cv::Vec3b(105, static_cast<std::uint8_t>(20 + r / 8), 235)
                                          : cv::Vec3b(40, 110, static_cast<std::uint8_t>(90 + (r - h / 2) / 4));
    }
  }
  auto scaled = [&](int v) { return cv::saturate_cast<std::uint8_t>(v * spec.brightness); };
  // Wood: a trunk and two branches, brown (hue 12-16: near the fruit's orange-red).
  cv::line(hsv, {w / 3, h}, {w / 3 + 10, 0}, cv::Scalar(14, 110, scaled(85)), std::max(6, w / 40));
  cv::line(hsv, {w / 3, h * 2 / 3}, {w, h / 2}, cv::Scalar(13, 90, scaled(100)), std::max(3, w / 80));
  cv::line(hsv, {0, h / 3}, {w / 3, h / 2}, cv::Scalar(15, 100, scaled(95)), std::max(3, w / 80));
  // A post of red and white stripes, and a strip of red tape on the branch.
  const int post_x = w * 5 / 6, post_w = std::max(6, w / 30);
  for (int y = 0; y < h; y += 16) {
    cv::rectangle(hsv, cv::Rect(post_x, y, post_w, 8), cv::Scalar(178, 225, scaled(205)), cv::FILLED);
    cv::rectangle(hsv, cv::Rect(post_x, y + 8, post_w, 8), cv::Scalar(100, 12, scaled(240)), cv::FILLED);
  }
  cv::rectangle(hsv, cv::Rect(w / 2, h / 2 + 4, w / 16, 6), cv::Scalar(2, 235, scaled(190)), cv::FILLED);
  // Fruit: shaded discs, hue red to orange-red across each, low saturation.
  // (Every draw is a statement of its own: the order in which a compiler
  // evaluates a call's arguments is unspecified, and GCC's and clang's differ.)
  for (int i = 0; i < spec.fruit; ++i) {
    const int radius = rng.uniform(w / 40 + 3, w / 18 + 4);
    const int centre_x = rng.uniform(radius, w - radius - post_w * 2);
    const int centre_y = rng.uniform(radius, h - radius);
    const cv::Point centre(centre_x, centre_y);
    const int hue_a = rng.uniform(0, 2) == 0 ? 176 : 2;
    const int hue_b = rng.uniform(6, 12);
    const int saturation = rng.uniform(70, 130);
    for (int y = -radius; y <= radius; ++y) {
      for (int x = -radius; x <= radius; ++x) {
        const int r = centre.y + y, c = centre.x + x;
        if (x * x + y * y > radius * radius || r < 0 || r >= h || c < 0 || c >= w) continue;
        // Lit from the upper left: brighter there, darker towards the lower right.
        const double light = 0.5 - 0.5 * (x + y) / (2.0 * radius);
        const double t = static_cast<double>(x + radius) / (2.0 * radius);
        int hue = hue_a == 176 ? static_cast<int>(std::lround(176 + t * (hue_b + 4))) % 180
                               : static_cast<int>(std::lround(2 + t * (hue_b - 2)));
        hsv.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<std::uint8_t>(hue),
                                            cv::saturate_cast<std::uint8_t>(saturation + 10 * (0.5 - light)),
                                            scaled(static_cast<int>(120 + 90 * light)));
        fruit.at<std::uint8_t>(r, c) = 255;
      }
    }
  }
  // Leaves over part of it all: green ellipses, some covering fruit.
  for (int i = 0; i < 14; ++i) {
    const int centre_x = rng.uniform(0, w);
    const int centre_y = rng.uniform(0, h);
    const int axis_a = rng.uniform(w / 40 + 4, w / 14 + 5);
    const int axis_b = rng.uniform(w / 80 + 3, w / 30 + 4);
    const double angle = rng.uniform(0.0, 180.0);
    const int hue = rng.uniform(35, 60);
    const int saturation = rng.uniform(90, 200);
    const int value = rng.uniform(60, 190);
    const cv::Point centre(centre_x, centre_y);
    const cv::Size axes(axis_a, axis_b);
    const cv::Scalar green(hue, saturation, scaled(value));
    cv::ellipse(hsv, centre, axes, angle, 0, 360, green, cv::FILLED);
    cv::ellipse(fruit, centre, axes, angle, 0, 360, cv::Scalar(0), cv::FILLED);
  }
  FruitImage out;
  cv::cvtColor(hsv, out.bgr, cv::COLOR_HSV2BGR);
  if (spec.noise_sigma > 0.0) {
    cv::Mat noise(h, w, CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, spec.noise_sigma);
    cv::Mat sum;
    out.bgr.convertTo(sum, CV_16SC3);
    sum += noise;
    sum.convertTo(out.bgr, CV_8UC3);
  }
  // The mask: fruit, not fruit, and an ignored band at fruit edges.
  cv::Mat inner, outer;
  cv::erode(fruit, inner, cv::Mat());
  cv::dilate(fruit, outer, cv::Mat());
  out.mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  out.mask.setTo(128, outer);
  out.mask.setTo(255, inner);
  return out;
}

}  // namespace unveil
