// A calibration file → Calibration (docs/calibration.md). Parsing only; its rules against the scenario are
// network/calibration.cc's.
#include "network/calibration.h"
#include "network/scenario_bounds.h"
#include "network/scenario_loader.h"
#include "network/yaml_reading_internal.h"

#include "core/files.h"

namespace bagflow::network {
namespace {

using yaml_reading::Echo;
using yaml_reading::ForEachItem;
using yaml_reading::Section;

// A calibration file (docs/calibration.md); its rules against the scenario are network/calibration.cc's.
Calibration ParseCalibration(const YAML::Node& doc, const std::string& source) {
  if (!doc.IsDefined() || !doc.IsMap())
    throw core::InputError(source, "a calibration file must be a YAML map");
  const Section root(doc, "", source);
  root.AllowOnly(
      {"format", "scenario", "layout_sha256", "seed", "stations", "tracks", "merges", "travel_time"});
  if (const std::string format = root.Require<std::string>("format"); format != kCalibrationFormat) {
    root.Fail("format",
              fmt::format("{} is not {}, the format this bagflow reads", Echo(format), kCalibrationFormat));
  }
  Calibration c;
  c.source_path = source;
  c.scenario_name = root.Get<std::string>("scenario", "");
  c.layout_sha256 = root.Require<std::string>("layout_sha256");
  c.seed = root.Get<int>("seed", c.seed);
  ForEachItem(root, "stations", [&](const Section& st) {
    st.AllowOnly({"id", "in_rate_carts_per_s", "out_rate_carts_per_s"});
    c.stations.push_back({st.Require<std::string>("id"), st.Require<double>("in_rate_carts_per_s"),
                          st.Require<double>("out_rate_carts_per_s")});
  });
  ForEachItem(root, "tracks", [&](const Section& t) {
    t.AllowOnly({"id", "saturation_flow_carts_per_s", "capacity_carts", "jam_spacing_m"});
    c.tracks.push_back({t.Require<std::string>("id"), t.Require<double>("saturation_flow_carts_per_s"),
                        t.Require<int>("capacity_carts"), t.Require<double>("jam_spacing_m")});
  });
  ForEachItem(root, "merges", [&](const Section& m) {
    m.AllowOnly({"junction", "capacity_carts_per_s", "inputs", "yield"});
    MergeCalibration merge{
        m.Require<std::string>("junction"), m.Require<double>("capacity_carts_per_s"), {}, std::nullopt};
    if (!m.Has("inputs")) m.Fail(m.Path("inputs"), "is required");
    ForEachItem(m, "inputs", [&](const Section& in) {
      in.AllowOnly({"link", "capacity_carts_per_s"});
      merge.inputs.push_back({in.Require<std::string>("link"), in.Require<double>("capacity_carts_per_s")});
    });
    if (m.Has("yield")) {
      const Section y = m.Child("yield");
      y.AllowOnly({"minor", "major", "alone_carts_per_s", "block_s"});
      merge.yield = MergeYield{y.Require<std::string>("minor"), y.Require<std::string>("major"),
                               y.Require<double>("alone_carts_per_s"), y.Require<double>("block_s")};
    }
    c.merges.push_back(std::move(merge));
  });
  if (root.Has("travel_time")) {
    const Section t = root.Child("travel_time");
    t.AllowOnly({"experiment", "traversals", "jam_density_per_m", "discharge_carts_per_s",
                 "greenshields_jam_density_per_m", "triangular_wave_speed_mps", "bpr_alpha", "bpr_beta"});
    TravelTimeCalibration fit;
    fit.experiment = t.Require<std::string>("experiment");
    fit.traversals = t.Require<int>("traversals");
    fit.jam_density_per_m = t.Require<double>("jam_density_per_m");
    fit.discharge_carts_per_s = t.Require<double>("discharge_carts_per_s");
    fit.greenshields_jam_density_per_m = t.Require<double>("greenshields_jam_density_per_m");
    fit.triangular_wave_speed_mps = t.Require<double>("triangular_wave_speed_mps");
    fit.bpr_alpha = t.Require<double>("bpr_alpha");
    fit.bpr_beta = t.Require<double>("bpr_beta");
    c.travel_time = fit;
  }
  return c;
}

}  // namespace

Calibration LoadCalibration(const std::string& path, const Scenario& scenario) {
  return LoadCalibrationFromString(core::ReadRegularFile(path, "calibration file", kMaxScenarioBytes), path,
                                   scenario);
}

Calibration LoadCalibrationFromString(const std::string& yaml_text, const std::string& source_name,
                                      const Scenario& scenario) {
  const YAML::Node doc = yaml_reading::LoadSingleDocument(yaml_text, source_name);
  yaml_reading::CheckDocument(doc, source_name);
  Calibration calibration = ParseCalibration(doc, source_name);
  ValidateCalibration(calibration, scenario);
  return calibration;
}

}  // namespace bagflow::network
