#pragma once
/// @file
/// The controllers by name: one entry per controller gives its name, what
/// it needs (views of a simulated scene or not), its parameters with their
/// defaults and task-file fields, its ablation switches and its factory.
/// `--controller` and its help, `--compare`'s lists and skip rule, the task
/// file's fields and the tests' lists all read this registry.
///
///   ControllerEntry mine;  // name, help, defaults, make, ... (e.g. in a test)
///   RegisterController(std::move(mine));
///   UnveilTaskParams params;
///   ApplyControllerSpec("mine", &params.controller, &params.own);
///   UnveilTask task(params);  // the shell, running "mine"
///
/// Register before tasks are made on other threads: the lookups take no lock.

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lib/controller/controller.h"

namespace unveil {

/// Which views of a scene a controller scores (ViewScorer): none, the
/// ground truth's OOI pixels (an oracle), or what a camera's segmentation
/// would find; and whether each view's score also weighs the arm's
/// manipulability there (by this weight; 0: no).
struct ViewNeeds {
  enum class Source { kNone, kTruth, kSegmented };
  Source source{Source::kNone};
  double manipulability_weight{0.0};
};

struct ControllerEntry {
  std::string name;  ///< as --controller takes it: no '-' (it starts an ablation)
  std::string help;  ///< one phrase for the help text
  /// Its parameters, with their defaults (ControllerParams::Of; empty: none).
  ControllerParams defaults;
  /// Ablations: NAME-PART turns PART's boolean field (second) off.
  std::vector<std::pair<std::string, std::string>> parts;
  /// Variants: NAME-VARIANT turns VARIANT's boolean field (second) on, with
  /// its help phrase (third): nbv-oracle.
  struct Variant {
    std::string name, field, help;
  };
  std::vector<Variant> variants;
  std::function<std::unique_ptr<Controller>(const ControllerParams& own)> make;
  /// The views it scores, for its parameters; none when not given.
  std::function<ViewNeeds(const ControllerParams& own)> views;
  /// True when, with parameters `own`, it scores views that only a
  /// simulated scene renders.
  bool NeedsScene(const ControllerParams& own) const;
};

/// Adds `entry` (after the built-in ones). Throws std::logic_error for a
/// name already registered, a name with '-', no factory, or a parameter
/// field whose name another controller's already has.
void RegisterController(ControllerEntry entry);
/// `name` with its variants that `own` turns on (nbv-oracle), as
/// --controller takes it back: for messages and records.
std::string ControllerSpecOf(const std::string& name, const ControllerParams& own);
/// Every controller, the built-in ones first (reach, paper, mts, nbv, unveil+).
const std::deque<ControllerEntry>& Controllers();
/// The entry named `name`, or nullptr.
const ControllerEntry* FindController(const std::string& name);
/// "reach, paper, mts, nbv or unveil+": the names, for messages.
std::string ControllerNames();
/// The --controller help text, from the entries.
std::string ControllerHelp();

/// The parameters of every controller, by name: a controller's are its
/// registered defaults until set.
class ControllerParamSet {
 public:
  /// Those of `name` (a registered controller; std::logic_error otherwise).
  ControllerParams& operator[](const std::string& name);
  const ControllerParams& at(const std::string& name) const;
  template <typename P>
  P& Of(const std::string& name) {
    return (*this)[name].As<P>();
  }
  template <typename P>
  const P& Of(const std::string& name) const {
    return at(name).As<P>();
  }
  /// Every registered controller's fields, in registry order, bound here.
  std::vector<YamlField> Fields();
  /// Throws InputError naming the first bad field.
  void Validate() const;

 private:
  std::map<std::string, ControllerParams> values_;
};

/// A controller spec as --controller takes it: NAME, or NAME-PART[-PART...]
/// (those parts off: unveil+-memory-trim; a variant's name turns its field
/// on: nbv-oracle). Sets `*name` and the parts' fields in `*params`; throws
/// InputError naming `flag` and the spec for an unknown name or part.
void ApplyControllerSpec(const std::string& spec, std::string* name, ControllerParamSet* params,
                         const std::string& flag = "--controller");

}  // namespace unveil
