#include "co_sim/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <list>
#include <optional>

#include <unistd.h>

#include <fmt/format.h>

#include "co_sim/cumulative_curves.h"
#include "co_sim/event_queue.h"
#include "core/error.h"
#include "core/log.h"
#include "core/steps.h"

namespace bagflow::co_sim {
namespace {

using network::FaultKind;

// Bags per destination, as the KPIs count them.
struct DestinationBags {
  double arrived = 0.0;  // initial bags plus the demand so far (or the plant's count)
  double on_time = 0.0, early = 0.0, late = 0.0;
};

// Accumulates the KPIs (docs/outputs.md) step by step.
class KpiAccount {
 public:
  KpiAccount(const EngineParts& parts)
      : p_(parts), bags_(parts.graph->destinations().size()), step_arrived_(bags_.size(), 0.0) {
    const Eigen::VectorXd initial = model::InitialBags(*parts.scenario, *parts.demand);
    for (int i = 0; i < parts.demand->size(); ++i)
      bags_[parts.demand->pairs()[i].destination].arrived += initial[i];
    for (const DestinationBags& b : bags_) curves_.emplace_back(parts.scenario->time.dt_s, b.arrived);
  }

  void Demand(const Eigen::VectorXd& q, double dt) {
    for (int i = 0; i < q.size(); ++i) {
      bags_[p_.demand->pairs()[i].destination].arrived += q[i] * dt;
      step_arrived_[p_.demand->pairs()[i].destination] += q[i] * dt;
    }
  }

  // A bag is on time when it reaches its station's stack within [open, close) (docs/outputs.md): steps
  // [k_open, k_close). After the warm-up only deliveries at steps k ≥ ⌈W / Δt⌉ count (docs/outputs.md,
  // "KPIs after the warm-up"), like window edges.
  void Step(int k, const model::PlantStep& s, const model::PlantSnapshot& snap) {
    const auto& dests = p_.graph->destinations();
    const int warmup_step = core::CeilSteps(p_.scenario->kpi.warmup_s, p_.scenario->time.dt_s, 0).steps;
    for (int z = 0; z < s.delivered_bags.size(); ++z) {
      if (dests[z].cart_class != network::CartClass::kLoaded || s.delivered_bags[z] == 0.0) continue;
      DestinationBags& b = bags_[z];
      const double bags = s.delivered_bags[z];
      (k < dests[z].open_step ? b.early : k < dests[z].close_step ? b.on_time : b.late) += bags;
      if (k >= warmup_step)
        (k < dests[z].open_step    ? after_.early
         : k < dests[z].close_step ? after_.on_time
                                   : after_.late) += bags;
    }
    for (std::size_t z = 0; z < curves_.size(); ++z) {
      curves_[z].AddStep(step_arrived_[z], z < static_cast<std::size_t>(s.delivered_bags.size())
                                               ? std::max(0.0, s.delivered_bags[static_cast<int>(z)])
                                               : 0.0);
      step_arrived_[z] = 0.0;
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
      BAGFLOW_ASSERT(r.bags_arrived_by_destination.size() == bags_.size(),
                     "{} destinations reported, {} known", r.bags_arrived_by_destination.size(),
                     bags_.size());
      for (std::size_t z = 0; z < bags_.size(); ++z) bags_[z].arrived = r.bags_arrived_by_destination[z];
    }
    kpi.teleports = r.teleports;
    kpi.collisions = r.collisions;
    kpi.route_changes_refused = r.route_changes_refused;
    kpi.fleet_violations = std::max(kpi.fleet_violations, r.fleet_violations);
    if (r.bag_system_times_s) {
      kpi.system_time_s = ComputeStats(*r.bag_system_times_s);
    } else {
      kpi.system_time_s = ComputeStats(FluidSystemTimes());
    }
    if (kpi.gridlock && !r.gridlock_detail.empty())
      kpi.gridlock_where = fmt::format("{}; {}", kpi.gridlock_where.value_or(""), r.gridlock_detail);
    result->options.sumo_step_s = r.sumo_step_s;
  }

