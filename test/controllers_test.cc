// The controllers of --controller (the registry's), in the task's shell.
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "lib/common/check.h"
#include "lib/controller/mts.h"
#include "lib/controller/nbv.h"
#include "lib/controller/registry.h"
#include "lib/controller/unveil_plus.h"
#include "lib/controller/unveil_task.h"
#include "test/task_test_util.h"

namespace unveil {
namespace {

// A cloud where v_c2 acts: two OOI points, obstacles near their rays.
const Eigen::Vector3d kRoi(0.4, -0.2, 3.0);
const Points3 kOoi = Cols({{0, 0, 2}, {0.1, 0.05, 2.2}});
const Points3 kObstacles = Cols({{0.15, 0, 1}, {0.2, 0.1, 1.3}});

UnveilPlusParams& Plus(UnveilTaskParams& p) { return p.own.Of<UnveilPlusParams>("unveil+"); }
MtsParams& Mts(UnveilTaskParams& p) { return p.own.Of<MtsParams>("mts"); }
NbvParams& Nbv(UnveilTaskParams& p) { return p.own.Of<NbvParams>("nbv"); }

// unveil+ without the parts that always act (the trimmed rays move every
// pivot, the roll hold replaces v_c2's ω_z), and remembering a point at its
// first sighting: the memory, search and margin against the paper's twist.
UnveilTaskParams PlusWithoutTrimOrRoll() {
  UnveilTaskParams params = Unfiltered("unveil+");
  Plus(params).trim = false;
  Plus(params).roll = false;
  Plus(params).memory_sightings = 1;
  return params;
}

TEST(Controllers, TheRegistryNamesEachOnce) {
  std::set<std::string> names;
  for (const ControllerEntry& e : Controllers()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_EQ(FindController(e.name), &e);
    EXPECT_EQ(e.name.find('-'), std::string::npos) << e.name;
  }
  for (const char* name : {"reach", "paper", "unveil+", "mts", "nbv"}) EXPECT_EQ(names.count(name), 1u) << name;
  EXPECT_EQ(FindController("nbw"), nullptr);
  EXPECT_EQ(UnveilTaskParams().controller, "paper");  // nothing published changes
  UnveilTaskParams params;
  EXPECT_THROW(ApplyControllerSpec("nbw", &params.controller, &params.own), InputError);
  EXPECT_THROW(ApplyControllerSpec("unveil+-wings", &params.controller, &params.own), InputError);
  ApplyControllerSpec("unveil+-memory-trim", &params.controller, &params.own);
  EXPECT_EQ(params.controller, "unveil+");
  EXPECT_FALSE(Plus(params).memory);
  EXPECT_FALSE(Plus(params).trim);
  EXPECT_TRUE(Plus(params).search);
  EXPECT_FALSE(FindController("nbv")->NeedsScene(FindController("nbv")->defaults));  // it scores its map
  ApplyControllerSpec("nbv-oracle", &params.controller, &params.own);
  EXPECT_TRUE(FindController("nbv")->NeedsScene(params.own.at("nbv")));
  EXPECT_TRUE(FindController("mts")->NeedsScene(FindController("mts")->defaults));
  EXPECT_FALSE(FindController("unveil+")->NeedsScene(FindController("unveil+")->defaults));
}

// reach: v_c1 alone; the cloud's points are counted, nothing else.
TEST(Controllers, ReachIsRegionReachingAlone) {
  UnveilTask task(Unfiltered("reach"));
  task.setRoiCenter(kRoi);
  task.setPoints(kOoi, kObstacles);
  const Twist V = ToTwist(task.computeControlLaw());
  EXPECT_EQ(V, ComputeRegionReaching(task.params().reaching, kRoi).v_c1);
  EXPECT_EQ(task.v_c2(), Twist::Zero());
  EXPECT_EQ(task.diagnostics().n, 2);
  EXPECT_EQ(task.diagnostics().m, 2);
  EXPECT_EQ(task.diagnostics().active_pairs, 0);
}

// unveil+ gives the paper's twist, bit for bit, whenever OOI points are in
// view, none remembered is hidden, the roll is at its reference and no
// obstacle is within the margin: here over 50 cycles with the camera still,
// two clouds, the second showing the same OOI points.
// (PlusWithoutTrimOrRoll(): those two are never idle.)
TEST(Controllers, UnveilPlusIsThePaperWhenItsPartsAreIdle) {
  UnveilTask paper(Unfiltered("paper")), plus(PlusWithoutTrimOrRoll());
  const Eigen::Isometry3d X_WC = Eigen::Translation3d(0.3, -0.1, 0.2) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY());
  for (UnveilTask* task : {&paper, &plus}) {
    for (int cycle = 0; cycle < 50; ++cycle) {
      if (cycle % 25 == 0) task->setPointsAt(X_WC, kOoi, kObstacles);
      task->setRoiCenter(kRoi);
      task->setCameraPose(X_WC);
      task->computeControlLaw();
    }
  }
  EXPECT_EQ(plus.twist(), paper.twist());
  EXPECT_EQ(plus.diagnostics().Own("hidden_pivots"), 0);
  EXPECT_FALSE(plus.diagnostics().Own("searching"));
  EXPECT_EQ(plus.diagnostics().Own("roll"), 0.0);
  EXPECT_GT(plus.diagnostics().Own("remembered"), 0);
}

// (a) A point seen, then hidden (the next cloud shows no OOI point but an
// obstacle beside its ray): the paper has nothing left to act on, unveil+
// keeps the remembered point as a pivot, in the new camera frame, and v_c2
// acts as the paper's would on that point.
TEST(Controllers, MemoryCarriesAPointThroughAnOcclusion) {
  const UnveilTaskParams params = PlusWithoutTrimOrRoll();
  UnveilTask paper(Unfiltered("paper")), plus(params);
  const Eigen::Isometry3d X_0 = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d X_1 = Eigen::Translation3d(0.05, 0.0, 0.0) * Eigen::Isometry3d::Identity();  // moved 5 cm
  const Eigen::Vector3d p_W(0.0, 0.0, 2.0);
  const Points3 occluder = Cols({{0.05, 0.0, 1.0}});  // X_1's frame: 7.5 cm beside the ray to p_W (within R = 0.4 m)
  for (UnveilTask* task : {&paper, &plus}) {
    task->setRoiCenter(kRoi);
    task->setPointsAt(X_0, Cols({p_W}), Points3(3, 0));
    task->computeControlLaw();
    task->setPointsAt(X_1, Points3(3, 0), occluder);
    task->setRoiCenter(kRoi);
    task->computeControlLaw();
  }
  EXPECT_EQ(paper.v_c2(), Twist::Zero());
  EXPECT_EQ(plus.diagnostics().n, 0);  // nothing in view ...
  EXPECT_EQ(plus.diagnostics().Own("hidden_pivots"), 1);  // ... but one remembered
  const Points3 pivot_C = Cols({X_1.inverse() * p_W});
  const Twist expected = ComputeOcclusionField(params.occlusion, pivot_C, occluder).v_c2;
  EXPECT_GT(expected.norm(), 0.0);
  EXPECT_TRUE(plus.v_c2().isApprox(expected, 1e-12)) << plus.v_c2().transpose() << "\n" << expected.transpose();
}

// The memory: a point seen again (a visible one within a voxel) is not
// hidden; one behind the camera is not returned; one per voxel.
TEST(Controllers, MemoryHiddenAndSeenAgain) {
  OoiMemory memory(0.005, 100);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  memory.Add(I, Cols({{0, 0, 1}, {0.001, 0, 1}, {0.2, 0, 1}}));
  EXPECT_EQ(memory.size(), 2);  // the first two share a voxel
  EXPECT_EQ(memory.Hidden(I, Cols({{0.003, 0, 1}})).cols(), 1);  // (0, 0, 1) seen again; (0.2, 0, 1) hidden
  EXPECT_EQ(memory.Hidden(I, Points3(3, 0)).cols(), 2);
  const Eigen::Isometry3d turned = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(memory.Hidden(turned, Points3(3, 0)).cols(), 0);  // both behind the camera now
}

// (b) Nothing of the OOI seen: the scan rotates about the ROI centre (which
// stays put in the camera frame), its axis in the image plane; it stops once
// an OOI point is seen, and never starts for the paper.
TEST(Controllers, SearchScansAboutTheRoiCentreUntilTheOoiAppears) {
  UnveilTaskParams params = Unfiltered("unveil+");
  Plus(params).roll = false;
  Plus(params).margin = false;
  UnveilTask task(params);
  const Eigen::Vector3d p_r(0.0, 0.0, 0.8);  // centred: v_c1 = 0 inside the ROI
  task.setPointsAt(Eigen::Isometry3d::Identity(), Points3(3, 0), Cols({{0.1, 0.1, 0.5}}));
  task.setRoiCenter(p_r);
  task.computeControlLaw();
  EXPECT_TRUE(task.diagnostics().Own("searching"));
  const Twist scan = task.v_c2();
  EXPECT_EQ(scan, ScanTwist(p_r, 0.0, Plus(params).search_speed, Plus(params).search_period));
  EXPECT_NEAR(scan.tail<3>().norm(), Plus(params).search_speed, 1e-15);
  EXPECT_EQ(scan[5], 0.0);  // the axis is in the image plane
  // The ROI centre's velocity in the camera frame, −v − ω × p_r, is zero.
  EXPECT_LT((-scan.head<3>() - scan.tail<3>().cross(p_r)).norm(), 1e-15);
  // Half a period later the axis has turned by π and the speed grown by half;
  // it grows to twice the start at most.
  EXPECT_NEAR(ScanTwist(p_r, 10 * Plus(params).search_period, 0.2, Plus(params).search_period).tail<3>().norm(), 0.4,
              1e-12);
  const Twist later = ScanTwist(p_r, 0.5 * Plus(params).search_period, 0.2, Plus(params).search_period);
  EXPECT_TRUE(later.tail<3>().isApprox(Eigen::Vector3d(-0.3, 0.0, 0.0), 1e-12));
  // An OOI point appears: no more scan, the paper's v_c2.
  task.setPointsAt(Eigen::Isometry3d::Identity(), Cols({{0.0, 0.05, 0.8}}), Points3(3, 0));
  task.setRoiCenter(p_r);
  task.computeControlLaw();
  EXPECT_FALSE(task.diagnostics().Own("searching"));
  EXPECT_EQ(task.v_c2(), Twist::Zero());
  UnveilTask paper(Unfiltered("paper"));
  paper.setPoints(Points3(3, 0), Cols({{0.1, 0.1, 0.5}}));
  paper.setRoiCenter(p_r);
  paper.computeControlLaw();
  EXPECT_EQ(paper.twist(), Twist::Zero());
}

// (c) The camera rolled by α about its optical axis from its first pose:
// ω_z = −k·α, nothing else; looking along the reference "down" there is no
// roll to hold.
TEST(Controllers, RollHoldTurnsTheCameraBack) {
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d down_W = R0.col(1);
  for (const double alpha : {0.2, -0.7, 2.5}) {
    double roll = 0.0;
    const Twist t = RollHoldTwist(R0 * Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitZ()).toRotationMatrix(), down_W,
                                  1.5, 0.1, &roll);
    EXPECT_NEAR(roll, alpha, 1e-12);
    EXPECT_NEAR(t[5], -1.5 * std::copysign(std::abs(alpha) - 0.1, alpha), 1e-12);  // beyond the tolerance
    EXPECT_EQ(t.head<5>(), (Eigen::Matrix<double, 5, 1>::Zero()));
  }
  double roll = 1.0;
  const Eigen::Matrix3d looking_down = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(RollHoldTwist(looking_down, looking_down.col(2), 1.0, 0.0, &roll), Twist::Zero());
  EXPECT_EQ(roll, 0.0);
  // Within the tolerance: nothing, the roll reported.
  EXPECT_EQ(RollHoldTwist(R0 * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix(), down_W, 1.0, 0.1,
                          &roll),
            Twist::Zero());
  EXPECT_NEAR(roll, 0.05, 1e-12);
  // In the task: the reference is the first pose given.
  UnveilTaskParams params = Unfiltered("unveil+");
  Plus(params).margin = false;
  UnveilTask task(params);
  task.setCameraPose(Eigen::Isometry3d(R0));
  task.setPointsAt(Eigen::Isometry3d(R0), Cols({{0, 0, 1}}), Points3(3, 0));
  task.setRoiCenter(Eigen::Vector3d(0, 0, 1));
  task.setCameraPose(Eigen::Isometry3d(R0 * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
  task.computeControlLaw();
  EXPECT_NEAR(task.diagnostics().Own("roll"), 0.2, 1e-12);
  EXPECT_NEAR(task.v_c2()[5], -Plus(params).k_roll * (0.2 - Plus(params).roll_tolerance), 1e-12);
}

// (d) The margin pushes away from the nearest obstacle point within it.
TEST(Controllers, MarginPushesAwayFromTheNearestObstacle) {
  const Twist t = MarginTwist(NearestObstaclePoint(Cols({{0, 0, 0.5}, {0.06, 0, 0.08}, {0, 0.3, 0.1}})), 0.15, 0.2);
  const Eigen::Vector3d p(0.06, 0, 0.08);  // 0.1 m away
  EXPECT_TRUE(t.head<3>().isApprox(-0.2 * (1 - 0.1 / 0.15) * p / 0.1, 1e-12));
  EXPECT_EQ(t.tail<3>(), Eigen::Vector3d::Zero());
  EXPECT_EQ(MarginTwist(NearestObstaclePoint(Cols({{0, 0, 0.5}})), 0.15, 0.2), Twist::Zero());
  EXPECT_EQ(MarginTwist(NearestObstaclePoint(Points3(3, 0)), 0.15, 0.2), Twist::Zero());
}

// A scorer whose score rises along a world direction: a known gradient.
class PlaneScorer final : public ViewScorer {
 public:
  explicit PlaneScorer(const Eigen::Vector3d& slope) : slope_(slope) {}
  double Score(const Eigen::Isometry3d& X_WC) const override { return 100.0 + slope_.dot(X_WC.translation()); }

 private:
  Eigen::Vector3d slope_;
};

// mts climbs a known gradient: its term is speed·ĝ, ĝ the slope's part in
// the camera's image plane, in the camera frame; nothing when every view
// scores the same; without views it refuses the cloud.
TEST(Controllers, MtsClimbsAKnownGradient) {
  UnveilTaskParams params = Unfiltered("mts");
  const Eigen::Isometry3d X_WC = Eigen::Translation3d(0.2, 0.1, 0.0) *
                                 Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1.0, 0.3).normalized());
  const Eigen::Vector3d slope_W(30.0, -10.0, 50.0);
  PlaneScorer scorer(slope_W);
  UnveilTask task(params);
  task.setViewScorer(&scorer);
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  task.setRoiCenter(Eigen::Vector3d(0, 0, 0.5));
  task.computeControlLaw();
  Eigen::Vector3d in_plane = X_WC.linear().transpose() * slope_W;  // camera frame
  in_plane.z() = 0.0;  // the grid spans x and y only
  EXPECT_TRUE(task.v_c2().head<3>().isApprox(Mts(params).speed * in_plane.normalized(), 1e-9))
      << task.v_c2().transpose();
  EXPECT_EQ(task.v_c2().tail<3>(), Eigen::Vector3d::Zero());
  PlaneScorer flat(Eigen::Vector3d::Zero());
  task.setViewScorer(&flat);
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(task.v_c2(), Twist::Zero());
  UnveilTask blind(params);
  EXPECT_THROW(blind.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0)), InputError);
}

