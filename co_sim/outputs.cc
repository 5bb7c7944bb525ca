#include "co_sim/outputs.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "co_sim/predictions.h"
#include "core/error.h"
#include "core/files.h"

namespace bagflow::co_sim {
namespace {

// ordered_json keeps keys in insertion order: the order of docs/outputs.md, and per_destination in scenario
// order.
using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr char kControllerHeader[] = "step,t_s,solve_ms,status,objective,iterations,fallback";

// ---- files ----------------------------------------------------------------------------------------------

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  core::WriteFileAtomically(path.string(), text);
}

std::string ReadTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path.string(), "cannot be read (missing?)");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---- summary.json: writing -------------------------------------------------------------------------------

// A number of the summary; JSON has no NaN or infinity (nlohmann would silently write null).
double Finite(double value, const char* key) {
  BAGFLOW_ASSERT(std::isfinite(value), "summary.json: '{}' is {}, not a finite number", key, value);
  return value;
}

template <typename T>
Json OrNull(const std::optional<T>& value) {
  return value ? Json(*value) : Json(nullptr);
}

Json OrNull(const std::optional<double>& value, const char* key) {
  return value ? Json(Finite(*value, key)) : Json(nullptr);
}

Json StatsJson(const std::optional<Stats>& stats, const char* key) {
  if (!stats) return nullptr;
  Json j = Json::object();
  j["min"] = Finite(stats->min, key);
  j["median"] = Finite(stats->median, key);
  j["mean"] = Finite(stats->mean, key);
  j["p95"] = Finite(stats->p95, key);
  j["max"] = Finite(stats->max, key);
  return j;
}

Json OptionsJson(const RunOptionsEcho& o) {
  Json j = Json::object();
  j["view"] = o.view;
  j["dt_s"] = Finite(o.dt_s, "options.dt_s");
  j["horizon"] = OrNull(o.horizon);
  j["ilp_iterations"] = OrNull(o.ilp_iterations);
  j["disturbance"] = o.disturbance;
  j["sumo_step_s"] = OrNull(o.sumo_step_s, "options.sumo_step_s");
  j["duration_s"] = Finite(o.duration_s, "options.duration_s");
  j["control_every_steps"] = o.control_every_steps;
  j["controller_cost"] = o.controller_cost ? Json(*o.controller_cost) : Json(nullptr);  // extension
  if (!o.scenario_overrides.empty()) {
    Json overrides = Json::object();
    for (const auto& [name, factor] : o.scenario_overrides)
      overrides[name] = Finite(factor, "options.scenario_overrides");
    j["scenario_overrides"] = overrides;
  }
  if (!o.scenario_settings.empty()) j["scenario_settings"] = o.scenario_settings;
  return j;
}

Json DestinationJson(const DestinationKpi& d);
class ObjectReader;
DestinationKpi ReadDestination(const ObjectReader& r, const std::string& id);

