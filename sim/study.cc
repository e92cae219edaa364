#include "sim/study.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "lib/common/check.h"
#include "sim/se3.h"

namespace unveil {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";  // JSON has no infinity
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::ofstream OpenForWriting(const std::string& path) {
  std::ofstream out(path);
  UNVEIL_THROW_UNLESS(out.good(), path << ": cannot open for writing");
  out << std::setprecision(17);
  return out;
}

}  // namespace

bool FieldOfView::Contains(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 0.0)) return false;
  if (!limited) return true;
  return std::abs(p_C.x()) <= std::tan(0.5 * horizontal_deg * kDegToRad) * p_C.z() &&
         std::abs(p_C.y()) <= std::tan(0.5 * vertical_deg * kDegToRad) * p_C.z();
}

std::string FieldOfView::ToString() const {
  if (!limited) return "none";
  std::ostringstream out;
  out << horizontal_deg << "x" << vertical_deg;
  return out.str();
}

StudyConfig StudyConfig::ForProtocol(const std::string& protocol) {
  StudyConfig config;
  config.protocol = protocol;
  if (protocol == "paper") {
    // Read literally: the occluders are the controller's d_c spheres and the
    // camera sees everything in front of it.
    config.obstacle_radius = config.task.occlusion.d_c;
    config.fov.limited = false;
  } else if (protocol == "calibrated") {
    // Chosen so that the mean initial visibility over seeds 1..100 is close to
    // the paper's 48.09 % (README, "Reproducing the paper's study"): a
    // RealSense-like field of view and larger occluders. The controller keeps
    // the paper's parameters and sees the occluders as a depth camera would,
    // as points on their visible surfaces: with the centres alone it cannot
    // sense them (R = d_c + d_0 puts every visible ray outside the zone).
    config.obstacle_radius = 0.4;
    config.obstacle_model = ObstacleModel::kSurface;
    config.fov.limited = true;
    config.fov.horizontal_deg = 70.0;
    config.fov.vertical_deg = 43.0;
  } else {
    UNVEIL_THROW_UNLESS(false, "--protocol must be 'paper', 'calibrated' or 'vine', got '"
                                   << protocol << "'");
  }
  return config;
}

void StudyConfig::Validate() const {
  UNVEIL_THROW_UNLESS(scenes >= 1, "--scenes must be >= 1, got " << scenes);
  UNVEIL_THROW_UNLESS(points >= 2, "--points must be >= 2, got " << points);
  UNVEIL_THROW_UNLESS(std::isfinite(obstacle_radius) && obstacle_radius > 0.0,
                      "--obstacle-radius must be > 0, got " << obstacle_radius);
  UNVEIL_THROW_UNLESS(std::isfinite(dt) && dt > 0.0 && dt <= 0.1,
                      "--dt must be in (0, 0.1] s, got " << dt);
  UNVEIL_THROW_UNLESS(std::isfinite(t_max) && t_max >= dt && t_max <= 3600.0,
                      "--t-max must be in [dt, 3600] s, got " << t_max);
  UNVEIL_THROW_UNLESS(std::isfinite(settle_threshold) && settle_threshold > 0.0,
                      "--settle-threshold must be > 0, got " << settle_threshold);
  UNVEIL_THROW_UNLESS(std::isfinite(settle_hold) && settle_hold >= 0.0,
                      "--settle-hold must be >= 0 s, got " << settle_hold);
  UNVEIL_THROW_UNLESS(std::isfinite(surface_spacing) && surface_spacing >= 0.01,
                      "--surface-spacing must be >= 0.01 m, got " << surface_spacing);
  UNVEIL_THROW_UNLESS(threads >= 0, "--threads must be >= 0, got " << threads);
  if (fov.limited) {
    UNVEIL_THROW_UNLESS(fov.horizontal_deg > 0.0 && fov.horizontal_deg < 180.0 &&
                            fov.vertical_deg > 0.0 && fov.vertical_deg < 180.0,
                        "--fov angles must be in (0, 180) degrees, got " << fov.ToString());
  }
  task.Validate();
}

std::string ToString(ObstacleModel model) {
  return model == ObstacleModel::kCenters ? "centers" : "surface";
}

