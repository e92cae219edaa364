#include "sim/study/scene_result.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace unveil {

void FillFromLoop(const ServoLoopResult& loop, SceneResult* r, const std::vector<std::string>& body_names) {
  r->steps = static_cast<int>(loop.steps);
  r->settled = loop.settled;
  r->duration = loop.duration;
  r->final_distance_roi = loop.final_pose.dist_roi;
  r->final_theta = loop.final_pose.theta;
  r->min_r_hat = loop.metrics.min_r_hat;
  r->saturated_steps = static_cast<int>(loop.metrics.saturated_steps);
  r->max_linear_speed = loop.metrics.max_linear_speed;
  r->max_angular_speed = loop.metrics.max_angular_speed;
  r->path_length = loop.metrics.path_length;
  r->max_roll_change = loop.metrics.max_roll_change;
  r->nearest_obstacle = loop.metrics.nearest_obstacle;
  r->time_to_unveil = loop.metrics.time_to_unveil;
  r->frames = static_cast<int>(loop.frames);
  r->controller_time_s = loop.controller_time_s;
  r->frame_time_s = loop.frame_time_s;
  r->frame_time_max_s = loop.frame_time_max_s;
  r->joint_limit_steps = loop.metrics.joint_limit_steps;
  r->safety_changed_steps = loop.metrics.safety_changed_steps;
  r->safety_infeasible_steps = loop.metrics.safety_infeasible_steps;
  r->safety_map_time_s = loop.safety_map_time_s;
  r->safety_filter_time_s = loop.safety_filter_time_s;
  if (const auto& c = loop.metrics.collisions) {
    r->collisions = c->Summary();
    r->body_clearance = c->min_clearance;
    r->body_names = body_names;
    if (r->body_names.size() != r->body_clearance.size()) {
      throw std::logic_error("FillFromLoop: " + std::to_string(body_names.size()) + " body names for " +
                             std::to_string(r->body_clearance.size()) + " bodies");
    }
  }
}

const FieldTable<BodyClearanceRow>& BodyClearanceFields() {
  using B = BodyClearanceRow;
  static const FieldTable<BodyClearanceRow> table = [] {
    FieldTable<BodyClearanceRow> t = {MemberField("seed", "", &B::seed)};
    Field<B> body;
    body.name = "body";
    body.get = [](const B& b) -> FieldValue { return b.body; };
    body.set = [](const std::string& cell, B* b) {
      b->body = cell;
      return !cell.empty();
    };
    t.push_back(body);
    for (int c = 0; c <= kObjectClassCount; ++c) {  // the classes, then the robot itself
      Field<B> field;
      field.name = "clearance_" + (c < kObjectClassCount ? ObjectClassNames()[static_cast<std::size_t>(c)] : "self");
      field.unit = "m";
      const std::size_t i = static_cast<std::size_t>(c);
      const bool self = c == kObjectClassCount;
      field.get = [i, self](const B& b) -> FieldValue { return self ? b.clearance.to_self : b.clearance.to_class[i]; };
      field.set = [i, self](const std::string& cell, B* b) {
        return ParseCell(cell, self ? &b->clearance.to_self : &b->clearance.to_class[i]);
      };
      t.push_back(field);
    }
    return t;
  }();
  return table;
}

std::vector<BodyClearanceRow> BodyClearanceRows(const std::vector<SceneResult>& results) {
  std::vector<BodyClearanceRow> rows;
  for (const SceneResult& r : results) {
    for (std::size_t b = 0; b < r.body_clearance.size(); ++b) rows.push_back({r.seed, r.body_names[b], r.body_clearance[b]});
  }
  return rows;
}

StudyTiming TimingOf(const std::vector<SceneResult>& results, double wall_time_s) {
  StudyTiming timing;
  timing.wall_time_s = wall_time_s;
  for (const SceneResult& r : results) {
    timing.controller_time_s += r.controller_time_s;
    timing.frame_time_s += r.frame_time_s;
    timing.frame_time_max_s = std::max(timing.frame_time_max_s, r.frame_time_max_s);
    timing.safety_map_time_s += r.safety_map_time_s;
    timing.safety_filter_time_s += r.safety_filter_time_s;
  }
  return timing;
}

