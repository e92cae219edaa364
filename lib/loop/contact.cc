#include "lib/loop/contact.h"

#include <algorithm>
#include <limits>

namespace unveil {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Smallest(const std::vector<BodyClearance>& bodies, int c) {
  double d = kInf;
  for (const BodyClearance& b : bodies) d = std::min(d, c < 0 ? b.to_self : b.to_class[static_cast<std::size_t>(c)]);
  return d;
}

}  // namespace

const std::array<std::string, kObjectClassCount>& ObjectClassNames() {
  static const std::array<std::string, kObjectClassCount> names = {"leaf", "rigid", "fruit", "ooi", "env"};
  return names;
}

const std::string& ObjectClassName(ObjectClass object_class) {
  return ObjectClassNames()[static_cast<std::size_t>(object_class)];
}

std::optional<ObjectClass> ParseObjectClass(const std::string& name) {
  const auto& names = ObjectClassNames();
  for (int c = 0; c < kObjectClassCount; ++c) {
    if (names[static_cast<std::size_t>(c)] == name) return static_cast<ObjectClass>(c);
  }
  return std::nullopt;
}

CollisionSummary::CollisionSummary() : clearance_self(kInf) { clearance.fill(kInf); }

const FieldTable<CollisionSummary>& CollisionSummaryFields() {
  using S = CollisionSummary;
  static const FieldTable<CollisionSummary> table = [] {
    FieldTable<S> t;
    for (int c = 0; c < kObjectClassCount; ++c) {
      const std::size_t i = static_cast<std::size_t>(c);
      Field<S> field;
      field.name = "clearance_" + ObjectClassNames()[i];
      field.unit = "m";
      field.get = [i](const S& s) -> FieldValue { return s.clearance[i]; };
      field.set = [i](const std::string& cell, S* s) { return ParseCell(cell, &s->clearance[i]); };
      t.push_back(field);
    }
    t.push_back(MemberField("clearance_self", "m", &S::clearance_self));
    t.push_back(MemberField("leaf_contact_steps", "", &S::leaf_contact_steps));
    t.push_back(MemberField("collision_steps", "", &S::collision_steps));
    t.push_back(MemberField("leaf_contact_time_s", "s", &S::leaf_contact_time_s));
    t.push_back(MemberField("collision_time_s", "s", &S::collision_time_s));
    t.push_back(MemberField("max_penetration", "m", &S::max_penetration));
    return t;
  }();
  return table;
}

CollisionSummary CollisionMetrics::Summary() const {
  CollisionSummary s;
  for (int c = 0; c < kObjectClassCount; ++c) s.clearance[static_cast<std::size_t>(c)] = Clearance(static_cast<ObjectClass>(c));
  s.clearance_self = SelfClearance();
  s.leaf_contact_steps = contact_steps[static_cast<std::size_t>(ObjectClass::kLeaf)];
  s.collision_steps = collision_steps;
  s.leaf_contact_time_s = leaf_contact_time_s;
  s.collision_time_s = collision_time_s;
  s.max_penetration = max_penetration;
  return s;
}

BodyClearance::BodyClearance() : to_self(kInf) { to_class.fill(kInf); }

double ContactStep::Clearance(ObjectClass c) const { return Smallest(bodies, static_cast<int>(c)); }
double ContactStep::SelfClearance() const { return Smallest(bodies, -1); }

bool ContactStep::Collision() const {
  if (SelfClearance() <= 0.0) return true;
  for (int c = 0; c < kObjectClassCount; ++c) {
    if (static_cast<ObjectClass>(c) != ObjectClass::kLeaf && Clearance(static_cast<ObjectClass>(c)) <= 0.0) return true;
  }
  return false;
}

double CollisionMetrics::Clearance(ObjectClass c) const { return Smallest(min_clearance, static_cast<int>(c)); }
double CollisionMetrics::SelfClearance() const { return Smallest(min_clearance, -1); }

void CollisionMetrics::Add(const ContactStep& step, double t) {
  if (previous_t_) {
    const double dt = t - *previous_t_;
    if (previous_collision_) collision_time_s += dt;
    if (previous_leaf_) leaf_contact_time_s += dt;
  }
  if (min_clearance.size() < step.bodies.size()) min_clearance.resize(step.bodies.size());
  for (std::size_t b = 0; b < step.bodies.size(); ++b) {
    const BodyClearance& now = step.bodies[b];
    BodyClearance& least = min_clearance[b];
    for (std::size_t c = 0; c < now.to_class.size(); ++c) {
      least.to_class[c] = std::min(least.to_class[c], now.to_class[c]);
      max_penetration = std::max(max_penetration, -now.to_class[c]);
    }
    least.to_self = std::min(least.to_self, now.to_self);
    max_penetration = std::max(max_penetration, -now.to_self);
  }
  for (int c = 0; c < kObjectClassCount; ++c) {
    if (step.Clearance(static_cast<ObjectClass>(c)) <= 0.0) ++contact_steps[static_cast<std::size_t>(c)];
  }
  if (step.SelfClearance() <= 0.0) ++self_contact_steps;
  previous_t_ = t;
  previous_collision_ = step.Collision();
  previous_leaf_ = step.Clearance(ObjectClass::kLeaf) <= 0.0;
  if (previous_collision_) ++collision_steps;
}

}  // namespace unveil