ObstacleModel ParseObstacleModel(const std::string& text) {
  if (text == "centers") return ObstacleModel::kCenters;
  if (text == "surface") return ObstacleModel::kSurface;
  UNVEIL_THROW_UNLESS(false, "--obstacle-points must be 'centers' or 'surface', got '"
                                 << text << "'");
  return ObstacleModel::kCenters;
}

ObstacleCloud MakeObstacleCloud(const PaperScene& scene, const StudyConfig& config) {
  ObstacleCloud cloud;
  const auto& centers = scene.obstacle_centers_W;
  if (config.obstacle_model == ObstacleModel::kCenters) {
    cloud.points_W = centers;
    cloud.normals_W.assign(centers.size(), Eigen::Vector3d::Zero());
    cloud.sphere.assign(centers.size(), -1);
    return cloud;
  }
  const double radius = config.obstacle_radius;
  const int count = static_cast<int>(std::ceil(4.0 * M_PI * radius * radius /
                                               (config.surface_spacing * config.surface_spacing)));
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t j = 0; j < centers.size(); ++j) {
    for (int i = 0; i < count; ++i) {  // Fibonacci lattice: near-uniform spacing
      const double z = 1.0 - (2.0 * i + 1.0) / count;
      const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = golden_angle * i;
      const Eigen::Vector3d n(ring * std::cos(phi), ring * std::sin(phi), z);
      cloud.points_W.push_back(centers[j] + radius * n);
      cloud.normals_W.push_back(n);
      cloud.sphere.push_back(static_cast<int>(j));
    }
  }
  return cloud;
}

SettleDetector::SettleDetector(double threshold, int hold_steps)
    : threshold_(threshold), hold_steps_(std::max(1, hold_steps)) {}

bool SettleDetector::Update(int step, double twist_norm) {
  if (settled_) return true;
  if (twist_norm < threshold_) {
    if (quiet_since_ < 0) quiet_since_ = step;
    settled_ = step - quiet_since_ + 1 >= hold_steps_;
  } else {
    quiet_since_ = -1;
  }
  return settled_;
}

Observation Observe(const PaperScene& scene, const ObstacleCloud& cloud,
                    const SceneWorld& world, const FieldOfView& fov,
                    const Eigen::Isometry3d& X_WC) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const Eigen::Vector3d p_WC = X_WC.translation();
  Observation observation;
  observation.p_ooi_C.resize(3, static_cast<Eigen::Index>(scene.ooi_samples_W.size()));
  for (const Eigen::Vector3d& p_W : scene.ooi_samples_W) {
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (!fov.Contains(p_C) || world.IsSegmentBlocked(p_WC, p_W)) continue;
    observation.p_ooi_C.col(observation.visible++) = p_C;
  }
  observation.p_ooi_C.conservativeResize(3, observation.visible);

  observation.p_obstacle_C.resize(3, static_cast<Eigen::Index>(cloud.points_W.size()));
  Eigen::Index kept = 0;
  for (std::size_t k = 0; k < cloud.points_W.size(); ++k) {
    const Eigen::Vector3d& p_W = cloud.points_W[k];
    const Eigen::Vector3d p_C = X_CW * p_W;
    if (cloud.sphere[k] >= 0) {
      // A surface point is seen when it faces the camera, is in view, and no
      // other sphere is hit first on the ray to it. (For a front-facing
      // point the ray's first contact with its own sphere is the point
      // itself; Bullet's single-precision hit point is only compared by body,
      // since it drifts by millimetres at grazing incidence.)
      if (cloud.normals_W[k].dot(p_WC - p_W) <= 0.0 || !fov.Contains(p_C)) continue;
      const Eigen::Vector3d beyond = p_W + 0.01 * (p_W - p_WC).normalized();
      const std::optional<RayHit> hit = world.CastRay(p_WC, beyond);
      if (hit && hit->body != cloud.sphere[k]) continue;
    }
    observation.p_obstacle_C.col(kept++) = p_C;
  }
  observation.p_obstacle_C.conservativeResize(3, kept);
  return observation;
}