const FieldTable<SceneResult>& SceneResultFields() {
  using R = SceneResult;
  // Bound to the members: scenes.csv reads back into the results (--merge).
  static const FieldTable<SceneResult> table = {
      MemberField("seed", "", &R::seed),
      MemberField("initial_visible", "", &R::initial_visible),
      MemberField("final_visible", "", &R::final_visible),
      MemberField("duration_s", "s", &R::duration),
      MemberField("settled", "", &R::settled),
      MemberField("success", "", &R::success),
      MemberField("min_r_hat", "m", &R::min_r_hat),
      MemberField("final_distance_roi", "m", &R::final_distance_roi),
      MemberField("final_theta", "rad", &R::final_theta),
      MemberField("max_linear_speed", "m/s", &R::max_linear_speed),
      MemberField("max_angular_speed", "rad/s", &R::max_angular_speed),
      MemberField("saturated_steps", "", &R::saturated_steps),
      MemberField("steps", "", &R::steps),
      MemberField("path_length", "m", &R::path_length),
      MemberField("max_roll_change", "rad", &R::max_roll_change),
      MemberField("nearest_obstacle", "m", &R::nearest_obstacle),
      MemberField("time_to_unveil", "s", &R::time_to_unveil),
      MemberField("frames", "", &R::frames),
  };
  static const FieldTable<SceneResult> with_collisions = [] {
    FieldTable<SceneResult> t = table;
    for (Field<R>& f : OptionalPartFields(CollisionSummaryFields(), &R::collisions)) t.push_back(std::move(f));
    t.push_back(MemberField("joint_limit_steps", "", &R::joint_limit_steps));
    t.push_back(MemberField("safety_changed_steps", "", &R::safety_changed_steps));
    t.push_back(MemberField("safety_infeasible_steps", "", &R::safety_infeasible_steps));
    return t;
  }();
  return with_collisions;
}

