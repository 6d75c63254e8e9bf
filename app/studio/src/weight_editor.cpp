#include "blendmetric/studio/weight_editor.h"

#include "blendmetric/rig/arkit_names.h"

#include <algorithm>
#include <cctype>
#include <utility>

namespace blendmetric::studio {
namespace {

constexpr size_t kMaxUndo = 500;

// Side markers, as (left, right) spellings at the end or start of a name.
const std::pair<const char*, const char*> kSuffixes[] = {
    {"Left", "Right"}, {"_L", "_R"}, {"_l", "_r"}, {".L", ".R"}, {"_left", "_right"}, {"Lf", "Rt"}};
const std::pair<const char*, const char*> kPrefixes[] = {
    {"L_", "R_"}, {"l_", "r_"}, {"left", "right"}};

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() > t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}
bool starts_with(const std::string& s, const std::string& t) {
  return s.size() > t.size() && s.compare(0, t.size(), t) == 0;
}

}  // namespace

std::string target_group(const std::string& name) {
  // ARKit names in any spelling group by the region they move ("eyeBlinkLeft" and
  // "eyeBlink_L" -> "eye"), so two rigs' panels agree.
  if (std::string region = arkit_region(name); !region.empty()) return region;
  size_t i = 0;
  while (i < name.size() && std::islower(static_cast<unsigned char>(name[i]))) ++i;
  std::string group = name;
  if (i > 0 && i < name.size() && std::isupper(static_cast<unsigned char>(name[i]))) {
    group = name.substr(0, i);
  } else if (const size_t sep = name.find_first_of("_."); sep != std::string::npos && sep > 0) {
    group = name.substr(0, sep);
  }
  // One group for a region however it is spelt: "eyes_closed" joins "eye".
  for (const char* region : {"brow", "eye", "cheek", "nose", "jaw", "mouth", "lip"}) {
    if (group == std::string(region) + "s") return region;
  }
  return group;
}

int mirror_partner(const Rig& rig, int target) {
  const std::string& n = rig.target_names[static_cast<size_t>(target)];
  for (const auto& [l, r] : kSuffixes) {
    for (int side = 0; side < 2; ++side) {
      const std::string from = side == 0 ? l : r, to = side == 0 ? r : l;
      if (ends_with(n, from)) {
        const int k = rig.target_index(n.substr(0, n.size() - from.size()) + to);
        if (k >= 0) return k;
      }
    }
  }
  for (const auto& [l, r] : kPrefixes) {
    for (int side = 0; side < 2; ++side) {
      const std::string from = side == 0 ? l : r, to = side == 0 ? r : l;
      if (starts_with(n, from)) {
        const int k = rig.target_index(to + n.substr(from.size()));
        if (k >= 0) return k;
      }
    }
  }
  return -1;
}

WeightEditor::WeightEditor(const Rig& rig)
    : rig_(&rig),
      values_(Eigen::VectorXd::Zero(rig.num_targets())),
      muted_(static_cast<size_t>(rig.num_targets()), false),
      solo_(static_cast<size_t>(rig.num_targets()), false) {}

bool WeightEditor::any_solo() const {
  return std::find(solo_.begin(), solo_.end(), true) != solo_.end();
}

bool WeightEditor::hidden(int k) const {
  return muted_[static_cast<size_t>(k)] || (any_solo() && !solo_[static_cast<size_t>(k)]);
}

Eigen::VectorXd WeightEditor::effective() const {
  Eigen::VectorXd w = values_;
  const bool solo = any_solo();  // once, not per target
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const size_t i = static_cast<size_t>(k);
    if (muted_[i] || (solo && !solo_[i])) w[k] = 0.0;
  }
  return w;  // zeroing entries keeps a feasible vector feasible
}

void WeightEditor::show_weights(const Eigen::VectorXd& weights) {
  Eigen::VectorXd next = project_weights(*rig_, weights);
  Eigen::VectorXd keeping = next;
  const Eigen::VectorXd shown = effective();
  for (Eigen::Index k = 0; k < next.size(); ++k) {
    if (shown[k] != values_[k]) keeping[k] = values_[k];  // hidden (zeroed) with a value
  }
  // Hidden values are kept only where that leaves the shown ones as they are.
  if (project_weights(*rig_, keeping) == keeping) next = keeping;
  const Eigen::VectorXd before = values_;
  values_ = next;
  record_since(before);
}

void WeightEditor::record_since(const Eigen::VectorXd& before) {
  if (values_ == before) return;  // nothing changed: no step
  undo_.push_back(before);
  if (undo_.size() > kMaxUndo) undo_.erase(undo_.begin());
  redo_.clear();
}

void WeightEditor::begin_edit() {
  end_edit();  // an edit left open is a step of its own
  edit_start_ = values_;
}

void WeightEditor::end_edit() {
  if (!edit_start_) return;
  const Eigen::VectorXd before = std::move(*edit_start_);
  edit_start_.reset();
  record_since(before);
}

void WeightEditor::set(int k, double v, bool mirror, bool record) {
  const Eigen::VectorXd before = values_;
  apply(k, v, mirror);
  if (record) record_since(before);
}

void WeightEditor::apply(int k, double v, bool mirror) {
  v = std::clamp(v, 0.0, 1.0);
  const int partner = mirror ? mirror_partner(*rig_, k) : -1;
  values_[k] = v;
  if (partner >= 0) values_[partner] = v;
  if (rig_->constraint == WeightConstraint::kSimplex) {
    double fixed = v;
    if (partner >= 0) {
      if (2 * v > 1.0)
        values_[k] = values_[partner] = v = 0.5;  // a mirrored pair shares the budget
      fixed = 2 * v;
    }
    Eigen::VectorXd others = values_;
    others[k] = 0;
    if (partner >= 0) others[partner] = 0;
    others = project_capped_simplex(others, 1.0 - fixed);
    others[k] = values_[k];
    if (partner >= 0) others[partner] = values_[partner];
    values_ = others;
  }
}

void WeightEditor::set_all(const Eigen::VectorXd& values) {
  const Eigen::VectorXd before = values_;
  values_ = project_weights(*rig_, values);
  record_since(before);
}

void WeightEditor::reset(int k) { set(k, 0.0); }

void WeightEditor::reset_all() {
  const Eigen::VectorXd before = values_;
  values_.setZero();
  record_since(before);
}

void WeightEditor::set_muted(int k, bool muted) { muted_[static_cast<size_t>(k)] = muted; }
void WeightEditor::set_solo(int k, bool solo) { solo_[static_cast<size_t>(k)] = solo; }

void WeightEditor::undo() {
  end_edit();
  if (undo_.empty()) return;
  redo_.push_back(values_);
  values_ = undo_.back();
  undo_.pop_back();
}

void WeightEditor::clear_history() {
  undo_.clear();
  redo_.clear();
  edit_start_.reset();
}

void WeightEditor::redo() {
  end_edit();
  if (redo_.empty()) return;
  undo_.push_back(values_);
  values_ = redo_.back();
  redo_.pop_back();
}

}  // namespace blendmetric::studio