Json KpiJson(const Kpi& k) {
  Json j = Json::object();
  j["bags_total"] = Finite(k.bags_total, "kpi.bags_total");
  j["bags_delivered"] = Finite(k.bags_delivered, "kpi.bags_delivered");
  j["bags_on_time"] = Finite(k.bags_on_time, "kpi.bags_on_time");
  j["bags_early"] = Finite(k.bags_early, "kpi.bags_early");
  j["bags_late"] = Finite(k.bags_late, "kpi.bags_late");
  j["bags_undelivered"] = Finite(k.bags_undelivered, "kpi.bags_undelivered");
  j["on_time_share"] = Finite(k.on_time_share, "kpi.on_time_share");
  j["loss_share"] = Finite(k.loss_share, "kpi.loss_share");
  j["closed_loop_cost"] = OrNull(k.closed_loop_cost, "kpi.closed_loop_cost");
  j["cart_km_loaded"] = Finite(k.cart_km_loaded, "kpi.cart_km_loaded");
  j["cart_km_empty"] = Finite(k.cart_km_empty, "kpi.cart_km_empty");
  j["peak_ebs"] = Finite(k.peak_ebs, "kpi.peak_ebs");
  j["peak_link_queue"] = Finite(k.peak_link_queue, "kpi.peak_link_queue");
  j["capacity_violations"] = k.capacity_violations;
  j["blocked_flow"] = Finite(k.blocked_flow, "kpi.blocked_flow");
  j["fleet_violations"] = k.fleet_violations;
  j["teleports"] = OrNull(k.teleports);
  j["collisions"] = OrNull(k.collisions);
  j["route_changes_refused"] = OrNull(k.route_changes_refused);
  j["fallbacks"] = k.fallbacks;
  j["throughput_bags_per_h"] = Finite(k.throughput_bags_per_h, "kpi.throughput_bags_per_h");
  j["system_time_s"] = StatsJson(k.system_time_s, "kpi.system_time_s");
  j["controller_ms"] = StatsJson(k.controller_ms, "kpi.controller_ms");
  j["gridlock"] = k.gridlock;
  j["gridlock_t_s"] = OrNull(k.gridlock_t_s, "kpi.gridlock_t_s");
  j["gridlock_where"] = OrNull(k.gridlock_where);
  if (k.by_time_written) {  // docs/outputs.md, "KPIs after the warm-up"
    const WarmupKpi& w = k.by_time;
    j["warmup_s"] = Finite(w.warmup_s, "kpi.warmup_s");
    j["period_s"] = Finite(w.period_s, "kpi.period_s");
    j["after_warmup"] = DestinationJson(w.after);  // the same six counts as a destination's
    Json periods = Json::array();
    for (const PeriodThroughput& p : w.throughput_by_period) {
      periods.push_back(
          {{"start_s", Finite(p.start_s, "kpi.throughput_by_period.start_s")},
           {"end_s", Finite(p.end_s, "kpi.throughput_by_period.end_s")},
           {"bags_delivered", Finite(p.bags_delivered, "kpi.throughput_by_period.bags_delivered")},
           {"bags_per_h", Finite(p.bags_per_h, "kpi.throughput_by_period.bags_per_h")}});
    }
    j["throughput_by_period"] = periods;
  }
  return j;
}

Json DestinationJson(const DestinationKpi& d) {
  Json j = Json::object();
  j["bags_total"] = Finite(d.bags_total, "per_destination.bags_total");
  j["bags_on_time"] = Finite(d.bags_on_time, "per_destination.bags_on_time");
  j["bags_early"] = Finite(d.bags_early, "per_destination.bags_early");
  j["bags_late"] = Finite(d.bags_late, "per_destination.bags_late");
  j["bags_undelivered"] = Finite(d.bags_undelivered, "per_destination.bags_undelivered");
  j["on_time_share"] = Finite(d.on_time_share, "per_destination.on_time_share");
  // An extension of the summary for reports (docs/outputs.md); left out when the station has no (finite)
  // window.
  if (std::isfinite(d.window_open_s) && std::isfinite(d.window_close_s)) {
    j["window_s"] = Json::array({d.window_open_s, d.window_close_s});
  }
  return j;
}

Json DestinationsJson(const std::vector<DestinationKpi>& destinations) {
  Json j = Json::object();
  for (const DestinationKpi& d : destinations) {
    BAGFLOW_ASSERT(!d.id.empty(), "summary.json: a destination without an id");
    BAGFLOW_ASSERT(!j.contains(d.id), "summary.json: destination '{}' appears twice", d.id);
    j[d.id] = DestinationJson(d);
  }
  return j;
}

Json ProvenanceJson(const Provenance& p) {
  Json j = Json::object();
  j["bagflow_commit"] = p.bagflow_commit;
  j["sumo_version"] = p.sumo_version;
  j["clp_version"] = p.clp_version;
  j["ipopt_version"] = p.ipopt_version;
  Json files = Json::object();
  for (const auto& [path, sha256] : p.files) files[path] = sha256;
  j["files"] = files;
  return j;
}

// ---- summary.json: reading -------------------------------------------------------------------------------

// Typed access to one JSON object, with errors naming the file and the key's path ("kpi.bags_total").
class ObjectReader {
 public:
  ObjectReader(const Json& object, std::string where, std::string path)
      : object_(object), where_(std::move(where)), path_(std::move(path)) {
    if (!object_.is_object()) Fail("", "must be an object");
  }