  void Finish(double duration_s, RunResult* result) {
    const auto& dests = p_.graph->destinations();
    const auto& stations = p_.scenario->stations;
    for (int z = 0; z < static_cast<int>(dests.size()); ++z) {
      if (dests[z].cart_class != network::CartClass::kLoaded) continue;
      const DestinationBags& b = bags_[z];
      DestinationKpi d;
      d.id = dests[z].id;
      d.bags_total = b.arrived;
      d.bags_on_time = b.on_time;
      d.bags_early = b.early;
      d.bags_late = b.late;
      d.bags_undelivered = std::max(0.0, b.arrived - b.on_time - b.early - b.late);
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
    FinishByTime(duration_s);
  }

  Kpi kpi;

 private:
  // The flow plants' bags have no identity: their system times are the FIFO quantiles of each loaded
  // destination's cumulative curves (co_sim/cumulative_curves.h), ten per bag delivered.
  std::vector<double> FluidSystemTimes() const {
    std::vector<double> times;
    const auto& dests = p_.graph->destinations();
    for (std::size_t z = 0; z < curves_.size(); ++z) {
      if (dests[z].cart_class != network::CartClass::kLoaded || curves_[z].delivered() <= 0.0) continue;
      const int samples = static_cast<int>(std::clamp(std::ceil(10.0 * curves_[z].delivered()), 1.0, 1e5));
      const std::vector<double> t = curves_[z].SystemTimesS(samples);
      times.insert(times.end(), t.begin(), t.end());
    }
    return times;
  }

  // The after-warm-up KPIs and the throughput per period [iP, (i+1)P): the deliveries of steps
  // [⌈iP / Δt⌉, ⌈(i+1)P / Δt⌉), the last period ending with the run.
  void FinishByTime(double duration_s) {
    const double dt = p_.scenario->time.dt_s;
    WarmupKpi& w = kpi.by_time;
    w.warmup_s = p_.scenario->kpi.warmup_s;
    w.period_s = p_.scenario->kpi.period_s;
    DestinationKpi& a = w.after;
    a.id = "after_warmup";
    a.window_open_s = a.window_close_s = std::numeric_limits<double>::quiet_NaN();  // no window of its own
    a.bags_on_time = after_.on_time;
    a.bags_early = after_.early;
    a.bags_late = after_.late;
    a.bags_undelivered = kpi.bags_undelivered;
    a.bags_total = a.bags_on_time + a.bags_early + a.bags_late + a.bags_undelivered;
    a.on_time_share = a.bags_total > 0.0 ? std::min(1.0, a.bags_on_time / a.bags_total) : 0.0;
    for (int i = 0; i * w.period_s < duration_s; ++i) {
      PeriodThroughput period;
      period.start_s = i * w.period_s;
      period.end_s = std::min((i + 1) * w.period_s, duration_s);
      const int first = core::CeilSteps(period.start_s, dt, 0).steps;
      const int end = core::CeilSteps((i + 1) * w.period_s, dt, 0).steps;
      for (std::size_t z = 0; z < curves_.size(); ++z) {
        if (p_.graph->destinations()[z].cart_class == network::CartClass::kLoaded)
          period.bags_delivered += curves_[z].DeliveredBy(end) - curves_[z].DeliveredBy(first);
      }
      period.bags_per_h = period.bags_delivered / ((period.end_s - period.start_s) / 3600.0);
      w.throughput_by_period.push_back(period);
    }
    kpi.by_time_written = p_.scenario->kpi.given;
  }

  const EngineParts& p_;
  std::vector<DestinationBags> bags_;     // per NetworkGraph destination
  std::vector<CumulativeCurves> curves_;  // per NetworkGraph destination: arrivals and deliveries
  std::vector<double> step_arrived_;      // this step's arrivals, per destination
  DestinationBags after_;                 // all destinations, deliveries after the warm-up
};

int StepOf(double t_s, double dt_s) { return core::CeilSteps(t_s, dt_s, 0).steps; }

class Engine {
 public:
  Engine(const EngineParts& parts, const EngineOptions& options)
      : p_(parts),
        o_(options),
        dt_(parts.scenario->time.dt_s),
        kpis_(parts),
        supervisor_(*parts.controller, *parts.fallback) {
    num_steps_ = StepOf(parts.scenario->time.duration_s, dt_);
    surge_.assign(parts.scenario->stations.size() + 1, 1.0);
  }

