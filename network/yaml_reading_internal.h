#pragma once
// Internal to network/: reading a YAML document as the loaders do (network/scenario_loader.cc for scenarios,
// network/calibration_loader.cc for calibration files). One document per file, every entry checked
// (CheckDocument), and maps read through Section, whose messages name the file, the line, the entry and the
// rule.

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"

namespace bagflow::network::yaml_reading {

// A value as messages quote it: in quotes, shortened when long.
inline std::string Echo(const std::string& text) { return "'" + core::Shortened(text) + "'"; }

// Integers are read as numbers and must fit an int.
inline constexpr double kMaxIntegerValue = 2147483647.0;
// A YAML map with the path that leads to it, for messages such as
// "x.yaml: line 12: tracks[3] ('T3').length_m: 'abc' is not a number".
class Section {
 public:
  // `node` may be absent (a section the file leaves out): then every key is absent. yaml-cpp's non-const
  // operator[] inserts keys, so every lookup goes through the const Lookup().
  Section(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), present_(node.IsDefined() && !node.IsNull()), path_(std::move(path)), file_(file) {
    if (present_ && !node_.IsMap()) Fail(path_, "must be a map of keys to values");
  }
  bool Has(const std::string& key) const {
    return present_ && Lookup(key).IsDefined() && !Lookup(key).IsNull();
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void Fail(const std::string& entry, const std::string& rule) const {
    const int line = present_ ? node_.Mark().line + 1 : 0;
    throw core::InputError(file_, line > 0 ? fmt::format("line {}: {}: {}", line, entry, rule)
                                           : fmt::format("{}: {}", entry, rule));
  }

  // Every key must be one of `allowed`: typos are errors, not silently ignored.
  void AllowOnly(std::initializer_list<const char*> allowed) const {
    if (!present_) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || key == a;
        list += list.empty() ? a : std::string(", ") + a;
      }
      if (!ok) Fail(Path(core::Shortened(key)), fmt::format("unknown key; expected one of: {}", list));
    }
  }

  template <typename T>
  T Get(const std::string& key, T fallback) const {
    return Has(key) ? Convert<T>(Lookup(key), key) : fallback;
  }
  template <typename T>
  T Require(const std::string& key) const {
    if (!Has(key)) Fail(Path(key), "is required");
    return Convert<T>(Lookup(key), key);
  }
  template <typename T>
  std::optional<T> Optional(const std::string& key) const {
    if (!Has(key)) return std::nullopt;
    return Convert<T>(Lookup(key), key);
  }

  /// A map of names to values (`initial: {L1: 20}`), each value converted and checked as a single one.
  template <typename T>
  std::map<std::string, T> GetMap(const std::string& key) const {
    std::map<std::string, T> result;
    if (!Has(key)) return result;
    const YAML::Node map = Lookup(key);
    if (!map.IsMap()) Fail(Path(key), "must be a map of names to values");
    for (const auto& kv : map) {
      const std::string name = kv.first.Scalar();
      result[name] = Child(key).template Convert<T>(kv.second, name);
    }
    return result;
  }
  /// A list of values (`window_s: [30, 45]`, `successors: [a, b]`), each converted as a single one.
  template <typename T>
  std::vector<T> GetList(const std::string& key) const {
    std::vector<T> result;
    if (!Has(key)) return result;
    const YAML::Node list = Lookup(key);
    if (!list.IsSequence()) Fail(Path(key), "must be a list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      result.push_back(Convert<T>(list[i], fmt::format("{}[{}]", key, i)));
    }
    return result;
  }

  Section Child(const std::string& key) const { return Section(Raw(key), Path(key), file_); }
  /// The value under `key`, or an undefined node when absent.
  YAML::Node Raw(const std::string& key) const {
    return Has(key) ? Lookup(key) : YAML::Node(YAML::NodeType::Undefined);
  }
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

  // A value given in either of two units (e.g. bags_per_s or bags_per_min); exactly one must be present
  // unless `required` is false, in which case `fallback` (in the first unit) is returned.
  double EitherUnit(const std::string& key_a, const std::string& key_b, double b_to_a, bool required,
                    double fallback = 0.0) const {
    if (Has(key_a) && Has(key_b))
      Fail(Path(key_b), fmt::format("give either {} or {}, not both", key_a, key_b));
    if (Has(key_a)) return Require<double>(key_a);
    if (Has(key_b)) return Require<double>(key_b) * b_to_a;
    if (required) Fail(Path(key_a), fmt::format("is required (or {})", key_b));
    return fallback;
  }

 private:
  // Numbers are finite (YAML's .inf and .nan are refused here, with the line), and integers are read as
  // numbers first, so that a value beyond the integer range is refused before any conversion.
  template <typename T>
  T Convert(const YAML::Node& value, const std::string& key) const {
    if constexpr (std::is_same_v<T, int>) {
      const double number = Convert<double>(value, key);
      if (number != std::floor(number))
        Fail(Path(key), fmt::format("{} is not an integer", Echo(value.Scalar())));
      if (std::abs(number) > kMaxIntegerValue) {
        Fail(Path(key),
             fmt::format("{} is outside the integer range [-2147483647, 2147483647]", Echo(value.Scalar())));
      }
      return static_cast<int>(number);
    } else {
      T converted{};
      try {
        converted = value.as<T>();
      } catch (const YAML::Exception&) {
        const std::string text = value.IsScalar() ? Echo(value.Scalar())
                                                  : std::string("(a ") +
                                                        (value.IsMap()        ? "map"
                                                         : value.IsSequence() ? "list"
                                                                              : "null") +
                                                        ")";
        Fail(Path(key), fmt::format("{} is not {}", text, TypeName<T>()));
      }
      if constexpr (std::is_same_v<T, double>) {
        if (!std::isfinite(converted))
          Fail(Path(key), fmt::format("{} is not a finite number", Echo(value.Scalar())));
      }
      return converted;
    }
  }
  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, double>) return "a number";
    if constexpr (std::is_same_v<T, int>) return "an integer";
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    return "a string";
  }

  const YAML::Node Lookup(const std::string& key) const {
    const YAML::Node& node = node_;
    return node[key];
  }

  YAML::Node node_;
  bool present_ = false;
  std::string path_;
  const std::string& file_;
};

// Iterates a list of maps, naming each item by its id when it has one.
template <typename F>
void ForEachItem(const Section& parent, const std::string& key, F&& visit) {
  const YAML::Node list = parent.Raw(key);
  if (!list.IsDefined()) return;
  if (!list.IsSequence()) parent.Fail(parent.Path(key), "must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::string name = fmt::format("{}[{}]", parent.Path(key), i);
    if (list[i].IsMap() && list[i]["id"] && list[i]["id"].IsScalar()) {
      name += fmt::format(" ('{}')", core::Shortened(list[i]["id"].Scalar()));
    }
    visit(Section(list[i], name, parent.file()));
  }
}

/// The text as one YAML document; a second document, text beyond kMaxScenarioBytes or invalid YAML is
/// refused (core::InputError naming `source`).
YAML::Node LoadSingleDocument(const std::string& yaml_text, const std::string& source);
/// What no entry may hold, over the whole document (keys that are not names, a key given twice, text too
/// long, too many nodes); throws core::InputError naming `source`.
void CheckDocument(const YAML::Node& doc, const std::string& source);

}  // namespace bagflow::network::yaml_reading
