// The morph-target weights an animator edits in the Studio, without any UI: slider values,
// mute and solo, mirroring of left/right pairs, the rig's constraint, and undo/redo.
// The Studio's panels call these; tests drive them directly.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric::studio {

// Groups of target names by prefix, for a 50+ target panel: the leading lower-case run
// of a camelCase name ("browInnerUp", "browDown_L" -> "brow"; "mouthSmileLeft" ->
// "mouth"), else the text before the first '_' or '.' ("jaw_open" -> "jaw"); a name with
// neither is its own group ("happy" -> "happy").
std::string target_group(const std::string& name);

// The mirror partner of a target by its side suffix or prefix (Left/Right, _L/_R, _l/_r,
// L_/R_ ...), or -1 when the name has no side or the rig has no partner.
int mirror_partner(const Rig& rig, int target);

class WeightEditor {
 public:
  explicit WeightEditor(const Rig& rig);

  // Slider values (what the user set), num_targets entries.
  const Eigen::VectorXd& values() const { return values_; }
  // The weights the face is blended with: values with muted targets at 0, and only soloed
  // targets when any is soloed. Always inside the rig's constraint.
  Eigen::VectorXd effective() const;

  // Sets target k to v (clamped to [0, 1]). Under the simplex constraint the other
  // values are projected onto what is left (sum <= 1 - v), so the dragged slider stays
  // where the user put it. With `mirror`, the partner (mirror_partner) gets v too.
  // `record` pushes an undo step (false while a slider is being dragged: the drag is one
  // step, recorded by begin_edit()).
  void set(int k, double v, bool mirror = false, bool record = true);
  // Replaces all values (projected onto the constraint), one undo step.
  void set_all(const Eigen::VectorXd& values);
  // Whether target k is out of the face: muted, or not soloed while another is.
  bool hidden(int k) const;
  // Shows `weights` (a fit's answer, hidden targets at 0 in it): the values of the shown
  // targets become theirs, hidden targets keep their slider values when the constraint
  // allows (else they go to 0), so effective() == weights. One undo step.
  void show_weights(const Eigen::VectorXd& weights);
  void reset(int k);
  void reset_all();

  void set_muted(int k, bool muted);
  void set_solo(int k, bool solo);
  bool muted(int k) const { return muted_[static_cast<size_t>(k)]; }
  bool solo(int k) const { return solo_[static_cast<size_t>(k)]; }

  // Undo/redo of value changes: a step is recorded only when the values changed (an edit
  // that changes nothing, a value clamped back to where it was, adds none).
  // begin_edit() marks the state before a continuous edit (a slider drag, typing into a
  // slider) whose set() calls do not record; end_edit() makes it one step, or none when
  // the values end where they began (Escape). undo() ends an open edit first.
  void begin_edit();
  void end_edit();
  bool can_undo() const { return !undo_.empty() || edit_changed(); }
  bool can_redo() const { return !redo_.empty(); }
  void undo();
  void redo();
  // Forgets every undo and redo step: where a document starts (restored or given
  // weights) is not an edit to undo.
  void clear_history();

 private:
  // set() without undo: clamps, mirrors and projects onto the constraint.
  void apply(int k, double v, bool mirror);
  // Pushes `before` as an undo step when the values differ from it.
  void record_since(const Eigen::VectorXd& before);
  bool edit_changed() const { return edit_start_ && values_ != *edit_start_; }

  const Rig* rig_;
  Eigen::VectorXd values_;
  std::vector<bool> muted_, solo_;
  bool any_solo() const;
  std::vector<Eigen::VectorXd> undo_, redo_;
  std::optional<Eigen::VectorXd> edit_start_;  // between begin_edit() and end_edit()
};

}  // namespace blendmetric::studio