  const Json& Get(const char* key) const {
    const auto it = object_.find(key);
    if (it == object_.end()) Fail(key, "missing");
    return *it;
  }
  const Json* Find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  bool IsNull(const char* key) const { return Get(key).is_null(); }
  double Number(const char* key) const { return Typed<double>(key, Get(key).is_number(), "a number"); }
  int Integer(const char* key) const { return Typed<int>(key, Get(key).is_number_integer(), "an integer"); }
  bool Bool(const char* key) const { return Typed<bool>(key, Get(key).is_boolean(), "true or false"); }
  std::string String(const char* key) const {
    return Typed<std::string>(key, Get(key).is_string(), "a string");
  }
  std::optional<double> OptionalNumber(const char* key) const {
    return IsNull(key) ? std::nullopt : std::optional<double>(Number(key));
  }
  std::optional<int> OptionalInteger(const char* key) const {
    return IsNull(key) ? std::nullopt : std::optional<int>(Integer(key));
  }
  std::optional<std::string> OptionalString(const char* key) const {
    return IsNull(key) ? std::nullopt : std::optional<std::string>(String(key));
  }
  ObjectReader Object(const char* key) const { return ObjectReader(Get(key), where_, Path(key)); }
  /// An item of the array under `key`.
  ObjectReader Item(const char* key, const Json& item) const {
    return ObjectReader(item, where_, Path(key) + "[]");
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& rule) const {
    const std::string path = key.empty() ? path_ : Path(key);
    throw core::InputError(where_,
                           path.empty() ? "the top level " + rule : fmt::format("'{}': {}", path, rule));
  }

 private:
  template <typename T>
  T Typed(const char* key, bool ok, const char* expected) const {
    if (!ok) Fail(key, fmt::format("{} must be {}", Get(key).dump(), expected));
    return Get(key).get<T>();
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const Json& object_;
  std::string where_;
  std::string path_;
};

std::optional<Stats> ReadStats(const ObjectReader& parent, const char* key) {
  if (parent.IsNull(key)) return std::nullopt;
  const ObjectReader r = parent.Object(key);
  return Stats{r.Number("min"), r.Number("median"), r.Number("mean"), r.Number("p95"), r.Number("max")};
}

RunOptionsEcho ReadOptions(const ObjectReader& r) {
  RunOptionsEcho o;
  o.view = r.String("view");
  o.dt_s = r.Number("dt_s");
  o.horizon = r.OptionalInteger("horizon");
  o.ilp_iterations = r.OptionalInteger("ilp_iterations");
  if (r.Find("controller_cost") != nullptr) o.controller_cost = r.OptionalString("controller_cost");
  o.disturbance = r.String("disturbance");
  o.sumo_step_s = r.OptionalNumber("sumo_step_s");
  o.duration_s = r.Number("duration_s");
  o.control_every_steps = r.Integer("control_every_steps");
  if (r.Find("scenario_overrides") != nullptr) {
    const ObjectReader overrides = r.Object("scenario_overrides");
    for (const auto& [name, value] : r.Get("scenario_overrides").items())
      o.scenario_overrides.emplace_back(name, overrides.Number(name.c_str()));
  }
  if (r.Find("scenario_settings") != nullptr) {
    const Json& settings = r.Get("scenario_settings");
    for (std::size_t i = 0; settings.is_array() && i < settings.size(); ++i) {
      if (!settings[i].is_string()) break;
      o.scenario_settings.push_back(settings[i].get<std::string>());
    }
    if (!settings.is_array() || o.scenario_settings.size() != settings.size())
      r.Fail("scenario_settings", "must be a list of strings");
  }
  return o;
}

Kpi ReadKpi(const ObjectReader& r) {
  Kpi k;
  k.bags_total = r.Number("bags_total");
  k.bags_delivered = r.Number("bags_delivered");
  k.bags_on_time = r.Number("bags_on_time");
  k.bags_early = r.Number("bags_early");
  k.bags_late = r.Number("bags_late");
  k.bags_undelivered = r.Number("bags_undelivered");
  k.on_time_share = r.Number("on_time_share");
  k.loss_share = r.Number("loss_share");
  k.closed_loop_cost = r.OptionalNumber("closed_loop_cost");
  k.cart_km_loaded = r.Number("cart_km_loaded");
  k.cart_km_empty = r.Number("cart_km_empty");
  k.peak_ebs = r.Number("peak_ebs");
  k.peak_link_queue = r.Number("peak_link_queue");
  k.capacity_violations = r.Integer("capacity_violations");
  k.blocked_flow = r.Number("blocked_flow");
  k.fleet_violations = r.Integer("fleet_violations");
  k.teleports = r.OptionalInteger("teleports");
  k.collisions = r.OptionalInteger("collisions");
  k.route_changes_refused = r.OptionalInteger("route_changes_refused");
  k.fallbacks = r.Integer("fallbacks");
  k.throughput_bags_per_h = r.Number("throughput_bags_per_h");
  k.system_time_s = ReadStats(r, "system_time_s");
  k.controller_ms = ReadStats(r, "controller_ms");
  k.gridlock = r.Bool("gridlock");
  k.gridlock_t_s = r.OptionalNumber("gridlock_t_s");
  k.gridlock_where = r.OptionalString("gridlock_where");
  k.by_time_written = r.Find("after_warmup") != nullptr;
  if (k.by_time_written) {
    WarmupKpi& w = k.by_time;
    w.warmup_s = r.Number("warmup_s");
    w.period_s = r.Number("period_s");
    w.after = ReadDestination(r.Object("after_warmup"), "after_warmup");
    const Json& periods = r.Get("throughput_by_period");
    if (!periods.is_array()) r.Fail("throughput_by_period", "must be an array");
    for (const Json& item : periods) {
      const ObjectReader p = r.Item("throughput_by_period", item);
      w.throughput_by_period.push_back(
          {p.Number("start_s"), p.Number("end_s"), p.Number("bags_delivered"), p.Number("bags_per_h")});
    }
  } else {  // a summary without the section: no warm-up, so the totals are the after-warm-up figures
    k.by_time.after = {"after_warmup",     k.bags_total,    k.bags_on_time, k.bags_early, k.bags_late,
                       k.bags_undelivered, k.on_time_share, kNaN,           kNaN};
  }
  return k;
}

DestinationKpi ReadDestination(const ObjectReader& r, const std::string& id) {
  DestinationKpi d;
  d.id = id;
  d.bags_total = r.Number("bags_total");
  d.bags_on_time = r.Number("bags_on_time");
  d.bags_early = r.Number("bags_early");
  d.bags_late = r.Number("bags_late");
  d.bags_undelivered = r.Number("bags_undelivered");
  d.on_time_share = r.Number("on_time_share");
  d.window_open_s = d.window_close_s = kNaN;
  if (const Json* w = r.Find("window_s")) {
    if (!w->is_array() || w->size() != 2 || !(*w)[0].is_number() || !(*w)[1].is_number()) {
      r.Fail("window_s", fmt::format("{} must be [open, close] in seconds", w->dump()));
    }
    d.window_open_s = (*w)[0].get<double>();
    d.window_close_s = (*w)[1].get<double>();
  }
  return d;
}

Provenance ReadProvenance(const ObjectReader& r) {
  Provenance p;
  p.bagflow_commit = r.String("bagflow_commit");
  p.sumo_version = r.String("sumo_version");
  p.clp_version = r.String("clp_version");
  p.ipopt_version = r.String("ipopt_version");
  const ObjectReader files = r.Object("files");
  for (const auto& [path, value] : r.Get("files").items())
    p.files.emplace_back(path, files.String(path.c_str()));
  return p;
}

// ---- CSV
// ---------------------------------------------------------------------------------------------------

void AppendRecord(std::string& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out += ',';
    out += CsvField(fields[i]);
  }
  out += '\n';
}

