// focusjet: registry of case keys and run kinds (see registry.hpp).
#include "common/registry.hpp"

#include <stdexcept>

namespace fj {

Registry::Registry() {
  schema_.string("run.kind", std::nullopt, {}, "what to run (see `focusjet check`)");
  schema_.string("run.title", "", {}, "free text shown in the log and summary");
}

void Registry::add(Runner r) {
  if (find(r.kind)) throw std::logic_error("run kind registered twice: " + r.kind);
  schema_.find_mutable("run.kind")->choices.push_back(r.kind);
  runners_.push_back(std::move(r));
}

const Runner* Registry::find(const std::string& kind) const {
  for (const auto& r : runners_)
    if (r.kind == kind) return &r;
  return nullptr;
}

void Registry::add_preflight(const std::string& kind, CaseCheck check) {
  preflights_[kind].push_back(std::move(check));
}

void Registry::set_memory_estimate(const std::string& kind, CaseEstimate bytes) {
  memory_[kind] = std::move(bytes);
}

const std::vector<Registry::CaseCheck>& Registry::preflights(const std::string& kind) const {
  static const std::vector<CaseCheck> none;
  auto it = preflights_.find(kind);
  return it == preflights_.end() ? none : it->second;
}

const Registry::CaseEstimate* Registry::memory_estimate(const std::string& kind) const {
  auto it = memory_.find(kind);
  return it == memory_.end() ? nullptr : &it->second;
}

}  // namespace fj
