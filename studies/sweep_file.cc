#include "studies/sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "core/files.h"
#include "core/steps.h"
#include "network/scenario_bounds.h"
#include "network/scenario_loader.h"
#include "network/scenario_overrides.h"
#include "network/yaml_value.h"
#include "studies/stress.h"

// The sweep file (docs/sweeps.md, "The sweep file"): reading and checking it, its runs and `--only`.

namespace bagflow::studies {
namespace {

namespace fs = std::filesystem;
using network::YamlValue;

constexpr std::size_t kMaxSweepRuns = 100000;  // docs/sweeps.md: beyond this a sweep file is a mistake
constexpr std::size_t kMaxSweepBytes = std::size_t{1} << 20;

// The file's list entries, in the axes' order: (key in the file, axis key, required).
struct ListEntry {
  const char* file_key;
  const char* axis_key;
  bool required;
};
constexpr ListEntry kListEntries[] = {
    {"scenarios", "scenario", true},
    {"plants", "plant", true},
    {"disturbances", "disturbance", false},
    {"controllers", "controller", true},
    {"demand_factors", "demand_factor", false},
    {"fleet_factors", "fleet_factor", false},
    {"capacity_factors", "capacity_factor", false},
    {"horizons", "horizon", false},
    {"ilp_iterations", "ilp_iterations", false},
};

// Messages: "<file>: line N: <entry>: <rule>".
[[noreturn]] void Fail(const std::string& source, const YamlValue& at, const std::string& entry,
                       const std::string& rule) {
  throw core::InputError(source, at.line > 0 ? fmt::format("line {}: {}: {}", at.line, entry, rule)
                                             : fmt::format("{}: {}", entry, rule));
}

double Number(const std::string& source, const YamlValue& v, const std::string& entry) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v.scalar, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.scalar.size() || !std::isfinite(x))
    Fail(source, v, entry, fmt::format("'{}' is not a finite number", core::Shortened(v.scalar)));
  return x;
}

int Integer(const std::string& source, const YamlValue& v, const std::string& entry, double min, double max) {
  const double x = Number(source, v, entry);
  if (x != std::floor(x)) Fail(source, v, entry, fmt::format("'{}' is not an integer", v.scalar));
  if (x < min || x > max)
    Fail(source, v, entry,
         fmt::format("{} must be in [{}, {}]", v.scalar, core::FormatNumber(min), core::FormatNumber(max)));
  return static_cast<int>(x);
}

// The values of a list entry as text: a list of scalars, or one scalar for a list of one. Seeds may also be
// "a:b" (a, a + 1, … b), factors "a:b:step" (studies/stress.h's ParseFactors).
// One item of a list entry: its value(s) as text (a range gives several).
void AddItemValues(const std::string& source, const YamlValue& item, const std::string& where,
                   const std::string& axis, std::vector<std::string>* values) {
  if (item.kind != YamlValue::Kind::kScalar) Fail(source, item, where, "must be a single value");
  if (item.scalar.empty()) Fail(source, item, where, "is empty");
  const std::string& text = item.scalar;
  if (axis == "seed" && std::count(text.begin(), text.end(), ':') == 1) {
    const std::size_t colon = text.find(':');
    auto part = [&](std::string t) {
      return YamlValue{YamlValue::Kind::kScalar, std::move(t), {}, {}, item.line};
    };
    const int a = Integer(source, part(text.substr(0, colon)), where, 0, 2147483647);
    const int b = Integer(source, part(text.substr(colon + 1)), where, 0, 2147483647);
    if (b < a)
      Fail(source, item, where, fmt::format("'{}': the last seed {} is below the first {}", text, b, a));
    if (b - a >= static_cast<int>(kMaxSweepRuns))
      Fail(source, item, where, fmt::format("'{}' gives more than {} seeds", text, kMaxSweepRuns));
    for (int s = a; s <= b; ++s) values->push_back(std::to_string(s));
  } else if (axis == "seed") {
    values->push_back(std::to_string(Integer(source, item, where, 0, 2147483647)));
  } else if (axis.ends_with("_factor")) {
    std::vector<double> factors;
    try {
      factors = ParseFactors(text, where);
    } catch (const core::InputError& e) {
      Fail(source, item, where, e.detail());
    }
    for (const double f : factors) {
      if (f < 1e-3 || f > 1e3)  // bagflow run's range for the factors
        Fail(source, item, where, fmt::format("factor {} must be in [0.001, 1000]", core::FormatNumber(f)));
      values->push_back(core::FormatNumber(f));
    }
  } else if (axis == "horizon" || axis == "ilp_iterations") {
    const network::Bound& b =
        network::BoundOf(axis == "horizon" ? "controller.horizon_steps" : "controller.ilp_iterations");
    values->push_back(std::to_string(Integer(source, item, where, b.min, b.max)));
  } else if (axis == "plant" && text != "flow" && text != "sumo") {
    Fail(source, item, where, fmt::format("'{}' must be flow or sumo", core::Shortened(text)));
  } else {
    values->push_back(text);
  }
}

