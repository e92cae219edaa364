#pragma once
/// @file
/// What `unveil-study` runs, as a library: the protocols by name (their
/// defaults read from their own config structs), a study request (the
/// flags as given: what is not given keeps the protocol's default), one
/// study, the merge of its shards, and the --compare grid of controllers
/// and protocols. The program parses flags into a StudyRequest and plots.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/safety/safety_flags.h"
#include "sim/study/scene_result.h"

namespace unveil {

/// A study protocol (--protocol NAME) and its defaults.
struct StudyProtocol {
  std::string name;
  std::string help;
  /// Renders a scene through the camera (the vine families): the
  /// controllers that score views can run on it.
  bool renders_scene{false};
  int scenes{0};                 ///< default --scenes
  double t_max{0.0};             ///< default --t-max (s)
  double settle_threshold{0.0};  ///< default --settle-threshold
  double settle_hold{0.0};       ///< default --settle-hold (s)
};
/// Every protocol: paper, calibrated, vine, vine-dense, vine-noisy, plant-capsicum, plant-vine, scene.
const std::vector<StudyProtocol>& StudyProtocols();
/// The protocol named `name`, or nullptr.
const StudyProtocol* FindStudyProtocol(const std::string& name);
/// "'paper', 'calibrated', ... or 'vine-noisy'", for messages.
std::string StudyProtocolNames();
/// "paper 100, calibrated 100, vine 10, ...": one default of every protocol,
/// for the help text (`value` picks it).
std::string PerProtocol(const std::function<double(const StudyProtocol&)>& value);
/// Every registered controller and its variants (nbv-oracle), comma-separated
/// (--controllers' default).
std::string EveryController();

/// The scenes of each cell of --compare unless --scenes is given.
inline constexpr int kComparisonScenes = 100;

/// The flags of a study, as given.
struct StudyRequest {
  std::string protocol{"paper"};
  std::string out;
  std::optional<int> scenes, points, threads;
  std::optional<long long> seed;
  std::optional<double> obstacle_radius, dt, t_max, settle_threshold, settle_hold;
  std::optional<double> max_linear_speed, max_angular_speed, filter_pole;
  std::optional<std::string> fov, obstacle_points, params, perception, controller;
  std::string scene;  ///< the vine families' scene file
  /// The start's range (plant families, scene): "MIN,MAX" m, deg, "X,Y,Z", fraction.
  std::optional<std::string> start_distance, start_direction;
  std::optional<double> start_angle, start_visible_max;
  std::optional<double> surface_spacing;
  SafetyFlags safety;  ///< the closed-loop protocols' safety filter
  bool trajectories{false};
  bool quiet{false};  ///< no progress display
  std::optional<std::string> shard;
  std::vector<std::string> merge;
  bool compare{false};
  std::string controllers{EveryController()};
  std::string protocols{"calibrated,vine,vine-dense,vine-noisy"};
};

/// One study of request.protocol: writes OUT/scenes.csv and summary.json,
/// prints its summary on stdout, and returns it. Throws InputError naming
/// the flag for a bad or meaningless flag.
StudySummary RunStudyRequest(const StudyRequest& request);
/// The parts made with --shard in request.merge, put back together into
/// request.out: the same files as one run (but the wall time, their sum).
StudySummary MergeStudyRequest(const StudyRequest& request);
/// Every controller of request.controllers on every protocol of
/// request.protocols, with the same scenes and seeds: each study in
/// OUT/PROTOCOL_CONTROLLER, and the table of their summaries in
/// OUT/comparison.csv and comparison.md. A controller that scores views is
/// skipped (one line on stderr) on a protocol that renders no scene.
void RunComparisonRequest(const StudyRequest& request);

}  // namespace unveil
