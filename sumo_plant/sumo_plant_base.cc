// What both SUMO plants share (sumo_plant/sumo_plant_base.h, SumoPlantBase): start, bags, handling servers,
// the per-SUMO-step bookkeeping, the faults' flags, the SUMO KPIs and bags.csv.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/log.h"
#include "sumo_plant/sumo_plant_base.h"

namespace bagflow::sumo_plant {
namespace {

using sumo_bridge::CartPlace;

constexpr double kEps = 1e-9;

sumo_bridge::ExportResult ExportFor(const network::Scenario& scenario, const network::NetworkGraph& graph,
                                    const SumoPlantOptions& options) {
  sumo_bridge::ExportOptions o;
  o.output_dir = options.work_dir;
  o.station_exit_priority = options.station_exit_priority;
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
  return sumo_bridge::SumoSession::Start(o);
}

sumo_bridge::GridlockOptions DetectorOptions(const network::Scenario& s) {
  sumo_bridge::GridlockOptions o;
  o.timeout_s = s.plant.gridlock_s;
  return o;
}

}  // namespace

SumoPlantBase::SumoPlantBase(const network::Scenario& scenario, const network::NetworkGraph& graph,
                             const model::DemandIndex& demand, double dt_s, const SumoPlantOptions& options)
    : scenario_(scenario),
      graph_(graph),
      demand_(demand),
      dt_s_(dt_s),
      exported_(ExportFor(scenario, graph, options)),
      session_(StartSession(exported_, options)),
      detector_(DetectorOptions(scenario)),
      release_(scenario, demand, dt_s, static_cast<std::uint64_t>(options.seed)) {
  sumo_reroute_ = options.sumo_reroute;
  sumo_bridge::FleetOptions fleet_options;
  fleet_options.cache_routes = !options.sumo_reroute;  // the rerouting device changes SUMO's edge weights
  fleet_options.verify_cached_state = options.verify_fleet_state;
  fleet_ = std::make_unique<sumo_bridge::SumoFleet>(session_, scenario_, exported_, fleet_options);
  if (!fleet_->StepUntilSpawned(options.spawn_limit_s)) {
    throw core::RuntimeError(
        fmt::format("SUMO plant: the fleet of {} carts did not spawn within {} s of SUMO time",
                    fleet_->size(), options.spawn_limit_s));
  }
  t0_s_ = session_.time_s();
  spawn_wall_s_ = session_.step_wall_s();
  substeps_ = std::max(1, static_cast<int>(std::lround(dt_s / session_.step_length_s())));
  const int num_links = static_cast<int>(graph_.links().size());
  const int num_stations = static_cast<int>(scenario_.stations.size());
  for (int st = 0; st < num_stations; ++st) {
    server_free_in_.emplace_back(std::max(1, scenario_.stations[st].servers), 0.0);
    server_free_out_.emplace_back(std::max(1, scenario_.stations[st].servers), 0.0);
  }
  edge_length_.assign(num_links, 0.0);
  for (const sumo_bridge::ExportedEdge& e : exported_.edges) {
    if (const int l = graph_.LinkIndex(e.id); l >= 0) edge_length_[l] = e.length_m;
  }
  closed_.assign(num_links, false);
  capacity_factor_.assign(num_links, 1.0);
  outage_.assign(num_stations, false);
  track_entries_.assign(scenario_.tracks.size(), 0);
  waiting_.assign(demand_.size(), {});
  // Bags waiting at t = 0: the whole bags of the initial amounts (the fraction counts towards the demand).
  AddBags(release_.Initial(model::InitialBags(scenario_, demand_)));
}

SumoPlantBase::~SumoPlantBase() {
  fleet_.reset();
  session_.Close();
}

double SumoPlantBase::Now() const { return std::round((session_.time_s() - t0_s_) * 1e6) / 1e6; }

void SumoPlantBase::AddBags(const std::vector<ReleasedBag>& released) {
  for (const ReleasedBag& r : released) {
    BagRecord bag;
    bag.id = static_cast<int>(bags_.size());
    bag.label = r.label;
    bag.demand_pair = r.pair;
    bag.arrival_s = r.arrival_s;
    waiting_[r.pair].push_back(bag.id);
    bags_.push_back(bag);
  }
}

model::PlantStep SumoPlantBase::Step(const Eigen::VectorXd& inputs,
                                     const Eigen::VectorXd& demand_bags_per_s) {
  const auto started = std::chrono::steady_clock::now();
  BAGFLOW_ASSERT(inputs.size() == u_.size(), "{} inputs for a plant of {}", inputs.size(), u_.size());
  model::PlantStep step;
  step.delivered_bags = Eigen::VectorXd::Zero(static_cast<int>(graph_.destinations().size()));
  step.realised_inputs = Eigen::VectorXd::Zero(inputs.size());
  u_ = inputs;
  AddBags(release_.Step(step_, demand_bags_per_s));
  Decide(inputs, &step);
  std::vector<bool> moved(fleet_->size(), false);
  for (int s = 0; s < substeps_; ++s) SubStep(&step, &moved);
  step.moved_carts = static_cast<double>(std::count(moved.begin(), moved.end(), true));
  ++step_;
  step_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return step;
}

int SumoPlantBase::RoundRobin(const std::vector<int>& open, std::vector<double>* credit) const {
  double total = 0.0;
  for (int i : open) total += std::max(0.0, u_[i]);
  if (open.empty() || total <= kEps) return -1;
  int pick = open.front();
  for (int i : open) (*credit)[i] += std::max(0.0, u_[i]) / total;
  for (int i : open) {
    if ((*credit)[i] > (*credit)[pick] + kEps) pick = i;
  }
  (*credit)[pick] -= 1.0;
  return pick;
}

int SumoPlantBase::TakeBag(int pair, int cart) {
  if (pair < 0 || waiting_[pair].empty()) return -1;
  const int bag = waiting_[pair].front();
  waiting_[pair].erase(waiting_[pair].begin());
  bags_[bag].cart = fleet_->cart(cart).id;
  return bag;
}

double SumoPlantBase::ReserveServer(int station, bool out) {
  std::vector<double>& free = out ? server_free_out_[station] : server_free_in_[station];
  auto server = std::min_element(free.begin(), free.end());
  const network::Station& st = scenario_.stations[station];
  const double start = std::max(Now(), *server);
  *server = start + (out ? st.out_time_s : st.in_time_s);
  return *server;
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
// somewhere to go (on a track or between tracks; SPEC §8).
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
  bags_[bag].delivery_s = Now();
  step->delivered_bags[destination] += 1.0;
  delivered_ += 1.0;
}

int SumoPlantBase::BagsWaiting() const {
  int n = 0;
  for (const auto& w : waiting_) n += static_cast<int>(w.size());
  return n;
}

std::vector<int> SumoPlantBase::BagsArrivedByDestination() const {
  std::vector<int> n(graph_.destinations().size(), 0);
  for (const BagRecord& b : bags_) ++n[demand_.pairs()[b.demand_pair].destination];
  return n;
}

void SumoPlantBase::SetTrackCapacityFactor(int track, double factor) {
  // SUMO's lane keeps its length: the node plant realises the drop by admission (SumoNodePlant::RoomOn).
  capacity_factor_[graph_.LinkIndex(scenario_.tracks[track].id)] = factor;
}

void SumoPlantBase::SetTrackClosed(int track, bool closed) {
  closed_[graph_.LinkIndex(scenario_.tracks[track].id)] = closed;
}

void SumoPlantBase::SetStationOutage(int station, bool out) { outage_[station] = out; }

model::PlantReport SumoPlantBase::Report() const {
  model::PlantReport r;
  r.teleports = fleet_->teleports();
  r.collisions = fleet_->collisions();
  r.route_changes_refused = fleet_->refused_route_changes() + command_refusals_;
  r.fleet_violations = fleet_->fleet_violations();
  r.bag_system_times_s.emplace();
  for (const BagRecord& b : bags_) {
    if (b.delivery_s) r.bag_system_times_s->push_back(*b.delivery_s - b.arrival_s);
  }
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
  WriteBagsCsv(*this, dir + "/bags.csv");
  sumo_bridge::WriteTraversalsCsv(traversals(), dir + "/traversals.csv");
}

std::string BagsCsv(const SumoPlantBase& plant) {
  const network::Scenario& s = plant.scenario();
  const model::DemandIndex& demand = plant.demand();
  auto opt = [](const std::optional<double>& v) { return v ? core::CsvNumber(*v) : std::string(); };
  std::string out =
      "bag,origin,destination,arrival_s,cart,load_s,ebs_in_s,ebs_out_s,delivery_s,system_time_s\n";
  for (const BagRecord& b : plant.bags()) {
    const model::DemandPair& p = demand.pairs()[b.demand_pair];
    const std::optional<double> system =
        b.delivery_s ? std::optional<double>(*b.delivery_s - b.arrival_s) : std::nullopt;
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{}\n", b.label.empty() ? std::to_string(b.id) : core::CsvField(b.label),
        core::CsvField(s.stations[p.origin_station].id), core::CsvField(s.stations[p.destination_station].id),
        core::CsvNumber(b.arrival_s), core::CsvField(b.cart), opt(b.load_s), opt(b.ebs_in_s),
        opt(b.ebs_out_s), opt(b.delivery_s), opt(system));
  }
  return out;
}

void WriteBagsCsv(const SumoPlantBase& plant, const std::string& path) {
  std::ofstream file(path, std::ios::binary);
  file << BagsCsv(plant);
  if (!file) throw core::RuntimeError(fmt::format("cannot write '{}'", path));
}

}  // namespace bagflow::sumo_plant