// `unique`: a value may appear once (a product would run it twice); a list's columns may repeat values, the
// points it makes may not (checked in LoadSweepFromString).
std::vector<std::string> Values(const std::string& source, const YamlValue& v, const std::string& entry,
                                const std::string& axis, bool unique = true) {
  std::vector<const YamlValue*> items;
  if (v.kind == YamlValue::Kind::kList) {
    for (const YamlValue& item : v.items) items.push_back(&item);
  } else if (v.kind == YamlValue::Kind::kScalar) {
    items.push_back(&v);
  } else {
    Fail(source, v, entry, "must be a list of values (or one value)");
  }
  if (items.empty()) Fail(source, v, entry, "is empty; give at least one value");
  std::vector<std::string> values;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string where = v.kind == YamlValue::Kind::kList ? fmt::format("{}[{}]", entry, i) : entry;
    AddItemValues(source, *items[i], where, axis, &values);
  }
  std::set<std::string> seen;
  for (const std::string& value : values) {
    if (!seen.insert(value).second && unique)
      Fail(source, v, entry, fmt::format("'{}' is given twice; give each value once", value));
  }
  return values;
}

// A value as a part of a run's name: characters other than letters, digits and ._=+- become '_'.
std::string NamePart(const std::string& text) {
  std::string part;
  for (const char c : text) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' ||
                       c == '+' || c == '-';
    part += plain ? c : '_';
  }
  return part;
}

std::string NameOf(const SweepAxis& axis, const std::string& value) {
  if (axis.key == "scenario") return NamePart(fs::path(value).stem().string());
  if (axis.key == "demand_factor") return "df" + value;
  if (axis.key == "fleet_factor") return "ff" + value;
  if (axis.key == "capacity_factor") return "cf" + value;
  if (axis.key == "horizon") return "np" + value;
  if (axis.key == "ilp_iterations") return "it" + value;
  if (axis.key == "seed") return "s" + value;
  if (axis.key.starts_with(kSweepSetPrefix)) {
    const std::string path = axis.key.substr(std::string(kSweepSetPrefix).size());
    const std::size_t dot = path.rfind('.');
    return NamePart((dot == std::string::npos ? path : path.substr(dot + 1)) + "=" + value);
  }
  return NamePart(value);
}

}  // namespace

const SweepAxis* Sweep::Find(const std::string& key) const {
  for (const SweepAxis& a : axes) {
    if (a.key == key) return &a;
  }
  return nullptr;
}