void AccumulateStep(const UnveilTask& task, SceneResult* result) {
  const UnveilDiagnostics& d = task.diagnostics();
  if (std::isfinite(d.min_r_hat)) result->min_r_hat = std::min(result->min_r_hat, d.min_r_hat);
  if (d.saturation_scale < 1.0) ++result->saturated_steps;
  result->max_linear_speed = std::max(result->max_linear_speed, task.twist().head<3>().norm());
  result->max_angular_speed = std::max(result->max_angular_speed, task.twist().tail<3>().norm());
}

SceneResult RunScene(const StudyConfig& config, const PaperScene& scene,
                     const std::function<void(const StudyStep&)>& on_step) {
  SceneWorld world;
  for (const Eigen::Vector3d& center : scene.obstacle_centers_W) {
    world.AddSphere(center, config.obstacle_radius);
  }
  const ObstacleCloud cloud = MakeObstacleCloud(scene, config);
  UnveilTaskParams task_params = config.task;
  task_params.control_period = config.dt;
  UnveilTask task(task_params);

  SceneResult result;
  result.seed = scene.seed;
  result.min_r_hat = std::numeric_limits<double>::infinity();
  const double num_points = static_cast<double>(scene.ooi_samples_W.size());
  // Time is counted in whole steps (t = step·dt), so nothing drifts.
  const int max_steps = static_cast<int>(std::floor(config.t_max / config.dt + 1e-9));
  SettleDetector settle(config.settle_threshold,
                        static_cast<int>(std::llround(config.settle_hold / config.dt)));

  Eigen::Isometry3d X_WC = scene.X_WC0;
  int step = 0;
  for (;; ++step) {
    const double t = step * config.dt;
    const Observation observation = Observe(scene, cloud, world, config.fov, X_WC);
    if (step == 0) result.initial_visible = observation.visible / num_points;
    if (step == max_steps) break;  // t = t_max: observe, do not move

    task.setRoiCenter(X_WC.inverse() * scene.roi_center_W);
    task.setPoints(observation.p_ooi_C, observation.p_obstacle_C);
    task.computeControlLaw();
    const Twist& V_C = task.twist();
    if (on_step) on_step(StudyStep{t, X_WC, observation, task});

    AccumulateStep(task, &result);
    if (settle.Update(step, V_C.norm())) break;
    IntegrateBodyTwist(V_C, config.dt, &X_WC);
  }
  result.steps = step;
  result.settled = settle.settled();
  result.duration = result.settled ? settle.quiet_since() * config.dt : config.t_max;

  const Observation final_view = Observe(scene, cloud, world, config.fov, X_WC);
  result.final_visible = final_view.visible / num_points;
  result.success = final_view.visible == static_cast<int>(scene.ooi_samples_W.size());
  const Eigen::Vector3d p_r_C = X_WC.inverse() * scene.roi_center_W;
  result.final_distance_roi = p_r_C.norm();
  result.final_theta = ComputeRegionReaching(config.task.reaching, p_r_C).theta;
  return result;
}

StudySummary Summarize(const std::vector<SceneResult>& results, double wall_time_s) {
  StudySummary summary;
  summary.scenes = static_cast<int>(results.size());
  summary.wall_time_s = wall_time_s;
  summary.min_r_hat = std::numeric_limits<double>::infinity();
  if (results.empty()) return summary;
  std::vector<double> durations;
  double settled_sum = 0.0;
  int successes = 0;
  long long saturated = 0, steps = 0;
  for (const SceneResult& r : results) {
    successes += r.success ? 1 : 0;
    summary.initial_visible_mean += r.initial_visible;
    summary.final_visible_mean += r.final_visible;
    durations.push_back(r.duration);
    if (r.settled) {
      settled_sum += r.duration;
    } else {
      ++summary.unsettled;
    }
    summary.min_r_hat = std::min(summary.min_r_hat, r.min_r_hat);
    if (r.min_r_hat <= 0.0) ++summary.scenes_r_hat_nonpositive;
    if (r.saturated_steps > 0) ++summary.scenes_saturated;
    saturated += r.saturated_steps;
    steps += r.steps;
  }
  const double count = static_cast<double>(results.size());
  summary.success_rate = successes / count;
  summary.saturated_step_fraction = steps > 0 ? static_cast<double>(saturated) / steps : 0.0;
  summary.initial_visible_mean /= count;
  summary.final_visible_mean /= count;
  std::sort(durations.begin(), durations.end());
  double sum = 0.0;
  for (double d : durations) sum += d;
  summary.duration_mean_s = sum / count;
  const std::size_t mid = durations.size() / 2;
  summary.duration_median_s = durations.size() % 2 == 1
                                  ? durations[mid]
                                  : 0.5 * (durations[mid - 1] + durations[mid]);
  summary.duration_max_s = durations.back();
  const int settled = summary.scenes - summary.unsettled;
  summary.duration_mean_settled_s =
      settled > 0 ? settled_sum / settled : std::numeric_limits<double>::quiet_NaN();
  return summary;
}

