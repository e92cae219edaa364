#include "lib/perception/segmentation_fit.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lib/common/check.h"
#include "lib/perception/segmentation.h"

namespace unveil {
namespace {

const std::string kFruit = UNVEIL_DATA_DIR "/samples/fruit/fruit_";

LabelledImage Shipped(int i) {
  return LoadLabelledImage(kFruit + std::to_string(i) + "_color.png", kFruit + std::to_string(i) + "_mask.png");
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A file of this process's own: two suites may run side by side.
std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/segmentation_fit_test_" + std::to_string(::getpid()) + "_" + name;
}

SegmentationScore ScoreOn(const LabelledImage& image, const SegmentationParams& params) {
  return ScoreSegmentation(Segment(image.bgr, params), image.mask);
}

// Fitted on one shipped orchard picture, each model finds the fruit of the
// other (other light, other fruit) with few false pixels, where the
// simulator's defaults (S >= 120) miss most fruit and take the striped post.
TEST(SegmentationFit, EachModelGeneralisesToTheOtherShippedImage) {
  const LabelledImage train = Shipped(0), test = Shipped(1);
  const SegmentationScore defaults = ScoreOn(test, SegmentationParams());
  std::printf("defaults: precision %.3f recall %.3f\n", defaults.Precision(), defaults.Recall());
  EXPECT_LT(defaults.Recall(), 0.3);
  EXPECT_LT(defaults.Precision(), 0.6);
  for (const char* model : {"hsv", "gmm"}) {
    SegmentationFitOptions options;
    options.model = model;
    SegmentationFitReport report;
    const SegmentationParams fitted = FitSegmentation({train}, options, SegmentationParams(), &report);
    EXPECT_EQ(fitted.model, model);
    EXPECT_EQ(report.object_pixels, cv::countNonZero(train.mask == 255));
    EXPECT_EQ(report.other_pixels, cv::countNonZero(train.mask == 0));
    const SegmentationScore on_train = ScoreOn(train, fitted), on_test = ScoreOn(test, fitted);
    std::printf("%s: train precision %.3f recall %.3f, test precision %.3f recall %.3f\n", model,
                on_train.Precision(), on_train.Recall(), on_test.Precision(), on_test.Recall());
    EXPECT_GE(on_train.Precision(), 0.95) << model;
    EXPECT_GE(on_train.Recall(), 0.9) << model;
    EXPECT_GE(on_test.Precision(), 0.95) << model;
    EXPECT_GE(on_test.Recall(), 0.75) << model;
  }
}

// The same input and options give the same file, byte for byte.
TEST(SegmentationFit, IsDeterministic) {
  const LabelledImage train = Shipped(0);
  for (const char* model : {"hsv", "gmm"}) {
    SegmentationFitOptions options;
    options.model = model;
    SaveSegmentationParams(TempPath("a.yaml"), FitSegmentation({train}, options, SegmentationParams()));
    SaveSegmentationParams(TempPath("b.yaml"), FitSegmentation({train}, options, SegmentationParams()));
    EXPECT_EQ(ReadFile(TempPath("a.yaml")), ReadFile(TempPath("b.yaml"))) << model;
  }
}

// The HSV fit finds the band between two known distractors: object pixels
// at saturation 100, a less saturated (40) and a more saturated (200)
// distractor of the same hue and value; and the morphology of the base is kept.
TEST(SegmentationFit, HsvFindsTheSaturationBandBetweenDistractors) {
  cv::Mat hsv(60, 90, CV_8UC3), mask(60, 90, CV_8UC1);
  for (int c = 0; c < 90; ++c) {
    const int band = c / 30;  // 0: S 40, 1: S 100 (object), 2: S 200
    hsv.col(c).setTo(cv::Scalar(4, band == 0 ? 40 : band == 1 ? 100 : 200, 160));
    mask.col(c).setTo(band == 1 ? 255 : 0);
  }
  LabelledImage image{"bands", cv::Mat(), mask};
  cv::cvtColor(hsv, image.bgr, cv::COLOR_HSV2BGR);
  SegmentationParams base;
  base.open_kernel = 1;
  base.close_kernel = 7;
  const SegmentationParams fitted = FitSegmentation({image}, SegmentationFitOptions(), base);
  cv::Mat back;
  cv::cvtColor(image.bgr, back, cv::COLOR_BGR2HSV);  // the round trip moves S by a level or two
  const int s_low = back.at<cv::Vec3b>(0, 0)[1], s_object = back.at<cv::Vec3b>(0, 45)[1],
            s_high = back.at<cv::Vec3b>(0, 80)[1];
  EXPECT_GT(fitted.saturation_min, s_low);
  EXPECT_LE(fitted.saturation_min, s_object);
  EXPECT_GE(fitted.saturation_max, s_object);
  EXPECT_LT(fitted.saturation_max, s_high);
  EXPECT_EQ(fitted.open_kernel, 1);
  EXPECT_EQ(fitted.close_kernel, 7);
  const SegmentationScore s = ScoreOn(image, fitted);
  EXPECT_EQ(s.false_positive, 0);
  EXPECT_EQ(s.false_negative, 0);
}

// A fitted gmm file reads back to the same segmentation; the table agrees
// with ColourGmm::LogRatio at each colour's cell centre.
TEST(SegmentationFit, GmmFileRoundTripsAndTheTableMatchesTheLogRatio) {
  SegmentationFitOptions options;
  options.model = "gmm";
  SegmentationParams fitted = FitSegmentation({Shipped(0)}, options, SegmentationParams());
  fitted.open_kernel = fitted.close_kernel = 1;
  fitted.min_blob_area = 0;
  SaveSegmentationParams(TempPath("gmm.yaml"), fitted);
  const SegmentationParams loaded = LoadSegmentationParams(TempPath("gmm.yaml"));
  ASSERT_EQ(loaded.model, "gmm");
  ASSERT_EQ(loaded.gmm.object.size(), fitted.gmm.object.size());
  ASSERT_EQ(loaded.gmm.other.size(), fitted.gmm.other.size());
  EXPECT_EQ(loaded.gmm.log_ratio_min, fitted.gmm.log_ratio_min);
  EXPECT_EQ((loaded.gmm.object[0].covariance - fitted.gmm.object[0].covariance).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((loaded.gmm.other[0].mean - fitted.gmm.other[0].mean).cwiseAbs().maxCoeff(), 0.0);
  const cv::Mat image = Shipped(1).bgr;
  EXPECT_EQ(cv::countNonZero(Segment(image, loaded) != Segment(image, fitted)), 0);
  cv::Mat random(64, 64, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(random, cv::RNG::UNIFORM, 0, 256);
  cv::Mat fruit_rows = random(cv::Rect(0, 32, 64, 32));  // and some of the picture's colours
  image(cv::Rect(100, 60, 64, 32)).copyTo(fruit_rows);
  const cv::Mat table = Segment(random, loaded), plain = ClassifyColours(random, loaded);
  EXPECT_EQ(cv::countNonZero(table != plain), 0);
  int agree = 0, labelled = 0;
  for (int r = 0; r < random.rows; ++r) {
    for (int c = 0; c < random.cols; ++c) {
      const cv::Vec3b p = random.at<cv::Vec3b>(r, c);
      cv::Mat centre(1, 1, CV_32FC3,
                     cv::Scalar((4 * (p[0] / 4) + 1.5) / 255.0, (4 * (p[1] / 4) + 1.5) / 255.0, (4 * (p[2] / 4) + 1.5) / 255.0));
      cv::Mat lab;
      cv::cvtColor(centre, lab, cv::COLOR_BGR2Lab);
      const cv::Vec3f v = lab.at<cv::Vec3f>(0, 0);
      const bool inside = loaded.gmm.LogRatio(Eigen::Vector3d(v[0] * 255.0 / 100.0, v[1] + 128.0, v[2] + 128.0)) >=
                          loaded.gmm.log_ratio_min;
      agree += inside == (table.at<std::uint8_t>(r, c) != 0) ? 1 : 0;
      labelled += inside ? 1 : 0;
    }
  }
  EXPECT_GT(labelled, 0);
  // float (table) against double (here) can differ only at the threshold itself.
  EXPECT_GE(agree, random.rows * random.cols - 2);
}

// Leave-one-image-out on the two shipped pictures: each fold's model is
// fitted without its held-out image (its counts are exactly those of the fit
// on the other picture alone, scored on the held-out one, and not those of the
// fit on both), the base's morphology is kept, and the pooled counts are the
// folds' sum.
TEST(SegmentationFit, CrossValidationFitsEachFoldWithoutItsHeldOutImage) {
  const std::vector<LabelledImage> images{Shipped(0), Shipped(1)};
  SegmentationParams base;
  base.open_kernel = 1;
  base.min_blob_area = 5;
  for (const char* model : {"hsv", "gmm"}) {
    SegmentationFitOptions options;
    options.model = model;
    const CrossValidation cv = CrossValidateSegmentation(images, options, base);
    ASSERT_EQ(cv.folds.size(), 2u) << model;
    const SegmentationParams on_both = FitSegmentation(images, options, base);
    SegmentationScore sum;
    for (std::size_t held_out = 0; held_out < 2; ++held_out) {
      const LabelledImage& test = images[held_out];
      const CrossValidationFold& fold = cv.folds[held_out];
      EXPECT_EQ(fold.held_out, test.name);
      const SegmentationScore alone = ScoreOn(test, FitSegmentation({images[1 - held_out]}, options, base));
      EXPECT_EQ(fold.score.true_positive, alone.true_positive) << model << " " << held_out;
      EXPECT_EQ(fold.score.false_positive, alone.false_positive) << model << " " << held_out;
      EXPECT_EQ(fold.score.false_negative, alone.false_negative) << model << " " << held_out;
      EXPECT_EQ(fold.score.labelled, alone.labelled) << model << " " << held_out;
      const SegmentationScore in_sample = ScoreOn(test, on_both);
      EXPECT_NE(fold.score.labelled, in_sample.labelled) << model << " " << held_out << ": the fit on both images?";
      std::printf("%s: held out %zu: precision %.3f recall %.3f (fitted on both: %.3f, %.3f)\n", model, held_out,
                  fold.score.Precision(), fold.score.Recall(), in_sample.Precision(), in_sample.Recall());
      sum += fold.score;
    }
    EXPECT_EQ(cv.pooled.true_positive, sum.true_positive);
    EXPECT_EQ(cv.pooled.false_positive, sum.false_positive);
    EXPECT_EQ(cv.pooled.false_negative, sum.false_negative);
    EXPECT_EQ(cv.pooled.labelled, sum.labelled);
  }
  EXPECT_THROW(CrossValidateSegmentation({images[0]}, SegmentationFitOptions(), base), InputError);
}

TEST(SegmentationFit, BadImagesAndFilesAreRefusedWithTheirName) {
  const std::string color = kFruit + "0_color.png";
  cv::imwrite(TempPath("small_mask.png"), cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
  cv::imwrite(TempPath("rgb_mask.png"), cv::Mat(240, 320, CV_8UC3, cv::Scalar(255, 255, 255)));
  cv::imwrite(TempPath("all_object_mask.png"), cv::Mat(240, 320, CV_8UC1, cv::Scalar(255)));
  const std::pair<std::string, std::string> cases[] = {
      {TempPath("small_mask.png"), "small_mask.png: the mask is 10x10 but "},
      {TempPath("rgb_mask.png"), "rgb_mask.png: the mask must be 8-bit single-channel"},
      {TempPath("all_object_mask.png"), "all_object_mask.png: no non-object pixel (0)"},
      {TempPath("absent.png"), "absent.png: cannot read the mask"}};
  for (const auto& [mask, message] : cases) {
    try {
      LoadLabelledImage(color, mask);
      ADD_FAILURE() << mask;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  const std::pair<std::string, std::string> files[] = {
      {"model: lut\n", ":1: model must be hsv or gmm, got 'lut'"},
      {"model: gmm\n", "gmm object must have 1 to 64 components, got 0"},
      {"model: gmm\ngmm:\n  object:\n    - {weight: 1, mean: [1, 2, 3], covariance: [1, 0, 0, 1, 0, -1]}\n",
       ":4: gmm object[0] covariance must be symmetric positive definite"},
      {"model: gmm\ngmm:\n  object:\n    - {weight: 1, mean: [1, 2, 1e300], covariance: [1, 0, 0, 1, 0, 1]}\n",
       ":4: gmm object[0] mean must be within 1e4 of 0"},
      {"model: gmm\ngmm:\n  object:\n    - {weight: 1, mean: [1, 2], covariance: [1, 0, 0, 1, 0, 1]}\n",
       ":4: gmm: object[0]: mean: expected a list of 3 numbers"},
      {"model: gmm\ngmm:\n  colour: lab\n", ":3: gmm: unknown field 'colour'"},
      {"saturation_min: 100\nsaturation_max: 90\n", "bad.yaml: saturation_max must be in [saturation_min (100), 255], got 90"}};
  // A maximum may come before its minimum.
  std::ofstream(TempPath("order.yaml")) << "saturation_max: 100\nsaturation_min: 50\nvalue_max: 90\nvalue_min: 10\n";
  const SegmentationParams ordered = LoadSegmentationParams(TempPath("order.yaml"));
  EXPECT_EQ(ordered.saturation_max, 100);
  EXPECT_EQ(ordered.value_min, 10);
  // A fit needs pixels of both classes.
  LabelledImage all_object = Shipped(0);
  all_object.mask.setTo(255);
  EXPECT_THROW(FitSegmentation({all_object}, SegmentationFitOptions(), SegmentationParams()), InputError);
  for (const auto& [text, message] : files) {
    std::ofstream(TempPath("bad.yaml")) << text;
    try {
      LoadSegmentationParams(TempPath("bad.yaml"));
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(SegmentationFit, ScoreCountsEachKindOfPixel) {
  cv::Mat mask(1, 6, CV_8UC1), labels(1, 6, CV_8UC1);
  const std::uint8_t m[] = {255, 255, 0, 0, 128, 128}, l[] = {255, 0, 255, 0, 255, 0};
  for (int i = 0; i < 6; ++i) mask.at<std::uint8_t>(0, i) = m[i], labels.at<std::uint8_t>(0, i) = l[i];
  const SegmentationScore s = ScoreSegmentation(labels, mask);
  EXPECT_EQ(s.true_positive, 1);
  EXPECT_EQ(s.false_positive, 1);
  EXPECT_EQ(s.false_negative, 1);
  EXPECT_EQ(s.labelled, 3);
  EXPECT_DOUBLE_EQ(s.Precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.Recall(), 0.5);
  EXPECT_TRUE(std::isnan(SegmentationScore().Precision()));
}

}  // namespace
}  // namespace unveil