  RunResult Run(RunResult* partial) {
    Schedule();
    columns_ = p_.plant->RecordColumns();
    result_.timeseries.columns = {"step", "t_s"};
    result_.timeseries.columns.insert(result_.timeseries.columns.end(), columns_.begin(), columns_.end());
    for (int z : LoadedDestinations()) result_.timeseries.columns.push_back("inflow[" + Dest(z).id + "]");
    result_.timeseries.columns.insert(result_.timeseries.columns.end(), {"blocked", "cost"});
    try {
      kpis_.Observe(p_.plant->Snapshot());
      while (!queue_.empty() && !stopped_) Handle(queue_.Pop());
      Finish();
    } catch (...) {
      if (partial != nullptr) KeepPartial(partial);
      throw;
    }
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

  // Plans; the supervisor falls back (docs/engine.md) when the controller fails or exceeds a
  // controller-budget fault.
  void Control(int k) {
    const model::Observation observed = p_.plant->Observe();
    const ControlStep& step = supervisor_.Step(observed, MakeForecast(k), budget_s_);
    const model::SolveInfo& info = step.plan.info;
    if (p_.predictions != nullptr) Predict(k, observed, step.plan);
    if (!step.failure.empty()) {
      core::Log(core::LogLevel::kWarning, "step {}: controller {} failed ({}); falling back", k,
                p_.controller->name(), step.failure);
    }
    if (info.fallback) ++fallbacks_;
    controller_ms_.push_back(step.solve_ms);
    const std::string status = step.failure.empty() ? model::StatusText(info) : "fallback: " + step.failure;
    result_.controller_log.push_back(
        {k, k * dt_, step.solve_ms, status, info.objective, info.iterations, info.fallback});
    plan_offset_ = 0;
  }

  // What the plan applied from step k predicts for the next step (k = 1) and the horizon's last (k = N),
  // kept until the plant has realised that step (docs/diagnostics.md).
  void Predict(int k, const model::Observation& observed, const model::ControlPlan& plan) {
    std::vector<int> aheads = {1};
    if (o_.horizon_steps > 1) aheads.push_back(o_.horizon_steps);
    for (int ahead : aheads)
      pending_.push_back({k, ahead, p_.predictions->Predict(observed, plan, ahead - 1)});
  }

  // The records of the predictions for step k, after the plant's step `s`; `after` observed after it.
  void Realise(int k, const model::Observation& after, const model::PlantStep& s) {
    std::optional<Eigen::VectorXd> realised;
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->step + it->ahead - 1 != k) {
        ++it;
        continue;
      }
      if (!realised) realised = p_.predictions->Realised(after, s);
      for (int i = 0; i < realised->size(); ++i)
        result_.predictions.push_back({it->step, it->ahead, i, it->values[i], (*realised)[i]});
      it = pending_.erase(it);
    }
  }

  Eigen::VectorXd Demand(int k) const {
    Eigen::VectorXd q = model::NominalDemandAtStep(*p_.scenario, *p_.demand, k);
    q += o_.disturbance.At(k, p_.demand->size());
    for (int i = 0; i < q.size(); ++i) q[i] *= surge_.back() * surge_[p_.demand->pairs()[i].origin_station];
    return q;
  }

