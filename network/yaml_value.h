#pragma once
/// \file
/// A YAML document as plain data, for the files beside scenarios that name them (sweep files,
/// docs/sweeps.md): read with the scenario loader's own checks (one document, no key given twice, bounded
/// sizes), so that such a file fails the way a scenario file does, and without yaml-cpp in the layers above.

#include <string>
#include <vector>

namespace bagflow::network {

struct YamlEntry;

struct YamlValue {
  enum class Kind { kNull, kScalar, kList, kMap };
  Kind kind = Kind::kNull;
  std::string scalar;              ///< kScalar: the text as written
  std::vector<YamlValue> items;    ///< kList
  std::vector<YamlEntry> entries;  ///< kMap, in file order
  int line = 0;                    ///< 1-based; 0 when not known

  /// The entry under `key` of a map, or nullptr.
  const YamlValue* Find(const std::string& key) const;
};

/// One key of a map and its value (a struct rather than std::pair: a pair needs YamlValue complete).
struct YamlEntry {
  std::string key;
  YamlValue value;
};

/// Parses `text` as one YAML document (`source` names it in messages). Throws core::InputError
/// "<source>: line N: <rule>" for invalid YAML, a second document, a key given twice, a key that is not a
/// plain name, or text beyond the loader's bounds.
YamlValue LoadYamlValue(const std::string& text, const std::string& source);

}  // namespace bagflow::network
