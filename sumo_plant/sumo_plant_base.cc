// What both SUMO plants share (sumo_plant/sumo_plant_base.h, SumoPlantBase): start, bags, handling servers,
// the per-SUMO-step bookkeeping, the faults' flags, the SUMO KPIs and the plant's files.

#include "sumo_plant/sumo_plant_base.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/files.h"
#include "core/log.h"
#include "sumo_bridge/replay.h"
#include "sumo_bridge/sumo_outputs.h"
#include "sumo_bridge/version.h"
#include "sumo_plant/tolerance.h"

namespace bagflow::sumo_plant {
namespace {

using sumo_bridge::CartPlace;

const SumoPlantOptions& Validated(const SumoPlantOptions& options) {
  if (const std::string problem = options.Validate(); !problem.empty()) {
    throw core::InputError("SUMO plant options", problem);
  }
  return options;
}

sumo_bridge::ExportResult ExportFor(const network::Scenario& scenario, const network::NetworkGraph& graph,
                                    const SumoPlantOptions& options) {
  sumo_bridge::ExportOptions o;
  o.output_dir = options.work_dir;
  o.station_exit_priority = options.station_exit_priority;
  o.detectors = std::find(options.sumo_outputs.begin(), options.sumo_outputs.end(), "detectors") !=
                options.sumo_outputs.end();
  o.detector_period_s = options.detector_period_s;
  std::filesystem::create_directories(options.work_dir);
  return sumo_bridge::ExportSumo(scenario, graph, o);
}

sumo_bridge::SumoSession StartSession(const sumo_bridge::ExportResult& exported,
                                      const SumoPlantOptions& options) {
  sumo_bridge::SumoSessionOptions o;
  o.config_path = exported.config_path;
  o.seed = options.seed;
  if (options.sumo_reroute) {  // SUMO's own travel-time rerouting, every cart, every period
    o.extra_args = {"--device.rerouting.probability", "1", "--device.rerouting.period",
                    fmt::format("{}", options.reroute_period_s)};
  }
  for (const std::string& arg : sumo_bridge::SumoOutputArgs(options.sumo_outputs, options.work_dir))
    o.extra_args.push_back(arg);
  return sumo_bridge::SumoSession::Start(o);
}

sumo_bridge::GridlockOptions DetectorOptions(const network::Scenario& s) {
  sumo_bridge::GridlockOptions o;
  // gridlock_s 0: never (the engine stops nothing either); the detector still says where carts halt.
  o.timeout_s = s.plant.gridlock_s > 0 ? s.plant.gridlock_s : std::numeric_limits<double>::infinity();
  return o;
}

}  // namespace

std::string SumoPlantOptions::Validate() const {
  if (work_dir.empty()) return "work_dir must be given";
  if (!(spawn_limit_s > 0)) return fmt::format("spawn_limit_s {} must be > 0", spawn_limit_s);
  if (!(reroute_period_s > 0)) return fmt::format("reroute_period_s {} must be > 0", reroute_period_s);
  for (const std::string& o : sumo_outputs) {
    if (!sumo_bridge::IsSumoOutput(o))
      return fmt::format("sumo_outputs: '{}' is not a SUMO output (tripinfo, fcd, summary, stops, detectors)",
                         o);
  }
  if (!(detector_period_s > 0)) return fmt::format("detector_period_s {} must be > 0", detector_period_s);
  return "";
}

SumoPlantBase::SumoPlantBase(const network::Scenario& scenario, const network::NetworkGraph& graph,
                             const model::DemandIndex& demand, double dt_s, int num_inputs,
                             const SumoPlantOptions& options)
    : options_(Validated(options)),
      scenario_(scenario),
      graph_(graph),
      demand_(demand),
      dt_s_(dt_s),
      exported_(ExportFor(scenario, graph, options_)),
      session_(StartSession(exported_, options_)),
      detector_(DetectorOptions(scenario)),
      ledger_(demand.size()),
      release_(scenario, demand, dt_s, static_cast<std::uint64_t>(options_.seed)),
      servers_(scenario),
      u_(Eigen::VectorXd::Zero(num_inputs)) {
  sumo_bridge::FleetOptions fleet_options;
  fleet_options.cache_routes = !options_.sumo_reroute;  // the rerouting device changes SUMO's edge weights
  fleet_options.verify_cached_state = options_.verify_fleet_state;
  fleet_ = std::make_unique<sumo_bridge::SumoFleet>(session_, scenario_, exported_, fleet_options);
  if (!fleet_->StepUntilSpawned(options_.spawn_limit_s)) {
    throw core::RuntimeError(
        fmt::format("SUMO plant: the fleet of {} carts did not spawn within {} s of SUMO time",
                    fleet_->size(), options_.spawn_limit_s));
  }
  t0_s_ = session_.time_s();
  spawn_wall_s_ = session_.step_wall_s();
  substeps_ = std::max(1, static_cast<int>(std::lround(dt_s / session_.step_length_s())));
  const int num_links = static_cast<int>(graph_.links().size());
  edge_length_.assign(num_links, 0.0);
  for (const sumo_bridge::ExportedEdge& e : exported_.edges) edge_length_[e.link] = e.length_m;
  link_faults_.assign(num_links, {});
  station_out_.assign(scenario_.stations.size(), false);
  track_entries_.assign(scenario_.tracks.size(), 0);
  // Bags waiting at t = 0: the whole bags of the initial amounts (the fraction counts towards the demand).
  ledger_.Add(release_.Initial(model::InitialBags(scenario_, demand_)));
}

SumoPlantBase::~SumoPlantBase() {
  fleet_.reset();
  session_.Close();
}

double SumoPlantBase::Now() const { return std::round((session_.time_s() - t0_s_) * 1e6) / 1e6; }

model::PlantStep SumoPlantBase::Step(const Eigen::VectorXd& inputs,
                                     const Eigen::VectorXd& demand_bags_per_s) {
  const auto started = std::chrono::steady_clock::now();
  BAGFLOW_ASSERT(inputs.size() == u_.size(), "{} inputs for a plant of {}", inputs.size(), u_.size());
  model::PlantStep step;
  step.delivered_bags = Eigen::VectorXd::Zero(static_cast<int>(graph_.destinations().size()));
  step.realised_inputs = Eigen::VectorXd::Zero(inputs.size());
  u_ = inputs;
  ledger_.Add(release_.Step(step_, demand_bags_per_s));
  Decide(inputs, &step);
  std::vector<bool> moved(fleet_->size(), false);
  for (int s = 0; s < substeps_; ++s) SubStep(&step, &moved);
  step.moved_carts = static_cast<double>(std::count(moved.begin(), moved.end(), true));
  ++step_;
  step_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return step;
}

int SumoPlantBase::RoundRobin(const std::vector<int>& open, std::vector<InputRealisation>* inputs) const {
  double total = 0.0;
  for (int i : open) total += std::max(0.0, u_[i]);
  if (open.empty() || total <= kEps) return -1;
  int pick = open.front();
  for (int i : open) (*inputs)[i].share_credit += std::max(0.0, u_[i]) / total;
  for (int i : open) {
    if ((*inputs)[i].share_credit > (*inputs)[pick].share_credit + kEps) pick = i;
  }
  (*inputs)[pick].share_credit -= 1.0;
  return pick;
}

bool SumoPlantBase::Connected(int from, int to) const {
  const sumo_bridge::ExportedConnection con{graph_.links()[from].id, graph_.links()[to].id};
  return std::binary_search(exported_.connections.begin(), exported_.connections.end(), con);
}

int SumoPlantBase::TakeBag(int pair, int cart) { return ledger_.Take(pair, fleet_->cart(cart).id); }

void SumoPlantBase::CountRefusal(const sumo_bridge::CommandResult& result) {
  if (result.status == sumo_bridge::CommandStatus::kRefused) ++command_refusals_;
}

sumo_bridge::StepEvents SumoPlantBase::StepFleet(std::vector<bool>* moved) {
  sumo_bridge::StepEvents events = fleet_->Step();
  traversals_.Update(events, *fleet_);
  gridlock_ = detector_.Update(*fleet_);
  for (int c = 0; c < fleet_->size(); ++c) {
    const sumo_bridge::CartState& cs = fleet_->cart(c);
    const bool on_network = cs.place == CartPlace::kOnTrack || cs.place == CartPlace::kBetween;
    if (on_network && cs.speed_mps >= 0.1) (*moved)[c] = true;
  }
  for (const int lost : events.lost_carts)
    core::Log(core::LogLevel::kWarning, "SUMO plant: cart '{}' lost at t = {} s", fleet_->cart(lost).id,
              Now());
  return events;
}

// The snapshot's fleet figures: every cart (our places; SUMO's count when they agree) and the carts with
// somewhere to go (on a track or between tracks; docs/engine.md, "Gridlock").
void SumoPlantBase::FleetTotals(model::PlantSnapshot* snap) const {
  const sumo_bridge::FleetCounts counts = fleet_->Counts();
  const int places = counts.pending + counts.parked + counts.on_track + counts.between;
  snap->carts_total = places != counts.fleet ? places : counts.known_to_sumo + counts.sumo_pending;
  snap->carts_to_move = counts.on_track + counts.between;
}

void SumoPlantBase::CountEntry(const sumo_bridge::TrackEvent& e, bool loaded, model::PlantStep* step) {
  const int track = graph_.links()[e.track].track;
  if (track < 0 || e.parking) return;
  ++track_entries_[track];
  (loaded ? step->cart_m_loaded : step->cart_m_empty) += scenario_.tracks[track].length_m;
}

void SumoPlantBase::Deliver(int bag, int destination, model::PlantStep* step) {
  ledger_.MarkDelivered(bag, Now());
  step->delivered_bags[destination] += 1.0;
}

std::vector<int> SumoPlantBase::BagsArrivedByDestination() const {
  return ledger_.ArrivedByDestination(demand_, static_cast<int>(graph_.destinations().size()));
}

bool SumoPlantBase::AnyCapacityDrop() const {
  return std::any_of(link_faults_.begin(), link_faults_.end(),
                     [](const LinkFault& f) { return f.capacity_factor < 1.0; });
}

void SumoPlantBase::SetTrackCapacityFactor(int track, double factor) {
  // SUMO's lane keeps its length: the plants realise the drop by admission (SumoNodePlant::RoomOn,
  // SumoLinkPlant::RoomOn).
  link_faults_[graph_.LinkIndex(scenario_.tracks[track].id)].capacity_factor = factor;
}

void SumoPlantBase::SetTrackClosed(int track, bool closed) {
  link_faults_[graph_.LinkIndex(scenario_.tracks[track].id)].closed = closed;
}

void SumoPlantBase::SetStationOutage(int station, bool out) { station_out_[station] = out; }

model::PlantReport SumoPlantBase::Report() const {
  model::PlantReport r;
  r.teleports = fleet_->teleports();
  r.collisions = fleet_->collisions();
  r.route_changes_refused = fleet_->refused_route_changes() + command_refusals_;
  r.fleet_violations = fleet_->fleet_violations();
  r.bag_system_times_s = ledger_.SystemTimesS();
  r.sumo_step_s = sumo_step_s();
  // Bags are integers on SUMO: totals are the bags released, undelivered the rest.
  const std::vector<int> arrived = BagsArrivedByDestination();
  r.bags_arrived_by_destination.assign(arrived.begin(), arrived.end());
  if (!gridlock_.track.empty()) {
    r.gridlock_detail = fmt::format("SUMO: most halting on track '{}' ({} carts)", gridlock_.track,
                                    gridlock_.halting_on_track);
  }
  return r;
}

void SumoPlantBase::WriteOutputs(const std::string& dir) const {
  WriteBagsCsv(ledger_.records(), scenario_, demand_, dir + "/bags.csv");
  sumo_bridge::WriteTraversalsCsv(traversals(), dir + "/traversals.csv");
  core::WriteFileAtomically(dir + "/fleet.csv", sumo_bridge::FleetCsv(fleet().initial_stays()));
}

std::string SumoVersion() { return sumo_bridge::SumoVersion(); }

}  // namespace bagflow::sumo_plant