Sweep LoadSweepFromString(const std::string& text, const std::string& source) {
  const YamlValue doc = network::LoadYamlValue(text, source);
  if (doc.kind != YamlValue::Kind::kMap) throw core::InputError(source, "a sweep file must be a YAML map");
  Sweep sweep;
  sweep.source_path = source;
  sweep.name = fs::path(source).stem().string();
  std::set<std::string> known = {"name", "description", "combine", "seeds", "set"};
  for (const ListEntry& e : kListEntries) known.insert(e.file_key);
  for (const auto& [key, value] : doc.entries) {
    if (!known.contains(key)) {
      Fail(source, value, core::Shortened(key),
           "unknown key; expected one of: name, description, combine, scenarios, plants, disturbances, "
           "controllers, demand_factors, fleet_factors, capacity_factors, horizons, ilp_iterations, set, "
           "seeds");
    }
  }
  if (const YamlValue* name = doc.Find("name")) {
    if (name->kind != YamlValue::Kind::kScalar || name->scalar.empty())
      Fail(source, *name, "name", "must be a non-empty text");
    sweep.name = name->scalar;
  }
  if (const YamlValue* combine = doc.Find("combine")) {
    if (combine->kind != YamlValue::Kind::kScalar ||
        (combine->scalar != "product" && combine->scalar != "list"))
      Fail(source, *combine, "combine",
           fmt::format("'{}' must be product or list", core::Shortened(combine->scalar)));
    sweep.product = combine->scalar == "product";
  }
  const fs::path folder = fs::path(source).parent_path();
  for (const ListEntry& e : kListEntries) {
    const YamlValue* v = doc.Find(e.file_key);
    if (v == nullptr || v->kind == YamlValue::Kind::kNull) {
      if (e.required) Fail(source, doc, e.file_key, "is required");
      if (std::string(e.axis_key) == "disturbance") sweep.axes.push_back({"disturbance", {"nominal"}});
      continue;
    }
    SweepAxis axis{e.axis_key, Values(source, *v, e.file_key, e.axis_key, sweep.product)};
    if (axis.key == "scenario") {
      for (std::string& path : axis.values) {
        if (fs::path(path).is_relative()) path = (folder / path).lexically_normal().string();
      }
    }
    sweep.axes.push_back(std::move(axis));
  }
  if (const YamlValue* set = doc.Find("set")) {
    if (set->kind != YamlValue::Kind::kMap)
      Fail(source, *set, "set", "must be a map of scenario field paths to their values");
    for (const auto& [path, values] : set->entries) {
      const std::string entry = "set." + path;
      try {
        network::ParseSetting(path + "=x", entry);
      } catch (const core::InputError& e) {
        Fail(source, values, entry, e.detail());
      }
      sweep.axes.push_back({kSweepSetPrefix + path, Values(source, values, entry, "set", sweep.product)});
    }
  }
  const YamlValue* seeds = doc.Find("seeds");
  sweep.axes.push_back({"seed", seeds ? Values(source, *seeds, "seeds", "seed", sweep.product)
                                      : std::vector<std::string>{"1"}});
  // The number of runs, and under `combine: list` the lengths.
  std::size_t runs = sweep.product ? 1 : 0;
  for (const SweepAxis& a : sweep.axes) {
    if (sweep.product) {
      runs = std::min(runs * a.values.size(), kMaxSweepRuns + 1);
    } else if (a.values.size() > 1) {
      if (runs > 1 && a.values.size() != runs) {
        throw core::InputError(source, fmt::format("combine: list: {} has {} values, the lists before it {}; "
                                                   "every list with more than one value has the same length",
                                                   a.key, a.values.size(), runs));
      }
      runs = a.values.size();
    }
  }
  if (runs > kMaxSweepRuns)
    throw core::InputError(source, fmt::format("the sweep has more than {} runs", kMaxSweepRuns));
  if (!sweep.product) {  // a point given twice is two runs of the same thing under one name
    std::map<std::vector<std::string>, std::size_t> first;
    for (std::size_t i = 0; i < runs; ++i) {
      std::vector<std::string> point;
      for (const SweepAxis& a : sweep.axes) point.push_back(a.values.size() > 1 ? a.values[i] : a.values[0]);
      if (const auto [at, fresh] = first.emplace(point, i); !fresh) {
        throw core::InputError(source, fmt::format("combine: list: run {} repeats run {} (every value the "
                                                   "same); give each point once",
                                                   i + 1, at->second + 1));
      }
    }
  }
  return sweep;
}

Sweep LoadSweep(const std::string& path) {
  return LoadSweepFromString(core::ReadRegularFile(path, "sweep file", kMaxSweepBytes), path);
}

