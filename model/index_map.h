#pragma once
/// \file
/// Named positions of a model's vectors: every state, input and disturbance entry has a readable name such as
/// "x[track 3-4, U1]" or "q[2-3 → 3-4, U1]", so that vectors can be printed and tests can look entries up.

#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.h"

namespace bagflow::model {

class IndexMap {
 public:
  /// Appends a name and returns its position. Names are unique (an internal error otherwise).
  int Add(std::string name) {
    const int index = size();
    const auto [it, inserted] = positions_.emplace(name, index);
    BAGFLOW_ASSERT(inserted, "index name '{}' added twice", it->first);
    names_.push_back(std::move(name));
    return index;
  }
  int size() const { return static_cast<int>(names_.size()); }
  const std::string& Name(int index) const {
    BAGFLOW_ASSERT(index >= 0 && index < size(), "index {} out of range [0, {})", index, size());
    return names_[index];
  }
  /// The position of `name`, or -1.
  int Find(const std::string& name) const {
    const auto it = positions_.find(name);
    return it == positions_.end() ? -1 : it->second;
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
  std::unordered_map<std::string, int> positions_;
};

}  // namespace bagflow::model