// A numeric CSV field: "" is NaN; anything else must parse completely ("C" locale, from_chars).
double ParseNumber(const std::string& field, const std::string& where, std::size_t line,
                   const std::string& column) {
  if (field.empty()) return kNaN;
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    throw core::InputError(where,
                           fmt::format("line {}: column '{}': '{}' is not a number", line, column, field));
  }
  return value;
}

int ParseInteger(const std::string& field, const std::string& where, std::size_t line,
                 const std::string& column) {
  int value = 0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (field.empty() || ec != std::errc() || ptr != end) {
    throw core::InputError(where,
                           fmt::format("line {}: column '{}': '{}' is not an integer", line, column, field));
  }
  return value;
}

// The records of a CSV text with the first one as the header; every record must have the header's width.
std::vector<std::vector<std::string>> ParseTable(std::string_view text, const std::string& where) {
  std::vector<std::vector<std::string>> records = ParseCsv(text, where);
  if (records.empty()) throw core::InputError(where, "empty: no header row");
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (records[i].size() != records[0].size()) {
      throw core::InputError(where, fmt::format("record {}: {} fields, the header has {}", i + 1,
                                                records[i].size(), records[0].size()));
    }
  }
  return records;
}

ControllerRecord ParseControllerRecord(const std::vector<std::string>& f, const std::string& where,
                                       std::size_t line) {
  ControllerRecord r;
  r.step = ParseInteger(f[0], where, line, "step");
  r.t_s = ParseNumber(f[1], where, line, "t_s");
  r.solve_ms = ParseNumber(f[2], where, line, "solve_ms");
  r.status = f[3];
  r.objective = ParseNumber(f[4], where, line, "objective");
  r.iterations = ParseInteger(f[5], where, line, "iterations");
  if (f[6] != "0" && f[6] != "1") {
    throw core::InputError(where, fmt::format("line {}: column 'fallback': '{}' must be 0 or 1", line, f[6]));
  }
  r.fallback = f[6] == "1";
  return r;
}

}  // namespace

