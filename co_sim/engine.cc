#include "co_sim/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <unistd.h>

#include <fmt/format.h>

#include "co_sim/event_queue.h"
#include "core/error.h"
#include "core/log.h"
#include "core/steps.h"

namespace bagflow::co_sim {
namespace {

using network::FaultKind;

// Accumulates the KPIs of SPEC §9 step by step.
class KpiAccount {
 public:
  KpiAccount(const EngineParts& parts) : p_(parts) {
    const int num_dest = static_cast<int>(parts.graph->destinations().size());
    on_time_.assign(num_dest, 0.0);
    early_.assign(num_dest, 0.0);
    late_.assign(num_dest, 0.0);
    arrived_.assign(num_dest, 0.0);
    const Eigen::VectorXd initial = model::InitialBags(*parts.scenario, *parts.demand);
    for (int i = 0; i < parts.demand->size(); ++i)
      arrived_[parts.demand->pairs()[i].destination] += initial[i];
  }

  void Demand(const Eigen::VectorXd& q, double dt) {
    for (int i = 0; i < q.size(); ++i) arrived_[p_.demand->pairs()[i].destination] += q[i] * dt;
  }

  // A bag is on time when it reaches its station's stack within [open, close) (SPEC §9): steps [k_open,
  // k_close).
  void Step(int k, const model::PlantStep& s, const model::PlantSnapshot& snap) {
    const auto& dests = p_.graph->destinations();
    for (int z = 0; z < s.delivered_bags.size(); ++z) {
      if (dests[z].cart_class != network::CartClass::kLoaded || s.delivered_bags[z] == 0.0) continue;
      (k < dests[z].open_step    ? early_
       : k < dests[z].close_step ? on_time_
                                 : late_)[z] += s.delivered_bags[z];
    }
    kpi.blocked_flow += s.blocked_carts;
    kpi.cart_km_loaded += s.cart_m_loaded / 1000.0;
    kpi.cart_km_empty += s.cart_m_empty / 1000.0;
    Observe(snap);
  }

  void Observe(const model::PlantSnapshot& snap) {
    kpi.peak_ebs = std::max(kpi.peak_ebs, snap.ebs_carts);
    kpi.peak_link_queue = std::max(kpi.peak_link_queue, snap.max_track_carts);
    kpi.capacity_violations += snap.tracks_over_capacity;
    if (std::abs(snap.carts_total - p_.scenario->carts.fleet) > 1e-6 &&
        p_.scenario->view != network::View::kVertical) {
      ++kpi.fleet_violations;
    }
  }

  // The plant's own figures (model::PlantReport): its bag counts replace the demand's where it has them.
  void ApplyReport(const model::PlantReport& r, RunResult* result) {
    if (!r.bags_arrived_by_destination.empty()) {
      BAGFLOW_ASSERT(r.bags_arrived_by_destination.size() == arrived_.size(),
                     "{} destinations reported, {} known", r.bags_arrived_by_destination.size(),
                     arrived_.size());
      arrived_ = r.bags_arrived_by_destination;
    }
    kpi.teleports = r.teleports;
    kpi.collisions = r.collisions;
    kpi.route_changes_refused = r.route_changes_refused;
    kpi.fleet_violations = std::max(kpi.fleet_violations, r.fleet_violations);
    if (r.bag_system_times_s) kpi.system_time_s = ComputeStats(*r.bag_system_times_s);
    if (kpi.gridlock && !r.gridlock_detail.empty())
      kpi.gridlock_where = fmt::format("{}; {}", kpi.gridlock_where.value_or(""), r.gridlock_detail);
    result->options.sumo_step_s = r.sumo_step_s;
  }