int ResolvedThreads(const StudyConfig& config) {
  const int threads = config.threads > 0
                          ? config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::min(threads, config.scenes);
}

std::vector<SceneResult> RunStudy(const StudyConfig& config,
                                  const std::function<void(int, int)>& on_progress) {
  config.Validate();
  std::vector<SceneResult> results(static_cast<std::size_t>(config.scenes));
  const int threads = ResolvedThreads(config);

  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int done = 0;
  std::exception_ptr failure;
  auto worker = [&]() {
    for (int i = next++; i < config.scenes; i = next++) {
      try {
        const PaperScene scene = GeneratePaperScene(config.seed + static_cast<std::uint64_t>(i),
                                                    config.points);
        if (config.trajectory_dir.empty()) {
          results[static_cast<std::size_t>(i)] = RunScene(config, scene);
        } else {
          std::ofstream out = OpenForWriting(config.trajectory_dir + "/scene_" +
                                             std::to_string(scene.seed) + ".csv");
          results[static_cast<std::size_t>(i)] = RunScene(config, scene, TrajectoryWriter(&out));
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!failure) failure = std::current_exception();
        next = config.scenes;
        return;
      }
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (on_progress) on_progress(done, config.scenes);
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  } catch (...) {  // could not start a thread: run on the ones we have
  }
  worker();
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

std::function<void(const StudyStep&)> TrajectoryWriter(std::ostream* out) {
  *out << "t,px,py,pz,qw,qx,qy,qz,visible,n,m,active_pairs,min_r_hat,theta,f,"
          "vx,vy,vz,wx,wy,wz\n";
  return [out](const StudyStep& step) {
    const Eigen::Vector3d p = step.X_WC.translation();
    const Eigen::Quaterniond q(step.X_WC.linear());
    const UnveilDiagnostics& d = step.task.diagnostics();
    const Twist& V = step.task.twist();
    *out << step.t << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.w() << ','
         << q.x() << ',' << q.y() << ',' << q.z() << ',' << step.observation.visible << ','
         << d.n << ',' << d.m << ',' << d.active_pairs << ',' << JsonNumber(d.min_r_hat) << ','
         << d.theta << ',' << d.f;
    for (int i = 0; i < 6; ++i) *out << ',' << V[i];
    *out << '\n';
  };
}

void WriteScenesCsv(const std::string& path, const std::vector<SceneResult>& results) {
  std::ofstream out = OpenForWriting(path);
  out << "seed,initial_visible,final_visible,duration_s,settled,success,min_r_hat,"
         "final_distance_roi,final_theta,max_linear_speed,max_angular_speed,saturated_steps,"
         "steps\n";
  for (const SceneResult& r : results) {
    out << r.seed << ',' << r.initial_visible << ',' << r.final_visible << ','
        << r.duration << ',' << (r.settled ? 1 : 0) << ',' << (r.success ? 1 : 0) << ','
        << JsonNumber(r.min_r_hat) << ',' << r.final_distance_roi << ',' << r.final_theta << ','
        << r.max_linear_speed << ',' << r.max_angular_speed << ',' << r.saturated_steps << ','
        << r.steps << '\n';
  }
  UNVEIL_THROW_UNLESS(out.good(), path << ": write failed");
}

void WriteSummaryJson(const std::string& path, const StudySummary& s,
                      const std::string& parameters_json) {
  std::ofstream out = OpenForWriting(path);
  out << "{\n"
      << "  \"scenes\": " << s.scenes << ",\n"
      << "  \"success_rate\": " << JsonNumber(s.success_rate) << ",\n"
      << "  \"initial_visible_mean\": " << JsonNumber(s.initial_visible_mean) << ",\n"
      << "  \"final_visible_mean\": " << JsonNumber(s.final_visible_mean) << ",\n"
      << "  \"duration_mean_s\": " << JsonNumber(s.duration_mean_s) << ",\n"
      << "  \"duration_median_s\": " << JsonNumber(s.duration_median_s) << ",\n"
      << "  \"duration_max_s\": " << JsonNumber(s.duration_max_s) << ",\n"
      << "  \"duration_mean_settled_s\": " << JsonNumber(s.duration_mean_settled_s) << ",\n"
      << "  \"unsettled\": " << s.unsettled << ",\n"
      << "  \"min_r_hat\": " << JsonNumber(s.min_r_hat) << ",\n"
      << "  \"scenes_r_hat_nonpositive\": " << s.scenes_r_hat_nonpositive << ",\n"
      << "  \"scenes_saturated\": " << s.scenes_saturated << ",\n"
      << "  \"saturated_step_fraction\": " << JsonNumber(s.saturated_step_fraction) << ",\n"
      << "  \"wall_time_s\": " << JsonNumber(s.wall_time_s) << ",\n"
      << "  \"parameters\": {\n" << parameters_json << "  }\n"
      << "}\n";
  UNVEIL_THROW_UNLESS(out.good(), path << ": write failed");
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\u%04x", ch);
      out += buffer;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string TaskParametersJson(const UnveilTaskParams& p) {
  std::ostringstream out;
  out << "    \"d_c\": " << JsonNumber(p.occlusion.d_c) << ",\n"
      << "    \"d_0\": " << JsonNumber(p.occlusion.d_0) << ",\n"
      << "    \"k\": " << JsonNumber(p.occlusion.k) << ",\n"
      << "    \"k_p\": " << JsonNumber(p.reaching.k_p) << ",\n"
      << "    \"k_o\": " << JsonNumber(p.reaching.k_o) << ",\n"
      << "    \"roi_radius\": " << JsonNumber(p.reaching.roi_radius) << ",\n"
      << "    \"filter_pole\": " << JsonNumber(p.filter_pole) << ",\n"
      << "    \"max_linear_speed\": " << JsonNumber(p.max_linear_speed) << ",\n"
      << "    \"max_angular_speed\": " << JsonNumber(p.max_angular_speed) << ",\n"
      << "    \"r_hat_floor_ratio\": " << JsonNumber(p.occlusion.r_hat_floor_ratio) << ",\n"
      << "    \"pivot_lever_ratio\": " << JsonNumber(p.occlusion.pivot_lever_ratio) << ",\n"
      << "    \"input_timeout\": " << JsonNumber(p.input_timeout) << "\n";
  return out.str();
}

void WriteSummaryJson(const std::string& path, const StudyConfig& config,
                      const StudySummary& s) {
  std::ostringstream out;
  out << std::setprecision(17)
      << "    \"protocol\": \"" << config.protocol << "\",\n"
      << "    \"params_file\": " << JsonString(config.params_file) << ",\n"
      << "    \"seed\": " << config.seed << ",\n"
      << "    \"points\": " << config.points << ",\n"
      << "    \"obstacles\": 5,\n"
      << "    \"obstacle_radius\": " << JsonNumber(config.obstacle_radius) << ",\n"
      << "    \"fov\": \"" << config.fov.ToString() << "\",\n"
      << "    \"obstacle_points\": \"" << ToString(config.obstacle_model) << "\",\n"
      << "    \"surface_spacing\": " << JsonNumber(config.surface_spacing) << ",\n"
      << "    \"dt\": " << JsonNumber(config.dt) << ",\n"
      << "    \"t_max\": " << JsonNumber(config.t_max) << ",\n"
      << "    \"settle_threshold\": " << JsonNumber(config.settle_threshold) << ",\n"
      << "    \"settle_hold\": " << JsonNumber(config.settle_hold) << ",\n"
      << "    \"threads\": " << ResolvedThreads(config) << ",\n"
      << TaskParametersJson(config.task);
  WriteSummaryJson(path, s, out.str());
}

}  // namespace unveil