// ---- public: CSV -----------------------------------------------------------------------------------------

std::string PredictionsCsv(const std::vector<PredictionSeries>& series,
                           const std::vector<PredictionRecord>& records, double dt_s) {
  std::string text = "step,t_s,k,target_step,quantity,source,entity,destination,predicted,realised\n";
  for (const PredictionRecord& r : records) {
    const PredictionSeries& s = series.at(r.series);
    text +=
        fmt::format("{},{},{},{},{},{},{},{},{},{}\n", r.step, core::CsvNumber(r.step * dt_s), r.k,
                    r.step + r.k - 1, s.quantity, core::CsvField(s.source), core::CsvField(s.entity),
                    core::CsvField(s.destination), core::CsvNumber(r.predicted), core::CsvNumber(r.realised));
  }
  return text;
}

std::vector<PredictionRow> ParsePredictionsCsv(const std::string& text, const std::string& where) {
  const std::vector<std::vector<std::string>> records = ParseTable(text, where);
  const std::vector<std::string> header = {"step",   "t_s",    "k",           "target_step", "quantity",
                                           "source", "entity", "destination", "predicted",   "realised"};
  if (records[0] != header) {
    throw core::InputError(where, fmt::format("line 1: the header must be '{}'", fmt::join(header, ",")));
  }
  std::vector<PredictionRow> rows;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const std::vector<std::string>& f = records[i];
    PredictionRow r;
    r.step = ParseInteger(f[0], where, i + 1, "step");
    r.t_s = ParseNumber(f[1], where, i + 1, "t_s");
    r.k = ParseInteger(f[2], where, i + 1, "k");
    r.target_step = ParseInteger(f[3], where, i + 1, "target_step");
    if (r.k < 1)
      throw core::InputError(where, fmt::format("line {}: column 'k': {} must be >= 1", i + 1, r.k));
    r.quantity = f[4];
    r.source = f[5];
    r.entity = f[6];
    r.destination = f[7];
    r.predicted = ParseNumber(f[8], where, i + 1, "predicted");
    r.realised = ParseNumber(f[9], where, i + 1, "realised");
    rows.push_back(std::move(r));
  }
  return rows;
}

// ---- public: timeseries.csv / controller.csv -------------------------------------------------------------

std::string TimeSeriesCsv(const TimeSeries& series) {
  std::string out;
  AppendRecord(out, series.columns);
  for (std::size_t r = 0; r < series.rows.size(); ++r) {
    const std::vector<double>& row = series.rows[r];
    BAGFLOW_ASSERT(row.size() == series.columns.size(), "timeseries row {} has {} values for {} columns", r,
                   row.size(), series.columns.size());
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) out += ',';
      out += CsvNumber(row[c]);
    }
    out += '\n';
  }
  return out;
}

TimeSeries ParseTimeSeriesCsv(const std::string& text, const std::string& where) {
  std::vector<std::vector<std::string>> records = ParseTable(text, where);
  TimeSeries series;
  series.columns = std::move(records[0]);
  for (std::size_t r = 1; r < records.size(); ++r) {
    std::vector<double> row;
    row.reserve(series.columns.size());
    for (std::size_t c = 0; c < series.columns.size(); ++c) {
      row.push_back(ParseNumber(records[r][c], where, r + 1, series.columns[c]));
    }
    series.rows.push_back(std::move(row));
  }
  return series;
}

std::string ControllerCsv(const std::vector<ControllerRecord>& log) {
  std::string out = std::string(kControllerHeader) + "\n";
  for (const ControllerRecord& r : log) {
    out += fmt::format("{},{},{},{},{},{},{}\n", r.step, CsvNumber(r.t_s), CsvNumber(r.solve_ms),
                       CsvField(r.status), CsvNumber(r.objective), r.iterations, r.fallback ? 1 : 0);
  }
  return out;
}