  void Finish(double duration_s, RunResult* result) {
    const auto& dests = p_.graph->destinations();
    const auto& stations = p_.scenario->stations;
    for (int z = 0; z < static_cast<int>(dests.size()); ++z) {
      if (dests[z].cart_class != network::CartClass::kLoaded) continue;
      DestinationKpi d;
      d.id = dests[z].id;
      d.bags_total = arrived_[z];
      d.bags_on_time = on_time_[z];
      d.bags_early = early_[z];
      d.bags_late = late_[z];
      d.bags_undelivered = std::max(0.0, arrived_[z] - on_time_[z] - early_[z] - late_[z]);
      d.on_time_share = d.bags_total > 0.0 ? std::min(1.0, d.bags_on_time / d.bags_total) : 0.0;
      if (stations[dests[z].station].window) {
        d.window_open_s = stations[dests[z].station].window->open_s;
        d.window_close_s = stations[dests[z].station].window->close_s;
      }
      kpi.bags_total += d.bags_total;
      kpi.bags_on_time += d.bags_on_time;
      kpi.bags_early += d.bags_early;
      kpi.bags_late += d.bags_late;
      kpi.bags_undelivered += d.bags_undelivered;
      result->per_destination.push_back(d);
    }
    kpi.bags_delivered = kpi.bags_on_time + kpi.bags_early + kpi.bags_late;
    kpi.on_time_share = kpi.bags_total > 0.0 ? std::min(1.0, kpi.bags_on_time / kpi.bags_total) : 0.0;
    kpi.loss_share = kpi.bags_total > 0.0
                         ? std::clamp((kpi.bags_late + kpi.bags_undelivered) / kpi.bags_total, 0.0, 1.0)
                         : 0.0;
    kpi.throughput_bags_per_h = duration_s > 0.0 ? kpi.bags_delivered / (duration_s / 3600.0) : 0.0;
  }

  Kpi kpi;

 private:
  const EngineParts& p_;
  std::vector<double> on_time_, early_, late_, arrived_;
};

int StepOf(double t_s, double dt_s) { return core::CeilSteps(t_s, dt_s, 0).steps; }

class Engine {
 public:
  Engine(const EngineParts& parts, const EngineOptions& options)
      : p_(parts), o_(options), dt_(parts.scenario->time.dt_s), kpis_(parts) {
    num_steps_ = StepOf(parts.scenario->time.duration_s, dt_);
    surge_.assign(parts.scenario->stations.size() + 1, 1.0);
  }

  RunResult Run() {
    Schedule();
    columns_ = p_.plant->RecordColumns();
    result_.timeseries.columns = {"step", "t_s"};
    result_.timeseries.columns.insert(result_.timeseries.columns.end(), columns_.begin(), columns_.end());
    for (int z : LoadedDestinations()) result_.timeseries.columns.push_back("inflow[" + Dest(z).id + "]");
    result_.timeseries.columns.insert(result_.timeseries.columns.end(), {"blocked", "cost"});
    kpis_.Observe(p_.plant->Snapshot());
    while (!queue_.empty() && !stopped_) Handle(queue_.Pop());
    Finish();
    return std::move(result_);
  }

 private:
  const network::Destination& Dest(int z) const { return p_.graph->destinations()[z]; }
  std::vector<int> LoadedDestinations() const {
    std::vector<int> z;
    for (int i = 0; i < static_cast<int>(p_.graph->destinations().size()); ++i) {
      if (Dest(i).cart_class == network::CartClass::kLoaded) z.push_back(i);
    }
    return z;
  }

  void Schedule() {
    const auto& faults = p_.scenario->faults;
    for (int f = 0; f < static_cast<int>(faults.size()); ++f) {
      queue_.Push(StepOf(faults[f].start_s, dt_), EventKind::kFaultStart, f);
      queue_.Push(StepOf(faults[f].end_s, dt_), EventKind::kFaultEnd, f);
    }
    for (int z : LoadedDestinations()) {
      queue_.Push(Dest(z).open_step, EventKind::kWindowOpen, z);
      queue_.Push(Dest(z).close_step, EventKind::kWindowClose, z);
    }
    const int every = p_.scenario->controller.control_every_steps;
    for (int k = 0; k < num_steps_; ++k) {
      if (k % every == 0) queue_.Push(k, EventKind::kControl);
      queue_.Push(k, EventKind::kPlantStep);
      queue_.Push(k, EventKind::kRecord);
    }
  }

  void Handle(const Event& e) {
    switch (e.kind) {
      case EventKind::kFaultStart:
        ApplyFault(e.index, true);
        break;
      case EventKind::kFaultEnd:
        ApplyFault(e.index, false);
        break;
      case EventKind::kWindowOpen:
      case EventKind::kWindowClose:
        core::Log(core::LogLevel::kDebug, "step {}: window of {} {}", e.step, Dest(e.index).id,
                  e.kind == EventKind::kWindowOpen ? "opens" : "closes");
        break;
      case EventKind::kControl:
        Control(e.step);
        break;
      case EventKind::kPlantStep:
        PlantStepAt(e.step);
        break;
      case EventKind::kRecord:
        Record(e.step);
        break;
    }
  }