// (a) A voxel is remembered once seen in `sightings` clouds, each cloud
// counting once: a false OOI blob of one frame is not remembered.
TEST(Controllers, MemoryNeedsRepeatedSightings) {
  OoiMemory memory(0.005, 100, 3);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const Points3 blob = Cols({{0, 0, 1}, {0.001, 0, 1}});  // one voxel, twice in the cloud
  memory.Add(I, blob);
  memory.Add(I, blob);
  EXPECT_EQ(memory.size(), 0);  // two clouds
  EXPECT_EQ(memory.Hidden(I, Points3(3, 0)).cols(), 0);
  memory.Add(I, blob);
  EXPECT_EQ(memory.size(), 1);
  EXPECT_EQ(memory.Hidden(I, Points3(3, 0)).cols(), 1);
  memory.Clear();
  EXPECT_EQ(memory.size(), 0);
}

// (e) The trimmed rays: each pivot moves trim towards the camera centre. An
// obstacle point on the OOI's rim (a missed pixel of it, 3 mm beside it and
// 1 cm nearer) acts on the paper's ray, not on unveil+'s; a leaf 20 cm in
// front still acts on both.
TEST(Controllers, TrimmedRaysIgnoreTheOoisOwnRim) {
  const Points3 trimmed = TrimRays(Cols({{0.0, 0.3, 0.4}, {0.0, 0.0, 0.03}}), 0.02);
  EXPECT_NEAR(trimmed.col(0).norm(), 0.48, 1e-15);
  EXPECT_TRUE(trimmed.col(0).normalized().isApprox(Eigen::Vector3d(0.0, 0.6, 0.8), 1e-15));
  EXPECT_EQ(Eigen::Vector3d(trimmed.col(1)), Eigen::Vector3d(0.0, 0.0, 0.03));  // nearer than 2·trim: kept

  auto v_c2 = [](const std::string& kind, const Points3& obstacles) {
    UnveilTaskParams params = Unfiltered(kind);
    params.occlusion = UnveilTaskParams::PaperExperiment().occlusion;  // d_0 = 1 cm
    Plus(params).roll = Plus(params).margin = false;
    UnveilTask task(params);
    task.setPointsAt(Eigen::Isometry3d::Identity(), Cols({{0.0, 0.0, 0.5}}), obstacles);
    task.setRoiCenter(Eigen::Vector3d(0.0, 0.0, 0.5));
    task.computeControlLaw();
    return Twist(task.v_c2());
  };
  const Points3 rim = Cols({{0.003, 0.0, 0.49}}), leaf = Cols({{0.003, 0.0, 0.3}});
  EXPECT_GT(v_c2("paper", rim).norm(), 0.0);
  EXPECT_EQ(v_c2("unveil+", rim), Twist::Zero());
  EXPECT_GT(v_c2("paper", leaf).norm(), 0.0);
  EXPECT_GT(v_c2("unveil+", leaf).norm(), 0.0);
}

