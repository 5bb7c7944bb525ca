// Benches of the SUMO plant (docs/bench-sumo.md): the bridge's share of a step next to SUMO's own
// step on ch4-robust, the co-simulation against bare SUMO replaying the same carts on the same routes, and
// the real-time factor of `bagflow run` on ch2-integrated with its default controller.
//
// One SumoSession per process at a time (libsumo is a singleton): every plant and the bare replay's session
// are closed before the next one starts.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "bench/bench.h"
#include "bench/benches.h"
#include "co_sim/assemble.h"
#include "co_sim/engine.h"
#include "co_sim/run.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/steps.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "model/link_model.h"
#include "network/scenario_loader.h"
#include "sumo_bridge/replay.h"
#include "sumo_bridge/sumo_session.h"
#include "sumo_bridge/traversal.h"
#include "sumo_plant/sumo_link_plant.h"

namespace bagflow::bench {
namespace {

using core::Clock;
using core::SecondsSince;

constexpr int kBareRepeats = 3;

std::string OutDir(const std::string& name) {
  const std::string dir = std::string(BAGFLOW_BINARY_DIR) + "/bench-out/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Forwards to a plant and times Observe(), the measurement's mapping into the model view, which the engine
// calls outside Step().
class ObserveTimer : public model::Plant {
 public:
  explicit ObserveTimer(model::Plant& inner) : inner_(inner) {}
  network::View view() const override { return inner_.view(); }
  std::string kind() const override { return inner_.kind(); }
  model::Observation Observe() const override {
    const auto start = Clock::now();
    model::Observation o = inner_.Observe();
    observe_wall_s_ += SecondsSince(start);
    return o;
  }
  model::PlantStep Step(const Eigen::VectorXd& inputs, const Eigen::VectorXd& demand) override {
    return inner_.Step(inputs, demand);
  }
  void SetTrackCapacityFactor(int track, double factor) override {
    inner_.SetTrackCapacityFactor(track, factor);
  }
  void SetTrackClosed(int track, bool closed) override { inner_.SetTrackClosed(track, closed); }
  void SetStationOutage(int station, bool out) override { inner_.SetStationOutage(station, out); }
  std::vector<std::string> RecordColumns() const override { return inner_.RecordColumns(); }
  model::PlantSnapshot Snapshot() const override { return inner_.Snapshot(); }
  double bags_arrived() const override { return inner_.bags_arrived(); }
  double bags_delivered() const override { return inner_.bags_delivered(); }
  double observe_wall_s() const { return observe_wall_s_; }

 private:
  model::Plant& inner_;
  mutable double observe_wall_s_ = 0.0;
};

// What the ch4 co-simulation leaves for the two figures.
struct CoSimRun {
  double sumo_wall_s = 0.0;     // SUMO's own simulation steps, t = 0 … end
  double step_wall_s = 0.0;     // the plant's Step() as a whole
  double observe_wall_s = 0.0;  // the plant's Observe()
  double engine_wall_s = 0.0;   // RunEngine as a whole (controller, recording and KPIs included)
  double controller_ms_mean = 0.0;
  double t0_sumo_s = 0.0, end_sumo_s = 0.0;  // SUMO time at model t = 0 and at the end
  int steps = 0;
  double bags_delivered = 0.0;
  std::vector<sumo_bridge::InitialStay> fleet;
  std::vector<sumo_bridge::Traversal> traversals;
  sumo_bridge::ExportResult exported;
};

// ch4-robust on SUMO with the static controller, assembled as RunScenario does, with the plant at hand.
CoSimRun Ch4CoSim(const network::Scenario& s, const std::string& dir) {
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::DemandIndex demand = model::DemandIndex::Build(s, graph);
  const model::LinkModel model = model::LinkModel::Build(s, graph);
  co_sim::RunRequest request;
  request.plant = "sumo";
  request.controller = "static";
  co_sim::ControllerAssembly control = co_sim::AssembleLinkControllers(s, model, "static", request);
  sumo_plant::SumoLinkPlant plant(model, sumo_plant::SumoPlantOptions{dir + "/sumo", request.seed});
  ObserveTimer timed(plant);
  co_sim::EngineOptions options;
  options.seed = request.seed;
  options.horizon_steps = control.horizon.value_or(1);
  const int num_steps = core::CeilSteps(s.time.duration_s, s.time.dt_s, 0).steps;
  options.disturbance = model::MakeDisturbance(s, demand, "nominal", num_steps);
  const co_sim::EngineParts parts{
      &s, &graph, &demand, &timed, control.controller.get(), control.fallback.get(), control.cost.get()};
  CoSimRun r;
  r.t0_sumo_s = plant.fleet().time_s();
  const auto start = Clock::now();
  const co_sim::RunResult result = co_sim::RunEngine(parts, options);
  r.engine_wall_s = SecondsSince(start);
  r.end_sumo_s = plant.fleet().time_s();
  r.sumo_wall_s = plant.sumo_wall_s();
  r.step_wall_s = plant.step_wall_s();
  r.observe_wall_s = timed.observe_wall_s();
  r.controller_ms_mean = result.kpi.controller_ms ? result.kpi.controller_ms->mean : 0.0;
  r.steps = static_cast<int>(std::lround((r.end_sumo_s - r.t0_sumo_s) / s.time.dt_s));
  r.bags_delivered = plant.bags_delivered();
  r.fleet = plant.fleet().initial_stays();
  r.traversals = plant.traversals();
  r.exported = plant.exported();
  return r;
}

// ---------------------------------------------------------------------------------------------------------
// Bare SUMO: the co-simulation's carts replayed from their traversals, no TraCI call but stepping.

// The export's parking area on each edge.
std::map<std::string, std::string> ParkingAreaByEdge(const sumo_bridge::ExportResult& exported) {
  std::map<std::string, std::string> by_edge;
  for (const auto& a : exported.parking_areas) by_edge[a.edge_id] = a.id;
  return by_edge;
}

// The replay's route file and configuration next to the co-simulation's exported network; returns the
// configuration's path and counts the carts replayed.
std::string WriteReplay(const CoSimRun& run, const std::string& dir, double step_s, int* carts) {
  const sumo_bridge::ReplayPlan plan = sumo_bridge::PlanReplay(
      run.fleet, run.traversals, ParkingAreaByEdge(run.exported), step_s, "the co-simulation");
  const std::string routes = sumo_bridge::ReplayRoutesXml(plan, run.exported.vtype_id);
  std::ofstream(dir + "/replay.rou.xml") << routes;
  const std::string config = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<configuration>\n    <input>\n"
      "        <net-file value=\"{}\"/>\n        <route-files value=\"{},{}\"/>\n"
      "        <additional-files value=\"{}\"/>\n    </input>\n"
      "    <time>\n        <step-length value=\"{}\"/>\n    </time>\n"
      "    <processing>\n        <time-to-teleport value=\"-1\"/>\n"
      "        <collision.action value=\"warn\"/>\n    </processing>\n</configuration>\n",
      run.exported.net_path, run.exported.routes_path, dir + "/replay.rou.xml", run.exported.additional_path,
      step_s);
  std::ofstream(dir + "/replay.sumocfg") << config;
  *carts = static_cast<int>(plan.vehicles.size());
  return dir + "/replay.sumocfg";
}

struct BareRun {
  double wall_s = 0.0;       // stepping from the co-simulation's t = 0 to its end
  double step_wall_s = 0.0;  // of which inside SUMO's steps
  int vehicles_at_end = 0;
};

BareRun ReplayBare(const std::string& config, double t0_sumo_s, double end_sumo_s, double step_s) {
  sumo_bridge::SumoSessionOptions o;
  o.config_path = config;
  o.seed = 1;
  sumo_bridge::SumoSession session = sumo_bridge::SumoSession::Start(o);
  BAGFLOW_ASSERT(std::abs(session.step_length_s() - step_s) < 1e-9, "replay step {} s, co-simulation {} s",
                 session.step_length_s(), step_s);
  while (session.time_s() < t0_sumo_s - 1e-9) session.Step();
  const double before_s = session.step_wall_s();
  BareRun r;
  const auto start = Clock::now();
  while (session.time_s() < end_sumo_s - 1e-9) session.Step();
  r.wall_s = SecondsSince(start);
  r.step_wall_s = session.step_wall_s() - before_s;
  r.vehicles_at_end = session.VehicleCount();
  session.Close();
  return r;
}

std::vector<BenchResult> Ch4Figures() {
  const network::Scenario s =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch4-robust.yaml");
  const std::string dir = OutDir("ch4.sumo");
  const CoSimRun run = Ch4CoSim(s, dir);
  const double bridge_s = run.step_wall_s - run.sumo_wall_s;
  const double sumo_steps = (run.end_sumo_s - run.t0_sumo_s) / s.sumo.step_s;
  BenchResult bridge{"ch4.sumo.bridge_over_sumo_step",
                     (bridge_s + run.observe_wall_s) / run.sumo_wall_s,
                     "ratio",
                     {{"controller", "static"},
                      {"model_steps", run.steps},
                      {"sumo_steps", std::lround(sumo_steps)},
                      {"sumo_step_ms", 1e3 * run.sumo_wall_s / sumo_steps},
                      {"bridge_in_step_ms", 1e3 * bridge_s / sumo_steps},
                      {"observe_ms_per_model_step", 1e3 * run.observe_wall_s / run.steps},
                      {"step_only_ratio", bridge_s / run.sumo_wall_s},
                      {"target", 0.25},
                      {"bags_delivered", run.bags_delivered}},
                     ""};
  int carts = 0;
  const std::string config = WriteReplay(run, dir, s.sumo.step_s, &carts);
  // The replay is cheap: its median of three runs, against the noise of a shared machine.
  std::vector<BareRun> bares;
  for (int i = 0; i < kBareRepeats; ++i)
    bares.push_back(ReplayBare(config, run.t0_sumo_s, run.end_sumo_s, s.sumo.step_s));
  std::sort(bares.begin(), bares.end(),
            [](const BareRun& a, const BareRun& b) { return a.wall_s < b.wall_s; });
  const BareRun bare = bares[bares.size() / 2];
  BenchResult ratio{"ch4.sumo.cosim_over_bare",
                    run.engine_wall_s / bare.wall_s,
                    "x",
                    {{"controller", "static"},
                     {"cosim_wall_s", run.engine_wall_s},
                     {"cosim_sumo_step_wall_s", run.sumo_wall_s},
                     {"controller_ms_mean", run.controller_ms_mean},
                     {"bare_wall_s", bare.wall_s},
                     {"bare_wall_s_min", bares.front().wall_s},
                     {"bare_wall_s_max", bares.back().wall_s},
                     {"bare_repeats", kBareRepeats},
                     {"bare_sumo_step_wall_s", bare.step_wall_s},
                     {"sumo_step_wall_ratio", run.sumo_wall_s / bare.step_wall_s},
                     {"carts_replayed", carts},
                     {"traversals", run.traversals.size()},
                     {"bare_vehicles_at_end", bare.vehicles_at_end},
                     {"simulated_s", run.end_sumo_s - run.t0_sumo_s}},
                    ""};
  return {bridge, ratio};
}

// `bagflow run scenarios/ch2-integrated.yaml` as the CLI does it (SUMO plant, the scenario's controller,
// outputs written, no plots): simulated seconds per wall second, export and spawning included.
BenchResult Ch2RealtimeFactor() {
  const network::Scenario s =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch2-integrated.yaml");
  co_sim::RunRequest request;
  request.plant = "sumo";
  request.out_dir = OutDir("ch2.sumo.realtime_factor");
  request.plots = false;
  const auto start = Clock::now();
  const co_sim::RunResult r = co_sim::RunScenario(s, request, nullptr);
  const double wall_s = SecondsSince(start);
  const double simulated_s = r.kpi.gridlock && r.kpi.gridlock_t_s ? *r.kpi.gridlock_t_s : s.time.duration_s;
  return {"ch2.sumo.realtime_factor",
          simulated_s / wall_s,
          "x",
          {{"controller", r.controller},
           {"simulated_s", simulated_s},
           {"wall_s", wall_s},
           {"controller_ms_mean", r.kpi.controller_ms ? r.kpi.controller_ms->mean : 0.0},
           {"bags_delivered", r.kpi.bags_delivered},
           {"gridlock", r.kpi.gridlock}},
          ""};
}

}  // namespace

void RegisterSumoBenches(BenchList& benches) {
  benches.push_back({"ch4.sumo", [] { return Ch4Figures(); }});
  benches.push_back({"ch2.sumo", [] { return std::vector<BenchResult>{Ch2RealtimeFactor()}; }});
}

}  // namespace bagflow::bench