std::vector<ControllerRecord> ParseControllerCsv(const std::string& text, const std::string& where) {
  const std::vector<std::vector<std::string>> records = ParseTable(text, where);
  std::string header;
  AppendRecord(header, records[0]);
  if (header != std::string(kControllerHeader) + "\n") {
    throw core::InputError(where, fmt::format("header must be '{}'", kControllerHeader));
  }
  std::vector<ControllerRecord> log;
  for (std::size_t r = 1; r < records.size(); ++r) {
    log.push_back(ParseControllerRecord(records[r], where, r + 1));
  }
  return log;
}

// ---- public: summary.json --------------------------------------------------------------------------------

std::string SummaryJson(const RunResult& result) {
  Json j = Json::object();
  j["scenario"] = result.scenario;
  j["plant"] = result.plant;
  j["controller"] = result.controller;
  j["seed"] = result.seed;
  j["options"] = OptionsJson(result.options);
  j["kpi"] = KpiJson(result.kpi);
  j["per_destination"] = DestinationsJson(result.per_destination);
  j["status"] = ToString(result.status);
  j["provenance"] = ProvenanceJson(result.provenance);
  return j.dump(2) + "\n";
}

RunResult ParseSummaryJson(const std::string& text, const std::string& where) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw core::InputError(where, fmt::format("not valid JSON: {}", e.what()));
  }
  const ObjectReader top(j, where, "");
  RunResult result;
  result.scenario = top.String("scenario");
  result.plant = top.String("plant");
  result.controller = top.String("controller");
  result.seed = top.Integer("seed");
  result.options = ReadOptions(top.Object("options"));
  result.kpi = ReadKpi(top.Object("kpi"));
  const ObjectReader destinations = top.Object("per_destination");
  for (const auto& [id, value] : top.Get("per_destination").items()) {
    result.per_destination.push_back(ReadDestination(destinations.Object(id.c_str()), id));
  }
  if (top.Find("status") != nullptr) {  // read when present, so that any run directory can be reported
    const std::string status = top.String("status");
    const std::optional<RunStatus> parsed = ParseRunStatus(status);
    if (!parsed)
      top.Fail("status", fmt::format("'{}' must be completed, interrupted, failed or gridlock", status));
    result.status = *parsed;
  }
  if (top.Find("provenance") != nullptr) result.provenance = ReadProvenance(top.Object("provenance"));
  return result;
}

// ---- public: the run directory ---------------------------------------------------------------------------

void WriteRunDirectory(const RunResult& result, const std::string& dir) {
  const std::filesystem::path root(dir);
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec || !std::filesystem::is_directory(root)) {
    throw core::RuntimeError(
        fmt::format("cannot create the run directory '{}': {}", dir, ec ? ec.message() : "not a directory"));
  }
  // The CSVs first: should the summary hit a bug (a NaN KPI), the recorded run is still on disk.
  WriteTextFile(root / kTimeSeriesFile, TimeSeriesCsv(result.timeseries));
  WriteTextFile(root / kControllerFile, ControllerCsv(result.controller_log));
  if (!result.prediction_series.empty()) {
    WriteTextFile(root / kPredictionsFile,
                  PredictionsCsv(result.prediction_series, result.predictions, result.options.dt_s));
  }
  WriteTextFile(root / kSummaryFile, SummaryJson(result));
}

RunResult ReadRunDirectory(const std::string& dir) {
  const std::filesystem::path root(dir);
  if (!std::filesystem::is_directory(root)) throw core::InputError(dir, "not a directory");
  const std::filesystem::path summary = root / kSummaryFile;
  if (!std::filesystem::exists(summary)) {
    throw core::InputError(
        dir, fmt::format("no {}: not a run directory (bagflow run --out DIR writes one)", kSummaryFile));
  }
  RunResult result = ParseSummaryJson(ReadTextFile(summary), summary.string());
  const std::filesystem::path series = root / kTimeSeriesFile;
  result.timeseries = ParseTimeSeriesCsv(ReadTextFile(series), series.string());
  const std::filesystem::path controller = root / kControllerFile;
  result.controller_log = ParseControllerCsv(ReadTextFile(controller), controller.string());
  return result;
}

}  // namespace bagflow::co_sim
