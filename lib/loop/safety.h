#pragma once
/// @file
/// The safety seam of the servo loop, between the controller and the robot:
/// the controller's twist in, the twist to command out. It learns the scene
/// from the same clouds the controller gets. Implementations: none (the
/// twist goes through), the map filter (lib/safety/safety_filter.h).

#include <limits>

#include "lib/controller/types.h"
#include "lib/loop/sensor.h"

namespace unveil {

class Robot;
struct StepRecord;

/// What one Filter() did.
struct SafetyStep {
  Twist twist{Twist::Zero()};  ///< commanded
  int constraints{0};          ///< in the program
  int active{0};               ///< holding with equality at the result
  /// The smallest body-to-map distance within the influence (m), +∞ if none.
  double map_clearance{std::numeric_limits<double>::infinity()};
  bool changed{false};   ///< the twist differs from the controller's
  bool feasible{true};   ///< false: the constraints excluded each other (zero commanded)
};

class SafetyFilter {
 public:
  virtual ~SafetyFilter() = default;
  /// A cloud reached the controller (its points in the camera frame at X_WC).
  virtual void AddCloud(const ClassifiedCloud& cloud) = 0;
  /// The twist to command instead of V_C, the robot as it is now.
  virtual Twist Filter(const Twist& V_C, const Robot& robot) = 0;
  /// Adds the last Filter()'s figures to the record.
  virtual void Record(StepRecord* /*record*/) const {}
};

}  // namespace unveil