// nbv's candidates: on the sphere about the centre through the camera,
// within the cone about the camera's direction, each looking at the centre
// (a rotation), with the camera's y axis kept as near as can be.
TEST(Controllers, NbvCandidatesLookAtTheCentre) {
  const Eigen::Vector3d center(0.2, -0.1, 1.0);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(0.1, 0.0, 0.4);
  const double radius = (X_WC.translation() - center).norm(), cone = 0.5;
  const auto poses = NbvCandidates(X_WC, center, 12, cone);
  ASSERT_EQ(poses.size(), 12u);
  const Eigen::Vector3d axis = (X_WC.translation() - center).normalized();
  for (const Eigen::Isometry3d& pose : poses) {
    const Eigen::Vector3d offset = pose.translation() - center;
    EXPECT_NEAR(offset.norm(), radius, 1e-12);
    EXPECT_LE(std::acos(std::min(1.0, offset.normalized().dot(axis))), cone + 1e-12);
    EXPECT_TRUE(pose.linear().col(2).isApprox(-offset.normalized(), 1e-12));
    EXPECT_TRUE((pose.linear().transpose() * pose.linear()).isIdentity(1e-12));
    EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
    // The least roll: y is the camera's y axis projected off the view direction.
    const Eigen::Vector3d z = pose.linear().col(2), y_camera = X_WC.linear().col(1);
    EXPECT_TRUE(pose.linear().col(1).isApprox((y_camera - y_camera.dot(z) * z).normalized(), 1e-12));
  }
  EXPECT_TRUE(NbvCandidates(X_WC, X_WC.translation(), 12, cone).empty());  // at the centre: no sphere
}