std::vector<SweepPoint> ExpandSweep(const Sweep& sweep) {
  std::size_t runs = 1;
  for (const SweepAxis& a : sweep.axes)
    runs = sweep.product ? runs * a.values.size() : std::max(runs, a.values.size());
  std::vector<SweepPoint> points(runs);
  for (std::size_t i = 0; i < runs; ++i) {
    std::size_t rest = i;
    points[i].values.resize(sweep.axes.size());
    for (std::size_t a = sweep.axes.size(); a-- > 0;) {  // the last axis fastest
      const std::vector<std::string>& values = sweep.axes[a].values;
      std::size_t k = 0;
      if (sweep.product) {
        k = rest % values.size();
        rest /= values.size();
      } else {
        k = values.size() == 1 ? 0 : i;
      }
      points[i].values[a] = values[k];
    }
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      if (sweep.axes[a].values.size() > 1)
        points[i].name += (points[i].name.empty() ? "" : "-") + NameOf(sweep.axes[a], points[i].values[a]);
    }
    if (points[i].name.empty()) points[i].name = "run";
  }
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [it, inserted] = names.emplace(points[i].name, i);
    if (!inserted) {
      throw core::InputError(sweep.source_path,
                             fmt::format("runs {} and {} are both named '{}' (values that differ only in "
                                         "characters a directory name cannot hold); give distinct values",
                                         it->second + 1, i + 1, points[i].name));
    }
  }
  return points;
}

std::vector<SweepPoint> RestrictSweep(const Sweep& sweep, const std::vector<SweepPoint>& points,
                                      const std::vector<std::string>& only) {
  std::vector<std::pair<std::size_t, std::set<std::string>>> keep;
  for (const std::string& text : only) {
    const std::size_t equals = text.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == text.size())
      throw core::InputError("--only", fmt::format("'{}' must be KEY=VALUE[,VALUE…]", core::Shortened(text)));
    std::string key = text.substr(0, equals);
    for (const ListEntry& e : kListEntries) {
      if (key == e.file_key) key = e.axis_key;
    }
    if (key == "seeds") key = "seed";
    if (key.starts_with("set.")) key = kSweepSetPrefix + key.substr(4);
    std::size_t axis = sweep.axes.size();
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      if (sweep.axes[a].key == key) axis = a;
    }
    if (axis == sweep.axes.size()) {
      std::vector<std::string> keys;
      for (const SweepAxis& a : sweep.axes) keys.push_back(a.key);
      throw core::InputError("--only", fmt::format("'{}': the sweep has no entry '{}' (it has: {})", text,
                                                   text.substr(0, equals), fmt::join(keys, ", ")));
    }
    YamlValue list{YamlValue::Kind::kList, "", {}, {}, 0};
    for (std::size_t start = equals + 1; start <= text.size();) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      list.items.push_back({YamlValue::Kind::kScalar, text.substr(start, comma - start), {}, {}, 0});
      start = comma + 1;
    }
    const std::string axis_kind = key.starts_with(kSweepSetPrefix) ? "set" : key;
    std::vector<std::string> values = Values("--only", list, text.substr(0, equals), axis_kind);
    for (std::string& v : values) {
      if (key == "scenario" && fs::path(v).is_relative() &&
          std::find(sweep.axes[axis].values.begin(), sweep.axes[axis].values.end(), v) ==
              sweep.axes[axis].values.end()) {
        for (const std::string& s : sweep.axes[axis].values) {
          if (fs::path(s).stem() == fs::path(v).stem()) v = s;
        }
      }
      if (std::find(sweep.axes[axis].values.begin(), sweep.axes[axis].values.end(), v) ==
          sweep.axes[axis].values.end()) {
        throw core::InputError("--only", fmt::format("'{}': '{}' is not among the sweep's values of {} ({})",
                                                     text, v, key, fmt::join(sweep.axes[axis].values, ", ")));
      }
    }
    keep.emplace_back(axis, std::set<std::string>(values.begin(), values.end()));
  }
  std::vector<SweepPoint> kept;
  for (const SweepPoint& p : points) {
    if (std::all_of(keep.begin(), keep.end(),
                    [&](const auto& k) { return k.second.contains(p.values[k.first]); }))
      kept.push_back(p);
  }
  return kept;
}

}  // namespace bagflow::studies