StudySummary Summarize(const std::vector<SceneResult>& results, const StudyTiming& timing) {
  StudySummary summary;
  summary.scenes = static_cast<int>(results.size());
  summary.wall_time_s = timing.wall_time_s;
  summary.controller_time_s = timing.controller_time_s;
  summary.frame_time_s = timing.frame_time_s;
  summary.compute_frame_max_ms = 1e3 * timing.frame_time_max_s;
  summary.min_r_hat = std::numeric_limits<double>::infinity();
  summary.nearest_obstacle = std::numeric_limits<double>::infinity();
  if (results.empty()) return summary;
  std::vector<double> durations;
  double settled_sum = 0.0;
  int successes = 0;
  long long saturated = 0, steps = 0, frames = 0;
  double unveil_time_sum = 0.0;
  int accounted = 0;  // scenes with the collision accounting
  long long filtered_steps = 0, filtered_frames = 0, changed_steps = 0;  // scenes with the safety filter
  for (const SceneResult& r : results) {
    frames += r.frames;
    if (r.safety_changed_steps) {
      filtered_steps += r.steps;
      filtered_frames += r.frames;
      changed_steps += *r.safety_changed_steps;
    }
    if (r.time_to_unveil) {
      ++summary.scenes_unveiled;
      unveil_time_sum += *r.time_to_unveil;
    }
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
    summary.path_length_mean += r.path_length;
    summary.max_roll_change = std::max(summary.max_roll_change, r.max_roll_change);
    summary.nearest_obstacle = std::min(summary.nearest_obstacle, r.nearest_obstacle);
    if (r.joint_limit_steps) {
      summary.joint_limit_runs = summary.joint_limit_runs.value_or(0) + (*r.joint_limit_steps > 0 ? 1 : 0);
    }
    if (const auto& c = r.collisions) {
      ++accounted;
      const auto least = [&c](std::optional<double>* into, ObjectClass k) {
        const double value = c->clearance[static_cast<std::size_t>(k)];
        *into = std::min(into->value_or(value), value);
      };
      summary.collision_runs = summary.collision_runs.value_or(0) + (c->collision() ? 1 : 0);
      summary.leaf_contact_runs = summary.leaf_contact_runs.value_or(0) + (c->leaf_contact() ? 1 : 0);
      summary.self_collision_runs = summary.self_collision_runs.value_or(0) + (c->self_collision() ? 1 : 0);
      summary.max_penetration = std::max(summary.max_penetration.value_or(0.0), c->max_penetration);
      least(&summary.clearance_rigid, ObjectClass::kRigid);
      least(&summary.clearance_ooi, ObjectClass::kOoi);
      least(&summary.clearance_leaf, ObjectClass::kLeaf);
    }
  }
  if (accounted > 0) {
    summary.collision_run_share = static_cast<double>(*summary.collision_runs) / accounted;
    summary.leaf_contact_run_share = static_cast<double>(*summary.leaf_contact_runs) / accounted;
  }
  const double count = static_cast<double>(results.size());
  summary.success_rate = successes / count;
  summary.saturated_step_fraction = steps > 0 ? static_cast<double>(saturated) / steps : 0.0;
  if (summary.scenes_unveiled > 0) summary.time_to_unveil_mean_s = unveil_time_sum / summary.scenes_unveiled;
  if (steps > 0) summary.compute_step_mean_ms = 1e3 * timing.controller_time_s / static_cast<double>(steps);
  if (frames > 0) summary.compute_frame_mean_ms = 1e3 * timing.frame_time_s / static_cast<double>(frames);
  if (filtered_steps > 0) {
    summary.safety_map_time_s = timing.safety_map_time_s;
    summary.safety_filter_time_s = timing.safety_filter_time_s;
    summary.compute_safety_step_mean_ms = 1e3 * timing.safety_filter_time_s / static_cast<double>(filtered_steps);
    if (filtered_frames > 0) {
      summary.compute_map_update_mean_ms = 1e3 * timing.safety_map_time_s / static_cast<double>(filtered_frames);
    }
    summary.safety_changed_step_fraction = static_cast<double>(changed_steps) / static_cast<double>(filtered_steps);
  }
  summary.initial_visible_mean /= count;
  summary.final_visible_mean /= count;
  summary.path_length_mean /= count;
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

const FieldTable<StudySummary>& StudySummaryFields() {
  using S = StudySummary;
  // A mean over no settled scene is missing (written null), not a number.
  static const FieldTable<StudySummary> table = {
      MemberField("scenes", "", &S::scenes),
      MemberField("success_rate", "", &S::success_rate),
      MemberField("initial_visible_mean", "", &S::initial_visible_mean),
      MemberField("final_visible_mean", "", &S::final_visible_mean),
      MemberField("duration_mean_s", "s", &S::duration_mean_s),
      MemberField("duration_median_s", "s", &S::duration_median_s),
      MemberField("duration_max_s", "s", &S::duration_max_s),
      {"duration_mean_settled_s", "s", 0, [](const S& s) -> FieldValue {
         return std::isnan(s.duration_mean_settled_s) ? FieldValue(kMissing) : FieldValue(s.duration_mean_settled_s);
       }},
      MemberField("unsettled", "", &S::unsettled),
      MemberField("min_r_hat", "m", &S::min_r_hat),
      MemberField("scenes_r_hat_nonpositive", "", &S::scenes_r_hat_nonpositive),
      MemberField("scenes_saturated", "", &S::scenes_saturated),
      MemberField("saturated_step_fraction", "", &S::saturated_step_fraction),
      MemberField("path_length_mean", "m", &S::path_length_mean),
      MemberField("max_roll_change", "rad", &S::max_roll_change),
      MemberField("nearest_obstacle", "m", &S::nearest_obstacle),
      MemberField("scenes_unveiled", "", &S::scenes_unveiled),
      MemberField("time_to_unveil_mean_s", "s", &S::time_to_unveil_mean_s),
      MemberField("collision_runs", "", &S::collision_runs),
      MemberField("collision_run_share", "", &S::collision_run_share),
      MemberField("leaf_contact_runs", "", &S::leaf_contact_runs),
      MemberField("leaf_contact_run_share", "", &S::leaf_contact_run_share),
      MemberField("self_collision_runs", "", &S::self_collision_runs),
      MemberField("joint_limit_runs", "", &S::joint_limit_runs),
      MemberField("max_penetration", "m", &S::max_penetration),
      MemberField("clearance_rigid", "m", &S::clearance_rigid),
      MemberField("clearance_ooi", "m", &S::clearance_ooi),
      MemberField("clearance_leaf", "m", &S::clearance_leaf),
      MemberField("wall_time_s", "s", &S::wall_time_s),
      MemberField("controller_time_s", "s", &S::controller_time_s),
      MemberField("frame_time_s", "s", &S::frame_time_s),
      MemberField("compute_step_mean_ms", "ms", &S::compute_step_mean_ms),
      MemberField("compute_frame_mean_ms", "ms", &S::compute_frame_mean_ms),
      MemberField("compute_frame_max_ms", "ms", &S::compute_frame_max_ms),
      MemberField("safety_changed_step_fraction", "", &S::safety_changed_step_fraction),
      MemberField("safety_map_time_s", "s", &S::safety_map_time_s),
      MemberField("safety_filter_time_s", "s", &S::safety_filter_time_s),
      MemberField("compute_safety_step_mean_ms", "ms", &S::compute_safety_step_mean_ms),
      MemberField("compute_map_update_mean_ms", "ms", &S::compute_map_update_mean_ms),
  };
  return table;
}

TrajectoryWriter::TrajectoryWriter(const std::string& dir, std::uint64_t seed, FieldTable<StepRecord> fields)
    : path_(dir + "/scene_" + std::to_string(seed) + ".csv"),
      out_(OpenOutputFile(path_)),
      writer_(&out_, std::move(fields), path_) {}

}  // namespace unveil
