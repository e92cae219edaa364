/// unveil-fit-segmentation: fits the segmentation's colour model to labelled
/// images and writes the YAML every program reads with --segmentation.
///
///   unveil-fit-segmentation --image A.png --mask A_mask.png [--image B.png --mask B_mask.png ...]
///       --model hsv|gmm --out fitted.yaml [--overlays DIR] [--test-image C.png --test-mask C_mask.png ...]
///       [--no-cross-validate]
///   unveil-fit-segmentation --segmentation fitted.yaml --test-image C.png --test-mask C_mask.png
///       (scores a file without fitting)
///
/// A mask is 8-bit, the image's size: 255 = object, 0 = not, other = ignored
/// (scripts/box_masks.py makes them from box annotations). Prints, as CSV
/// through the field table, the pixel precision and recall of the fitted
/// segmentation (morphology included) on each image, on all the fitting
/// images, and on all the test images; with two or more fitting images, also
/// the leave-one-image-out cross-validation of the fit (lib/perception/
/// segmentation_fit.h: each image scored by the model fitted on the others;
/// set "cross-validation", one row per held-out image and their pooled "all"),
/// unless --no-cross-validate. --overlays DIR writes, per image,
/// NAME_overlay.png (lib/perception/segmentation_fit.h: the object outlined,
/// hits green, false positives magenta, misses cyan) and NAME_labels.png
/// (the segmentation itself, 255 = labelled).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "app/cli.h"
#include "lib/common/field_table.h"
#include "lib/perception/segmentation.h"
#include "lib/perception/segmentation_fit.h"