// A score that grows towards a point: the views nearer it see more.
class TowardsScorer final : public ViewScorer {
 public:
  explicit TowardsScorer(const Eigen::Vector3d& target_W) : target_W_(target_W) {}
  double Score(const Eigen::Isometry3d& X_WC) const override {
    ++calls;
    return 1000.0 - 1000.0 * (X_WC.translation() - target_W_).norm();
  }
  mutable int calls{0};

 private:
  Eigen::Vector3d target_W_;
};

// nbv (here the oracle's, on the scorer it is given): a decision scores
// the current view and every candidate, and the camera translates to the
// best at nbv_speed; once there, the next cloud decides again; when no
// candidate beats the current view, it stops.
TEST(Controllers, NbvGoesToTheBestViewAndStopsWhenNoneImproves) {
  UnveilTaskParams params = Unfiltered("nbv");
  Nbv(params).oracle = true;
  UnveilTask task(params);
  EXPECT_THROW(task.setPointsAt(Eigen::Isometry3d::Identity(), Points3(3, 0), Points3(3, 0)), InputError);
  const Eigen::Vector3d p_r(0.0, 0.0, 0.5);  // centred and in the ROI: v_c1 = 0
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  const auto candidates = NbvCandidates(X_WC, p_r, Nbv(params).candidates, Nbv(params).cone);
  const Eigen::Vector3d best = candidates[5].translation();
  TowardsScorer scorer(best + Eigen::Vector3d(0.0, 0.0, -0.01));  // nearest candidate 5
  task.setViewScorer(&scorer);
  task.setRoiCenter(p_r);
  task.setCameraPose(X_WC);
  task.computeControlLaw();  // (the ROI centre known before the first decision)
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, 1 + Nbv(params).candidates);
  task.setRoiCenter(p_r);
  task.computeControlLaw();
  EXPECT_TRUE(task.diagnostics().Own("moving_to_goal"));
  EXPECT_TRUE(task.v_c2().head<3>().isApprox(Nbv(params).speed * best.normalized(), 1e-12));
  EXPECT_EQ(Eigen::Vector3d(task.v_c2().tail<3>()), Eigen::Vector3d::Zero());
  // Not there yet: no new decision.
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, 1 + Nbv(params).candidates);
  // There: a decision; the target is behind the sphere's cap from here, so
  // the candidates of the new cap all score less than this view: it stops.
  const Eigen::Isometry3d there = candidates[5];
  task.setCameraPose(there);
  task.setPointsAt(there, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, 2 * (1 + Nbv(params).candidates));
  task.setRoiCenter(there.inverse() * p_r);
  task.computeControlLaw();
  EXPECT_FALSE(task.diagnostics().Own("moving_to_goal"));
  EXPECT_EQ(task.v_c2(), Twist::Zero());
  task.setPointsAt(there, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, 2 * (1 + Nbv(params).candidates));  // converged: no more decisions
}

