#include "blendmetric/server/qualification_gate.h"

namespace blendmetric::server {

bool QualificationGate::applies() const {
  return plan_.type == StudyType::kTriplet && !plan_.qualification.empty();
}

bool QualificationGate::required(const std::string& worker) const {
  return applies() && !qualified_.count(worker) && !let_through_.count(worker);
}

std::optional<bool> QualificationGate::result(const std::map<int, std::string>& answers) const {
  if (answers.size() < plan_.qualification.size()) return std::nullopt;
  for (size_t i = 0; i < plan_.qualification.size(); ++i) {
    auto it = answers.find(static_cast<int>(i) + 1);
    if (it == answers.end() || it->second != std::string(1, plan_.qualification[i].answer))
      return false;
  }
  return true;
}

}  // namespace blendmetric::server
