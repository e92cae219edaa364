#include "lib/controller/registry.h"

#include <cstring>
#include <deque>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "lib/common/check.h"

namespace unveil {

// The built-in controllers' entries, one per controller file.
ControllerEntry ReachEntry();
ControllerEntry PaperEntry();
ControllerEntry UnveilPlusEntry();
ControllerEntry MtsEntry();
ControllerEntry NbvEntry();

namespace {

std::deque<ControllerEntry>& Entries() {
  static std::deque<ControllerEntry> entries = [] {
    std::deque<ControllerEntry> built_in;
    for (ControllerEntry (*entry)() : {ReachEntry, PaperEntry, MtsEntry, NbvEntry, UnveilPlusEntry}) {
      built_in.push_back(entry());
    }
    return built_in;
  }();
  return entries;
}

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

// Sets the boolean field `field` of `name`'s parameters `own` to `value`.
void SetFlag(ControllerParams* own, const std::string& name, const std::string& field, bool value) {
  for (const YamlField& f : own->Fields()) {
    if (field != f.name) continue;
    bool* const* flag = std::get_if<bool*>(&f.target);
    if (flag == nullptr) throw std::logic_error("ApplyControllerSpec: part field '" + field + "' is not a flag");
    **flag = value;
    return;
  }
  throw std::logic_error("ApplyControllerSpec: " + name + " has no field '" + field + "'");
}

}  // namespace

OcclusionFieldResult CountPoints(const Points3& p_ooi_C, const Points3& p_obstacle_C, int usable_ooi) {
  OcclusionFieldResult field;
  field.n = usable_ooi;
  field.skipped_ooi = static_cast<int>(p_ooi_C.cols()) - usable_ooi;
  for (Eigen::Index j = 0; j < p_obstacle_C.cols(); ++j) {
    (p_obstacle_C.col(j).allFinite() ? field.m : field.skipped_obstacle) += 1;
  }
  field.min_r_hat = std::numeric_limits<double>::infinity();
  return field;
}

bool ControllerEntry::NeedsScene(const ControllerParams& own) const {
  return views && views(own).source != ViewNeeds::Source::kNone;
}

void RegisterController(ControllerEntry entry) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::deque<ControllerEntry>& entries = Entries();
  if (entry.name.empty() || entry.name.find('-') != std::string::npos) {
    throw std::logic_error("RegisterController: a controller's name is a word without '-', got '" + entry.name + "'");
  }
  if (!entry.make) throw std::logic_error("RegisterController: '" + entry.name + "' has no factory");
  std::set<std::string> taken;
  for (ControllerEntry& e : entries) {
    if (e.name == entry.name) throw std::logic_error("RegisterController: '" + entry.name + "' is registered already");
    for (const YamlField& f : e.defaults.Fields()) taken.insert(f.name);
  }
  for (const YamlField& f : entry.defaults.Fields()) {
    if (!taken.insert(f.name).second) {
      throw std::logic_error("RegisterController: '" + entry.name + "': field '" + f.name + "' is another's");
    }
  }
  entries.push_back(std::move(entry));
}

const std::deque<ControllerEntry>& Controllers() { return Entries(); }

std::string ControllerSpecOf(const std::string& name, const ControllerParams& own) {
  std::string spec = name;
  const ControllerEntry* entry = FindController(name);
  if (entry == nullptr || entry->variants.empty()) return spec;
  ControllerParams copy = own;
  for (const ControllerEntry::Variant& v : entry->variants) {
    for (const YamlField& f : copy.Fields()) {
      bool* const* flag = std::get_if<bool*>(&f.target);
      if (v.field == f.name && flag != nullptr && **flag) spec += "-" + v.name;
    }
  }
  return spec;
}

const ControllerEntry* FindController(const std::string& name) {
  for (const ControllerEntry& e : Entries()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::string ControllerNames() {
  std::vector<std::string> names;
  for (const ControllerEntry& e : Entries()) names.push_back(e.name);
  return ListOfChoices(names);
}

std::string ControllerHelp() {
  std::ostringstream help;
  const std::deque<ControllerEntry>& entries = Entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const ControllerEntry& e = entries[i];
    help << (i == 0 ? "" : "; ") << e.name << " (" << e.help
         << (e.NeedsScene(e.defaults) ? "; simulated scenes only" : "") << ")";
    for (const ControllerEntry::Variant& v : e.variants) {
      ControllerParams own = e.defaults;
      SetFlag(&own, e.name, v.field, true);
      help << "; " << e.name << "-" << v.name << " (" << v.help << (e.NeedsScene(own) ? "; simulated scenes only" : "")
           << ")";
    }
  }
  for (const ControllerEntry& e : entries) {
    if (e.parts.empty()) continue;
    help << "; " << e.name << "-PART[-PART...]: " << e.name << " with those parts off (";
    for (std::size_t i = 0; i < e.parts.size(); ++i) help << (i == 0 ? "" : ", ") << e.parts[i].first;
    help << ")";
  }
  return help.str();
}

ControllerParams& ControllerParamSet::operator[](const std::string& name) {
  auto found = values_.find(name);
  if (found != values_.end()) return found->second;
  const ControllerEntry* entry = FindController(name);
  if (entry == nullptr) throw std::logic_error("ControllerParamSet: no controller '" + name + "'");
  return values_.emplace(name, entry->defaults).first->second;
}

const ControllerParams& ControllerParamSet::at(const std::string& name) const {
  const auto found = values_.find(name);
  if (found != values_.end()) return found->second;
  const ControllerEntry* entry = FindController(name);
  if (entry == nullptr) throw std::logic_error("ControllerParamSet: no controller '" + name + "'");
  return entry->defaults;
}

std::vector<YamlField> ControllerParamSet::Fields() {
  std::vector<YamlField> fields;
  for (const ControllerEntry& e : Controllers()) {
    for (const YamlField& f : (*this)[e.name].Fields()) fields.push_back(f);
  }
  return fields;
}

void ControllerParamSet::Validate() const {
  for (const auto& [name, params] : values_) params.Validate();
}

void ApplyControllerSpec(const std::string& spec, std::string* name, ControllerParamSet* params,
                         const std::string& flag) {
  const std::size_t dash = spec.find('-');
  const std::string base = spec.substr(0, dash);
  const ControllerEntry* entry = FindController(base);
  UNVEIL_THROW_UNLESS(entry != nullptr, flag << ": no controller '" << spec << "' (" << ControllerNames()
                                            << ", or NAME-PART: a controller without a part)");
  std::size_t at = dash;
  while (at != std::string::npos) {
    const std::size_t next = spec.find('-', at + 1);
    const std::string part = spec.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    const std::string* field = nullptr;
    bool value = false;
    std::string known;
    for (const auto& [p, f] : entry->parts) {
      known += (known.empty() ? "" : ", ") + p;
      if (p == part) field = &f;
    }
    for (const ControllerEntry::Variant& v : entry->variants) {
      known += (known.empty() ? "" : ", ") + v.name;
      if (v.name == part) field = &v.field, value = true;
    }
    UNVEIL_THROW_UNLESS(field != nullptr, flag << " " << spec << ": " << base << " has no part '" << part << "'"
                                                          << (known.empty() ? "" : " (" + known + ")"));
    SetFlag(&(*params)[base], base, *field, value);
    at = next;
  }
  *name = base;
}

}  // namespace unveil