// nbv stalled (the camera held short of its goal: v_c1 at the ROI's radius
// against the move, an arm at a limit): three clouds running without the
// goal getting nearer make the next decision from where it is.
TEST(Controllers, NbvDecidesAgainWhenItStalls) {
  UnveilTaskParams params = Unfiltered("nbv");
  Nbv(params).oracle = true;
  UnveilTask task(params);
  const Eigen::Vector3d p_r(0.0, 0.0, 0.5);
  const Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  const auto candidates = NbvCandidates(X_WC, p_r, Nbv(params).candidates, Nbv(params).cone);
  TowardsScorer scorer(candidates[5].translation() + Eigen::Vector3d(0.0, 0.0, -0.01));
  task.setViewScorer(&scorer);
  task.setRoiCenter(p_r);
  task.setCameraPose(X_WC);
  task.computeControlLaw();
  const int decision = 1 + Nbv(params).candidates;
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  ASSERT_EQ(scorer.calls, decision);
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, decision);  // two clouds without progress: still going
  task.setPointsAt(X_WC, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, 2 * decision);  // the third: it decides again
  // Progress resets the count: a cloud nearer the goal by more than 2 mm.
  Eigen::Isometry3d nearer = X_WC;
  nearer.translation() = 0.5 * candidates[5].translation();
  task.setPointsAt(nearer, Points3(3, 0), Points3(3, 0));
  task.setPointsAt(nearer, Points3(3, 0), Points3(3, 0));
  task.setPointsAt(nearer, Points3(3, 0), Points3(3, 0));
  EXPECT_EQ(scorer.calls, 2 * decision);
}

// (c) With the roll hold on, v_c2's own rotation about the optical axis is
// the hold's alone (here 0: the roll is within its tolerance); the rest of
// the twist is the same as with the hold off.
TEST(Controllers, RollHoldReplacesTheRollOfVc2) {
  auto v_c2 = [](bool roll) {
    UnveilTaskParams params = Unfiltered("unveil+");
    Plus(params).roll = roll;
    UnveilTask task(params);
    const Eigen::Isometry3d X_WC = Eigen::Translation3d(0.3, -0.1, 0.2) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY());
    task.setCameraPose(X_WC);
    task.setPointsAt(X_WC, kOoi, kObstacles);
    task.setRoiCenter(kRoi);
    task.computeControlLaw();
    return Twist(task.v_c2());
  };
  const Twist free = v_c2(false), held = v_c2(true);
  ASSERT_NE(free[5], 0.0);
  EXPECT_EQ(held[5], 0.0);
  EXPECT_TRUE(held.head<5>() == free.head<5>()) << held.transpose() << "\n" << free.transpose();
}

}  // namespace
}  // namespace unveil