  void ApplyFault(int f, bool on) {
    const network::FaultSpec& fault = p_.scenario->faults[f];
    const int track = p_.scenario->TrackIndex(fault.target);
    const int station = p_.scenario->StationIndex(fault.target);
    switch (fault.kind) {
      case FaultKind::kTrackClosure:
        p_.plant->SetTrackClosed(track, on);
        break;
      case FaultKind::kCapacityDrop:
        p_.plant->SetTrackCapacityFactor(track, on ? fault.factor : 1.0);
        break;
      case FaultKind::kStationOutage:
        p_.plant->SetStationOutage(station, on);
        break;
      case FaultKind::kDemandSurge:
        surge_[station >= 0 ? station : surge_.size() - 1] = on ? fault.factor : 1.0;
        break;
      case FaultKind::kControllerBudget:
        budget_s_ = on ? fault.factor : std::numeric_limits<double>::infinity();
        break;
    }
  }

  model::Forecast MakeForecast(int k) const {
    return model::NominalForecast(*p_.scenario, *p_.demand, k, o_.horizon_steps);
  }

  // Plans, falling back (SPEC §5) to the previous plan shifted, then to SOA, when the controller fails or
  // exceeds a controller-budget fault.
  void Control(int k) {
    const model::Observation obs = p_.plant->Observe();
    const model::Forecast forecast = MakeForecast(k);
    model::ControlPlan plan;
    std::string failure;
    const auto start = std::chrono::steady_clock::now();
    try {
      plan = p_.controller->Plan(obs, forecast);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (failure.empty() && ms > budget_s_ * 1000.0)
      failure = fmt::format("time budget {} s exceeded", budget_s_);
    if (failure.empty() && plan.inputs.empty()) failure = "empty plan";
    bool fallback = plan.info.fallback;
    if (!failure.empty()) {
      core::Log(core::LogLevel::kWarning, "step {}: controller {} failed ({}); falling back", k,
                p_.controller->name(), failure);
      fallback = true;
      plan = Fallback(obs, forecast, k);
      plan.info.status = "fallback: " + failure;
    }
    if (fallback) ++fallbacks_;
    plan.info.solve_ms = ms;
    controller_ms_.push_back(ms);
    result_.controller_log.push_back(
        {k, k * dt_, ms, plan.info.status, plan.info.objective, plan.info.iterations, fallback});
    plan_ = std::move(plan);
    plan_offset_ = 0;
  }

  model::ControlPlan Fallback(const model::Observation& obs, const model::Forecast& forecast, int k) {
    const int shift = k - plan_.first_step;
    if (!plan_.inputs.empty() && shift >= 0 && shift + 1 < static_cast<int>(plan_.inputs.size())) {
      model::ControlPlan shifted;
      shifted.first_step = k;
      shifted.inputs.assign(plan_.inputs.begin() + shift, plan_.inputs.end());
      shifted.info.objective = std::numeric_limits<double>::quiet_NaN();
      return shifted;
    }
    BAGFLOW_ASSERT(p_.fallback != nullptr, "no fallback controller");
    return p_.fallback->Plan(obs, forecast);
  }

  Eigen::VectorXd Demand(int k) const {
    Eigen::VectorXd q = model::NominalDemandAtStep(*p_.scenario, *p_.demand, k);
    q += o_.disturbance.At(k, p_.demand->size());
    for (int i = 0; i < q.size(); ++i) q[i] *= surge_.back() * surge_[p_.demand->pairs()[i].origin_station];
    return q;
  }

  void PlantStepAt(int k) {
    const int index = std::min(plan_offset_, static_cast<int>(plan_.inputs.size()) - 1);
    BAGFLOW_ASSERT(index >= 0, "no plan at step {}", k);
    ++plan_offset_;
    const Eigen::VectorXd q = Demand(k);
    const model::PlantSnapshot before = p_.plant->Snapshot();
    const model::PlantStep s = p_.plant->Step(plan_.inputs[index], q);
    kpis_.Demand(q, p_.scenario->time.dt_s);
    const model::PlantSnapshot after = p_.plant->Snapshot();
    kpis_.Step(k, s, after);
    double stage = std::numeric_limits<double>::quiet_NaN();
    if (p_.cost != nullptr) {
      stage = p_.cost->Cost(k, p_.plant->Observe(), s.realised_inputs);
      cost_ += stage;
    }
    // The row of step k: the state at its start and the flows during it.
    pending_row_ = {double(k), k * dt_};
    pending_row_.insert(pending_row_.end(), before.values.begin(), before.values.end());
    for (int z : LoadedDestinations()) pending_row_.push_back(s.delivered_bags[z] / dt_);
    pending_row_.push_back(s.blocked_carts);
    pending_row_.push_back(stage);
    Gridlock(k, s, after);
    if (o_.progress && k % 50 == 0) std::fprintf(stderr, "\rstep %d / %d", k, num_steps_);
  }

  void Record(int k) {
    BAGFLOW_ASSERT(!pending_row_.empty() && pending_row_[0] == k, "no plant step recorded for step {}", k);
    result_.timeseries.rows.push_back(std::move(pending_row_));
    pending_row_.clear();
  }

  // SPEC §8: carts on tracks that do not move for gridlock_s stop the run. On a flow plant an LP's plan may
  // leave a few 1e-8 of a cart behind for good (cheaper than moving them, e.g. at an unloading station after
  // its window): below kDustCarts neither counts as carts to move nor as movement.
  void Gridlock(int k, const model::PlantStep& s, const model::PlantSnapshot& after) {
    constexpr double kDustCarts = 1e-6;
    const bool stuck = s.moved_carts < kDustCarts && after.carts_to_move > kDustCarts;
    still_steps_ = stuck ? still_steps_ + 1 : 0;
    if (still_steps_ * dt_ < p_.scenario->plant.gridlock_s) return;
    Kpi& kpi = kpis_.kpi;
    kpi.gridlock = true;
    kpi.gridlock_t_s = (k + 1) * dt_;
    kpi.gridlock_where =
        fmt::format("track '{}' ({} carts), nothing moved for {} s", after.max_track,
                    core::FormatNumber(after.max_track_carts), core::FormatNumber(still_steps_ * dt_));
    core::Log(core::LogLevel::kWarning, "gridlock at t = {} s: {}", *kpi.gridlock_t_s, *kpi.gridlock_where);
    Record(k);
    stopped_ = true;
    last_step_ = k + 1;
  }

  void Finish() {
    if (o_.progress) std::fprintf(stderr, "\r\n");
    const int end = stopped_ ? last_step_ : num_steps_;
    kpis_.kpi.fallbacks = fallbacks_;
    kpis_.kpi.controller_ms = ComputeStats(controller_ms_);
    if (p_.cost != nullptr) kpis_.kpi.closed_loop_cost = cost_;
    kpis_.ApplyReport(p_.plant->Report(), &result_);
    kpis_.Finish(end * dt_, &result_);
    result_.kpi = kpis_.kpi;
    // The final state, with no flows.
    const model::PlantSnapshot snap = p_.plant->Snapshot();
    std::vector<double> row = {double(end), end * dt_};
    row.insert(row.end(), snap.values.begin(), snap.values.end());
    row.resize(result_.timeseries.columns.size(),
               std::numeric_limits<double>::quiet_NaN());  // no flows after the end
    result_.timeseries.rows.push_back(std::move(row));
    result_.seed = o_.seed;
  }

  const EngineParts& p_;
  const EngineOptions& o_;
  const double dt_;
  int num_steps_ = 0;
  EventQueue queue_;
  RunResult result_;
  KpiAccount kpis_;
  std::vector<std::string> columns_;
  std::vector<double> controller_ms_;
  std::vector<double> surge_;  ///< per loading station, and the last for all pairs
  double budget_s_ = std::numeric_limits<double>::infinity();
  model::ControlPlan plan_;
  int plan_offset_ = 0;
  double cost_ = 0.0;
  int fallbacks_ = 0;
  std::vector<double> pending_row_;
  int still_steps_ = 0;
  bool stopped_ = false;
  int last_step_ = 0;
};

}  // namespace

RunResult RunEngine(const EngineParts& parts, const EngineOptions& options) {
  BAGFLOW_ASSERT(parts.scenario && parts.graph && parts.demand && parts.plant && parts.controller);
  return Engine(parts, options).Run();
}

}  // namespace bagflow::co_sim