  void PlantStepAt(int k) {
    const model::ControlPlan& plan = supervisor_.in_force();
    const int index = std::min(plan_offset_, static_cast<int>(plan.inputs.size()) - 1);
    BAGFLOW_ASSERT(index >= 0, "no plan at step {}", k);
    ++plan_offset_;
    const Eigen::VectorXd q = Demand(k);
    const model::PlantSnapshot before = p_.plant->Snapshot();
    const model::PlantStep s = p_.plant->Step(plan.inputs[index], q);
    kpis_.Demand(q, p_.scenario->time.dt_s);
    const model::PlantSnapshot after = p_.plant->Snapshot();
    kpis_.Step(k, s, after);
    double stage = std::numeric_limits<double>::quiet_NaN();
    if (p_.cost != nullptr || p_.predictions != nullptr) {
      const model::Observation observed = p_.plant->Observe();
      if (p_.cost != nullptr) {
        stage = p_.cost->Cost(k, observed, s.realised_inputs);
        cost_ += stage;
      }
      if (p_.predictions != nullptr) Realise(k, observed, s);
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
    if (!stopped_ && o_.interrupted && o_.interrupted()) {
      core::Log(core::LogLevel::kWarning, "interrupted at t = {} s", (k + 1) * dt_);
      Stop(k, RunStatus::kInterrupted);
    }
  }

  // Ends the run after step k's row.
  void Stop(int k, RunStatus status) {
    result_.status = status;
    stopped_ = true;
    last_step_ = k + 1;
  }

  // docs/engine.md, "Gridlock": carts on tracks that do not move for gridlock_s stop the run when the network
  // is blocked — some bag still waits to be delivered. A standstill with every bag delivered is an idle
  // network (e.g. empties queued in front of a full loading station): it is said once and the run goes on.
  // On a flow plant an LP's plan may leave a few 1e-8 of a cart behind for good (cheaper than moving them,
  // e.g. at an unloading station after its window): below kDustCarts neither counts as carts to move nor as
  // movement, and below kDustBags a bag does not count as waiting.
  void Gridlock(int k, const model::PlantStep& s, const model::PlantSnapshot& after) {
    if (p_.scenario->plant.gridlock_s <= 0.0) return;  // 0: the stop is off (a jam held on purpose)
    constexpr double kDustCarts = 1e-6, kDustBags = 1e-6;
    const bool still = s.moved_carts < kDustCarts && after.carts_to_move > kDustCarts;
    const double waiting_bags = p_.plant->bags_arrived() - p_.plant->bags_delivered();
    const bool idle = waiting_bags <= kDustBags * std::max(1.0, p_.plant->bags_arrived());
    still_steps_ = still && !idle ? still_steps_ + 1 : 0;
    idle_steps_ = still && idle ? idle_steps_ + 1 : 0;
    if (idle_steps_ * dt_ >= p_.scenario->plant.gridlock_s && !idle_said_) {
      idle_said_ = true;
      core::Log(
          core::LogLevel::kWarning,
          "idle, not gridlock, at t = {} s: every bag is delivered; {} carts stand (most on track '{}')",
          core::FormatNumber((k + 1) * dt_), core::FormatNumber(after.carts_to_move), after.max_track);
    }
    if (still_steps_ * dt_ < p_.scenario->plant.gridlock_s) return;
    Kpi& kpi = kpis_.kpi;
    kpi.gridlock = true;
    kpi.gridlock_t_s = (k + 1) * dt_;
    kpi.gridlock_where =
        fmt::format("track '{}' ({} carts), nothing moved for {} s; blocked: {} bags wait", after.max_track,
                    core::FormatNumber(after.max_track_carts), core::FormatNumber(still_steps_ * dt_),
                    core::FormatNumber(waiting_bags));
    core::Log(core::LogLevel::kWarning, "gridlock at t = {} s: {}", *kpi.gridlock_t_s, *kpi.gridlock_where);
    Stop(k, RunStatus::kGridlock);
    Record(k);
  }

  void Finish() {
    finishing_ = true;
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
    if (p_.predictions != nullptr) result_.prediction_series = p_.predictions->series();
  }

  // The run so far, after a failure: the rows recorded and the KPIs as far as they can be had.
  void KeepPartial(RunResult* partial) {
    if (!stopped_) {
      stopped_ = true;
      last_step_ = static_cast<int>(result_.timeseries.rows.size());
    }
    try {
      if (!finishing_) Finish();  // a failure inside Finish leaves the result as far as it got
    } catch (const std::exception& e) {
      core::Log(core::LogLevel::kWarning, "the failed run's KPIs are incomplete: {}", e.what());
    }
    result_.status = RunStatus::kFailed;
    *partial = std::move(result_);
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
  PlanSupervisor supervisor_;  ///< holds the plan in force
  int plan_offset_ = 0;        ///< steps since the plan in force was made
  double cost_ = 0.0;
  int fallbacks_ = 0;
  std::vector<double> pending_row_;
  struct Pending {
    int step = 0;   ///< the plan's step
    int ahead = 1;  ///< k
    Eigen::VectorXd values;
  };
  std::list<Pending> pending_;  ///< predictions not yet realised
  int still_steps_ = 0;         ///< steps the network has stood still while blocked
  int idle_steps_ = 0;          ///< steps it has stood still with nothing to deliver
  bool idle_said_ = false;
  bool stopped_ = false;
  bool finishing_ = false;
  int last_step_ = 0;
};

}  // namespace

std::string EngineOptions::Validate() const {
  if (seed < 0) return fmt::format("seed {} must be >= 0", seed);
  if (horizon_steps < 1) return fmt::format("horizon_steps {} must be >= 1", horizon_steps);
  for (std::size_t k = 0; k < disturbance.per_step.size(); ++k) {
    if (!disturbance.per_step[k].allFinite())
      return fmt::format("disturbance '{}': step {} is not finite", disturbance.name, k);
  }
  return "";
}

RunResult RunEngine(const EngineParts& parts, const EngineOptions& options, RunResult* partial) {
  if (const std::string error = options.Validate(); !error.empty())
    throw core::InputError("engine options", error);
  BAGFLOW_ASSERT(parts.scenario && parts.graph && parts.demand && parts.plant && parts.controller &&
                 parts.fallback);
  return Engine(parts, options).Run(partial);
}

PlanSupervisor::PlanSupervisor(model::Controller& controller, model::Controller& baseline)
    : controller_(controller), baseline_(baseline) {}

const ControlStep& PlanSupervisor::Step(const model::Observation& observation,
                                        const model::Forecast& forecast, double budget_s) {
  ControlStep step;
  const auto start = std::chrono::steady_clock::now();
  try {
    step.plan = controller_.Plan(observation, forecast);
  } catch (const core::RuntimeError& e) {
    step.failure = e.what();  // a failure outside the model: fall back
  } catch (const std::exception& e) {
    throw core::InternalError(fmt::format("internal error in controller '{}' at step {}: {}",
                                          controller_.name(), observation.step, e.what()));
  }
  step.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const model::SolveInfo& info = step.plan.info;
  if (step.failure.empty() && !model::Succeeded(info.status)) step.failure = model::StatusText(info);
  if (step.failure.empty() && step.solve_ms > budget_s * 1000.0)
    step.failure = fmt::format("time budget {} s exceeded", budget_s);
  if (step.failure.empty() && step.plan.inputs.empty()) step.failure = "empty plan";
  if (step.failure.empty()) {
    BAGFLOW_ASSERT(step.plan.first_step == observation.step,
                   "controller '{}' planned from step {} at step {}", controller_.name(),
                   step.plan.first_step, observation.step);
  } else {
    model::SolveInfo failed = info;
    step.plan = Fallback(observation, forecast);
    step.plan.info.status = failed.status;
    step.plan.info.reason = step.failure;
    step.plan.info.iterations = failed.iterations;
  }
  step.plan.info.solve_ms = step.solve_ms;
  last_ = std::move(step);
  return last_;
}

// The plan in force shifted, when it was made at an earlier step (shift ≥ 1) and still covers this step and
// the next (shift + 1 < its length); else the baseline's. Either way a fallback, with no objective.
model::ControlPlan PlanSupervisor::Fallback(const model::Observation& observation,
                                            const model::Forecast& forecast) {
  model::ControlPlan plan;
  model::FallbackKind kind = model::FallbackKind::kShifted;
  const model::ControlPlan& in_force = last_.plan;
  const int shift = observation.step - in_force.first_step;
  if (!in_force.inputs.empty() && shift >= 1 && shift + 1 < static_cast<int>(in_force.inputs.size())) {
    plan.first_step = observation.step;
    plan.inputs.assign(in_force.inputs.begin() + shift, in_force.inputs.end());
  } else {
    kind = model::FallbackKind::kBaseline;
    plan = baseline_.Plan(observation, forecast);
  }
  controller_.OnFallback(observation, kind, &plan);
  plan.info.fallback = true;
  plan.info.objective = std::numeric_limits<double>::quiet_NaN();
  return plan;
}

}  // namespace bagflow::co_sim
