#include "lib/loop/step_record.h"

#include <stdexcept>

#include "lib/controller/registry.h"

namespace unveil {
namespace {

using Record = StepRecord;

FieldValue Optional(const std::optional<int>& value) {
  return value ? FieldValue(static_cast<long long>(*value)) : FieldValue(kMissing);
}

// A twist's six components as fields named PREFIX + vx .. wz.
void AddTwist(FieldTable<Record>* table, const std::string& prefix, Twist Record::*member) {
  const char* names[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (int i = 0; i < 6; ++i) {
    table->push_back({prefix + names[i], i < 3 ? "m/s" : "rad/s", 0,
                      [member, i](const Record& r) -> FieldValue { return (r.*member)[i]; }});
  }
}

FieldTable<Record> MakeStepFields() {
  FieldTable<Record> t;
  t.push_back({"t", "s", 0, [](const Record& r) -> FieldValue { return r.t; }});
  t.push_back({"step", "", 0, [](const Record& r) -> FieldValue { return r.step; }});
  for (int i = 0; i < 6; ++i) {
    t.push_back({"q" + std::to_string(i + 1), "rad", 0, [i](const Record& r) -> FieldValue {
                   return r.arm ? FieldValue(r.arm->q[i]) : FieldValue(kMissing);
                 }});
  }
  const char* axes[] = {"px", "py", "pz"};
  for (int i = 0; i < 3; ++i) {
    t.push_back({axes[i], "m", 0, [i](const Record& r) -> FieldValue { return r.X_WC.translation()[i]; }});
  }
  const char* quaternion[] = {"qw", "qx", "qy", "qz"};
  for (int i = 0; i < 4; ++i) {
    t.push_back({quaternion[i], "", 0, [i](const Record& r) -> FieldValue {
                   const Eigen::Quaterniond q(r.X_WC.linear());
                   return i == 0 ? q.w() : q.vec()[i - 1];
                 }});
  }
  t.push_back({"visible", "", 0, [](const Record& r) { return Optional(r.visible); }});
  t.push_back({"n_ooi", "", 0, [](const Record& r) -> FieldValue { return static_cast<long long>(r.diagnostics.n); }});
  t.push_back({"n_obstacle", "", 0,
               [](const Record& r) -> FieldValue { return static_cast<long long>(r.diagnostics.m); }});
  t.push_back({"dist_roi", "m", 0, [](const Record& r) -> FieldValue { return r.dist_roi; }});
  t.push_back({"theta", "rad", 0, [](const Record& r) -> FieldValue { return r.diagnostics.theta; }});
  t.push_back({"f", "m^2", 0, [](const Record& r) -> FieldValue { return r.diagnostics.f; }});
  AddTwist(&t, "", &Record::twist);
  t.push_back({"active_pairs", "", 0,
               [](const Record& r) -> FieldValue { return static_cast<long long>(r.diagnostics.active_pairs); }});
  t.push_back({"min_r_hat", "m", 0, [](const Record& r) -> FieldValue { return r.diagnostics.min_r_hat; }});
  AddTwist(&t, "v_c1_", &Record::v_c1);
  AddTwist(&t, "v_c2_", &Record::v_c2);
  t.push_back({"saturation_scale", "", 0,
               [](const Record& r) -> FieldValue { return r.diagnostics.saturation_scale; }});
  t.push_back({"cloud_age", "s", 0, [](const Record& r) -> FieldValue { return r.diagnostics.cloud_age; }});
  t.push_back({"visible_ooi_px", "", 0, [](const Record& r) { return Optional(r.visible_ooi_px); }});
  t.push_back({"segmented_ooi_px", "", 0, [](const Record& r) { return Optional(r.segmented_ooi_px); }});
  t.push_back({"unoccluded_ooi_px", "", 0, [](const Record& r) { return Optional(r.unoccluded_ooi_px); }});
  t.push_back({"unveiled", "", 0, [](const Record& r) -> FieldValue {
                 return r.unveiled ? FieldValue(*r.unveiled) : FieldValue(kMissing);
               }});
  t.push_back({"new_frame", "", 0, [](const Record& r) -> FieldValue { return r.new_frame; }});
  t.push_back({"status", "", 0, [](const Record& r) -> FieldValue { return ToString(r.diagnostics.status); }});
  t.push_back({"sigma_min", "", 0, [](const Record& r) -> FieldValue {
                 return r.arm ? FieldValue(r.arm->sigma_min) : FieldValue(kMissing);
               }});
  t.push_back({"joint_speed_scale", "", 0, [](const Record& r) -> FieldValue {
                 return r.arm ? FieldValue(r.arm->joint_speed_scale) : FieldValue(kMissing);
               }});
  t.push_back({"at_position_limit", "", 0, [](const Record& r) -> FieldValue {
                 return r.arm ? FieldValue(r.arm->at_position_limit) : FieldValue(kMissing);
               }});
  for (int c = 0; c < kObjectClassCount; ++c) {
    t.push_back({"clearance_" + ObjectClassNames()[static_cast<std::size_t>(c)], "m", 0,
                 [c](const Record& r) -> FieldValue {
                   return r.contact ? FieldValue(r.contact->Clearance(static_cast<ObjectClass>(c))) : FieldValue(kMissing);
                 }});
  }
  t.push_back({"clearance_self", "m", 0, [](const Record& r) -> FieldValue {
                 return r.contact ? FieldValue(r.contact->SelfClearance()) : FieldValue(kMissing);
               }});
  const char* safe[] = {"safe_vx", "safe_vy", "safe_vz", "safe_wx", "safe_wy", "safe_wz"};
  for (int i = 0; i < 6; ++i) {
    t.push_back({safe[i], i < 3 ? "m/s" : "rad/s", 0, [i](const Record& r) -> FieldValue {
                   return r.safety ? FieldValue(r.safety->twist[i]) : FieldValue(kMissing);
                 }});
  }
  t.push_back({"safety_constraints", "", 0, [](const Record& r) -> FieldValue {
                 return r.safety ? FieldValue(static_cast<long long>(r.safety->constraints)) : FieldValue(kMissing);
               }});
  t.push_back({"safety_active", "", 0, [](const Record& r) -> FieldValue {
                 return r.safety ? FieldValue(static_cast<long long>(r.safety->active)) : FieldValue(kMissing);
               }});
  t.push_back({"safety_map_clearance", "m", 0, [](const Record& r) -> FieldValue {
                 return r.safety ? FieldValue(r.safety->map_clearance) : FieldValue(kMissing);
               }});
  t.push_back({"safety_changed", "", 0, [](const Record& r) -> FieldValue {
                 return r.safety ? FieldValue(r.safety->changed) : FieldValue(kMissing);
               }});
  t.push_back({"safety_feasible", "", 0, [](const Record& r) -> FieldValue {
                 return r.safety ? FieldValue(r.safety->feasible) : FieldValue(kMissing);
               }});
  t.push_back({"frame", "", 0, [](const Record& r) { return Optional(r.frame); }});
  t.push_back({"file", "", 0, [](const Record& r) -> FieldValue {
                 return r.file ? FieldValue(*r.file) : FieldValue(kMissing);
               }});
  return t;
}

}  // namespace

void RecordController(const ServoController& controller, StepRecord* record) {
  record->twist = controller.twist();
  record->v_c1 = controller.v_c1();
  record->v_c2 = controller.v_c2();
  record->diagnostics = controller.diagnostics();
}

const FieldTable<StepRecord>& StepFields() {
  static const FieldTable<StepRecord> table = MakeStepFields();
  return table;
}

std::vector<std::string> RunCsvColumns() {
  return {"t",  "q1", "q2", "q3", "q4", "q5", "q6", "px", "py", "pz", "qw", "qx", "qy", "qz", "n_ooi",
          "n_obstacle", "dist_roi", "theta", "vx", "vy", "vz", "wx", "wy", "wz", "active_pairs", "min_r_hat",
          "visible_ooi_px", "segmented_ooi_px", "new_frame", "status", "sigma_min", "joint_speed_scale",
          "at_position_limit", "clearance_leaf", "clearance_rigid", "clearance_fruit", "clearance_ooi",
          "clearance_env", "clearance_self", "safe_vx", "safe_vy", "safe_vz", "safe_wx", "safe_wy", "safe_wz",
          "safety_constraints", "safety_active", "safety_map_clearance", "safety_changed", "safety_feasible"};
}

std::vector<std::string> TrajectoryCsvColumns() {
  return {"t", "px", "py", "pz", "qw", "qx", "qy", "qz", "visible", "n_ooi", "n_obstacle", "active_pairs",
          "min_r_hat", "theta", "f", "vx", "vy", "vz", "wx", "wy", "wz"};
}

std::vector<std::string> ClosedLoopTrajectoryColumns() {
  std::vector<std::string> columns = RunCsvColumns();
  for (const char* term : {"v_c1_", "v_c2_"}) {
    for (const char* axis : {"vx", "vy", "vz", "wx", "wy", "wz"}) columns.push_back(std::string(term) + axis);
  }
  for (const char* name : {"saturation_scale", "unoccluded_ooi_px", "unveiled"}) columns.push_back(name);
  return columns;
}

std::vector<std::string> ReplayCsvColumns() {
  return {"frame",  "file",   "n_ooi",  "n_obstacle", "active_pairs", "min_r_hat", "theta",  "vx",
          "vy",     "vz",     "wx",     "wy",         "wz",           "v_c1_vx",   "v_c1_vy", "v_c1_vz",
          "v_c1_wx", "v_c1_wy", "v_c1_wz", "v_c2_vx",  "v_c2_vy",      "v_c2_vz",   "v_c2_wx", "v_c2_wy",
          "v_c2_wz", "status"};
}

FieldTable<StepRecord> StepFieldsWithOwn(const std::vector<std::string>& columns, const std::string& controller) {
  FieldTable<StepRecord> fields = SelectFields(StepFields(), columns);
  const ControllerEntry* entry = FindController(controller);
  if (entry == nullptr) return fields;
  for (const DiagnosticValue& d : entry->make(entry->defaults)->Diagnostics()) {
    for (const Field<StepRecord>& field : StepFields()) {
      if (field.name == d.name) throw std::logic_error(controller + "'s own diagnostic '" + d.name + "' is a column");
    }
    const std::string name = d.name;
    fields.push_back({name, d.unit, 0, [name](const StepRecord& r) -> FieldValue {
                        for (const DiagnosticValue& own : r.diagnostics.own) {
                          if (own.name == name) return own.value;
                        }
                        return kMissing;
                      }});
  }
  return fields;
}

}  // namespace unveil
