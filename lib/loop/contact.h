#pragma once
/// @file
/// Collision accounting: how near each of the robot's bodies came to each
/// class of object in the scene, and to the robot itself, step by step and
/// over a run. A simulated robot knows the scene and fills it in
/// (sim/scene_collision.h); the accounting is the same for every
/// controller.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lib/common/field_table.h"

namespace unveil {

/// The classes of scene object told apart. Contact with a leaf may be
/// tolerable; contact with anything else is a collision.
enum class ObjectClass : int {
  kLeaf,   ///< leaves
  kRigid,  ///< the plant's rigid parts: cane, stem, petiole, wire, trunk, post
  kFruit,  ///< fruit and clusters other than the object of interest
  kOoi,    ///< the object of interest
  kEnv,    ///< the table, the backdrop and whatever else is not plant
};
inline constexpr int kObjectClassCount = 5;

/// "leaf", "rigid", "fruit", "ooi", "env" (the files' spelling).
const std::array<std::string, kObjectClassCount>& ObjectClassNames();
const std::string& ObjectClassName(ObjectClass object_class);
/// The class a name spells; none for another word.
std::optional<ObjectClass> ParseObjectClass(const std::string& name);

/// One body's signed clearance (m; negative: the penetration): to the
/// nearest object of each class (+∞ where the scene has none of it), and to
/// the robot's other bodies it may collide with (+∞ if none).
struct BodyClearance {
  std::array<double, kObjectClassCount> to_class;
  double to_self;
  BodyClearance();
};

/// The robot's clearances at one step: its moving bodies, in its model's
/// order (lib/robot/ur5e_bodies.h).
struct ContactStep {
  std::vector<BodyClearance> bodies;
  /// Over the bodies: the smallest clearance to class c, and to itself.
  double Clearance(ObjectClass c) const;
  double SelfClearance() const;
  /// A body touches (clearance ≤ 0) anything but a leaf, or itself.
  bool Collision() const;
};

/// A run's collision figures, as the tables write them.
struct CollisionSummary {
  /// The smallest clearance of any body to each class (m; +∞: none there).
  std::array<double, kObjectClassCount> clearance;
  double clearance_self;          ///< the smallest between the robot's bodies (m)
  long long leaf_contact_steps{0};  ///< steps touching a leaf
  long long collision_steps{0};     ///< steps in collision: touching anything else, or itself
  double leaf_contact_time_s{0.0};  ///< s
  double collision_time_s{0.0};     ///< s
  double max_penetration{0.0};      ///< the deepest (m; 0 if none)
  CollisionSummary();
  bool collision() const { return collision_steps > 0; }
  bool leaf_contact() const { return leaf_contact_steps > 0; }
  bool self_collision() const { return clearance_self <= 0.0; }
};

/// Its columns: clearance_leaf, clearance_rigid, clearance_fruit,
/// clearance_ooi, clearance_env, clearance_self (m), leaf_contact_steps,
/// collision_steps, leaf_contact_time_s, collision_time_s (s),
/// max_penetration (m); each read back by ReadCsvTable().
const FieldTable<CollisionSummary>& CollisionSummaryFields();

/// The collision figures of a run, accumulated step by step.
struct CollisionMetrics {
  std::vector<BodyClearance> min_clearance;  ///< per body: the smallest of the run
  std::array<long long, kObjectClassCount> contact_steps{};  ///< steps with some body touching the class
  long long self_contact_steps{0};
  long long collision_steps{0};    ///< steps with ContactStep::Collision()
  /// Time in collision, and touching a leaf (s): each step in contact counts
  /// until the next step's time.
  double collision_time_s{0.0};
  double leaf_contact_time_s{0.0};
  double max_penetration{0.0};     ///< deepest, any body and class or itself (m; 0 if none)
  /// The smallest clearance to class c over the bodies and the run.
  double Clearance(ObjectClass c) const;
  double SelfClearance() const;
  /// Adds the step at time t (s).
  void Add(const ContactStep& step, double t);
  CollisionSummary Summary() const;

 private:
  std::optional<double> previous_t_;
  bool previous_collision_{false}, previous_leaf_{false};
};

}  // namespace unveil