namespace {

struct ScoreRow {
  std::string set;    // fit | test | cross-validation
  std::string image;  // a path (for cross-validation: the held-out image), or "all"
  unveil::SegmentationScore score;
};

unveil::FieldTable<ScoreRow> ScoreFields() {
  using unveil::FieldValue;
  return {
      {"set", "", 0, [](const ScoreRow& r) { return FieldValue(r.set); }},
      {"image", "", 0, [](const ScoreRow& r) { return FieldValue(r.image); }},
      {"labelled_px", "", 0, [](const ScoreRow& r) { return FieldValue(static_cast<long long>(r.score.labelled)); }},
      {"true_positive_px", "", 0,
       [](const ScoreRow& r) { return FieldValue(static_cast<long long>(r.score.true_positive)); }},
      {"false_positive_px", "", 0,
       [](const ScoreRow& r) { return FieldValue(static_cast<long long>(r.score.false_positive)); }},
      {"missed_px", "", 0, [](const ScoreRow& r) { return FieldValue(static_cast<long long>(r.score.false_negative)); }},
      {"precision", "", 3, [](const ScoreRow& r) { return FieldValue(r.score.Precision()); }},
      {"recall", "", 3, [](const ScoreRow& r) { return FieldValue(r.score.Recall()); }},
  };
}

std::vector<unveil::LabelledImage> LoadPairs(const std::vector<std::string>& images,
                                             const std::vector<std::string>& masks, const char* image_flag,
                                             const char* mask_flag) {
  UNVEIL_THROW_UNLESS(images.size() == masks.size(), "each " << image_flag << " needs its " << mask_flag << " (got "
                                                             << images.size() << " and " << masks.size() << ")");
  std::vector<unveil::LabelledImage> out;
  for (std::size_t i = 0; i < images.size(); ++i) out.push_back(unveil::LoadLabelledImage(images[i], masks[i]));
  return out;
}

struct Flags {
  std::vector<std::string> images, masks, test_images, test_masks;
  std::optional<std::string> model, out, overlays, segmentation;
  bool no_cross_validate = false;
  unveil::SegmentationFitOptions options;
};

int Run(Flags& f) {
  UNVEIL_THROW_UNLESS(f.model || f.segmentation, "give --model to fit, or --segmentation FILE to score it");
  UNVEIL_THROW_UNLESS(!f.model || (!f.images.empty() && f.out), "--model needs at least one --image/--mask and --out");
  UNVEIL_THROW_UNLESS(f.model || !f.test_images.empty() || !f.images.empty(), "nothing to score: give --test-image");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<unveil::LabelledImage> fit_set = LoadPairs(f.images, f.masks, "--image", "--mask");
  const std::vector<unveil::LabelledImage> test_set = LoadPairs(f.test_images, f.test_masks, "--test-image", "--test-mask");
  // The base's depth cleaning goes into the fitted file unchanged.
  unveil::DepthCleaning cleaning;
  const unveil::SegmentationParams base =
      f.segmentation ? unveil::LoadSegmentationParams(*f.segmentation, unveil::SegmentationParams(), &cleaning)
                   : unveil::SegmentationParams();
  unveil::SegmentationParams params = base;
  if (f.model) {
    f.options.model = *f.model;
    unveil::SegmentationFitReport report;
    params = unveil::FitSegmentation(fit_set, f.options, base, &report);
    unveil::SaveSegmentationParams(*f.out, params, cleaning.any() ? &cleaning : nullptr);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr,
                 "unveil-fit-segmentation: %s fitted on %zu image(s) (%lld object, %lld other pixels): "
                 "F%.2g of the colour rule %.4f; %.2f s with reading; wrote %s\n",
                 f.options.model.c_str(), fit_set.size(), static_cast<long long>(report.object_pixels),
                 static_cast<long long>(report.other_pixels), f.options.beta, report.objective, seconds, f.out->c_str());
  }
  if (f.overlays) std::filesystem::create_directories(*f.overlays);
  std::set<std::string> names;  // two f.images of one name (in two folders) get NAME and NAME_2
  unveil::CsvTableWriter<ScoreRow> table(&std::cout, ScoreFields(), "standard output");
  for (const auto* set : {&fit_set, &test_set}) {
    const std::string name = set == &fit_set ? "fit" : "test";
    ScoreRow all{name, "all", {}};
    for (const unveil::LabelledImage& image : *set) {
      const cv::Mat labels = unveil::Segment(image.bgr, params);
      const ScoreRow row{name, image.name, unveil::ScoreSegmentation(labels, image.mask)};
      table.Write(row);
      all.score += row.score;
      if (f.overlays) {
        const std::string stem_name = std::filesystem::path(image.name).stem().string();
        std::string name = stem_name;
        for (int n = 2; !names.insert(name).second; ++n) name = stem_name + "_" + std::to_string(n);
        const std::string stem = *f.overlays + "/" + name;
        UNVEIL_THROW_UNLESS(cv::imwrite(stem + "_overlay.png", unveil::SegmentationOverlay(image.bgr, image.mask, labels)),
                            stem << "_overlay.png: cannot write");
        UNVEIL_THROW_UNLESS(cv::imwrite(stem + "_labels.png", labels), stem << "_labels.png: cannot write");
      }
    }
    if (set->size() > 1) table.Write(all);
  }
  if (f.model && fit_set.size() >= 2 && !f.no_cross_validate) {
    const auto cv_start = std::chrono::steady_clock::now();
    const unveil::CrossValidation validation = unveil::CrossValidateSegmentation(fit_set, f.options, base);
    for (const unveil::CrossValidationFold& fold : validation.folds) {
      table.Write({"cross-validation", fold.held_out, fold.score});
    }
    table.Write({"cross-validation", "all", validation.pooled});
    std::fprintf(stderr, "unveil-fit-segmentation: cross-validated (each of the %zu images held out of a fit): %.2f s\n",
                 fit_set.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - cv_start).count());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"unveil-fit-segmentation: fit the segmentation's colour model to labelled images"};
  Flags f;
  unveil::SegmentationFitOptions& options = f.options;
  app.add_option("--image", f.images, "a colour image to fit on (repeatable, each with its --mask)");
  app.add_option("--mask", f.masks, "its mask PNG: 255 object, 0 not, other values ignored");
  app.add_option("--test-image", f.test_images, "an image to score only, not fit on (repeatable, with --test-mask)");
  app.add_option("--test-mask", f.test_masks, "its mask");
  app.add_option("--model", f.model, "hsv (two hue bands, saturation and value ranges) or gmm (Gaussian mixtures in Lab)");
  app.add_option("--segmentation", f.segmentation,
                 "a segmentation YAML: the base whose morphology the fit keeps, or, without --model, the file to score");
  app.add_option("--out", f.out, "the fitted YAML to write");
  app.add_option("--overlays", f.overlays, "a folder for NAME_overlay.png and NAME_labels.png of every image");
  app.add_option("--beta", options.beta, "the fit's criterion F-beta: beta < 1 weighs precision above recall")
      ->capture_default_str();
  app.add_option("--object-components", options.object_components, "gmm: components of the object's mixture")
      ->capture_default_str();
  app.add_option("--other-components", options.other_components, "gmm: components of the other colours' mixture")
      ->capture_default_str();
  app.add_option("--seed", options.seed, "gmm: the seed of EM's initialisation")->capture_default_str();
  app.add_flag("--no-cross-validate", f.no_cross_validate,
               "skip the leave-one-image-out score of two or more --image (it costs one more fit per image)");
  return unveil::RunCli("unveil-fit-segmentation", app, argc, argv, [&f]() { return Run(f); });
}
