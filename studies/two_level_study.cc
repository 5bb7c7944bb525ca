#include "studies/two_level_study.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "co_sim/engine.h"
#include "co_sim/run.h"
#include "core/error.h"
#include "core/files.h"
#include "core/gnuplot.h"
#include "model/demand.h"
#include "model/disturbance.h"
#include "model/vertical_model.h"
#include "model/vertical_plant.h"
#include "mpc/two_level.h"
#include "mpc/vertical_lp_mpc.h"
#include "network/network_graph.h"

namespace bagflow::studies {
namespace {

// The queue columns ("queue[v, d]") of a vertical run's time series, in model queue order.
std::vector<int> QueueColumns(const co_sim::TimeSeries& ts) {
  std::vector<int> cols;
  for (int c = 0; c < static_cast<int>(ts.columns.size()); ++c)
    if (ts.columns[c].rfind("queue[", 0) == 0) cols.push_back(c);
  return cols;
}

struct Deviation {
  double l2_origin = 0.0, linf_origin = 0.0, l2_all = 0.0;
  std::vector<double> origin;  ///< the origin queues' summed trajectory, per step
};

Deviation Measure(const co_sim::RunResult& run, const co_sim::RunResult& nominal,
                  const std::vector<int>& origin_queues) {
  const std::vector<int> cols = QueueColumns(run.timeseries);
  BAGFLOW_ASSERT(cols == QueueColumns(nominal.timeseries));
  Deviation d;
  const std::size_t steps = std::min(run.timeseries.rows.size(), nominal.timeseries.rows.size());
  for (std::size_t k = 0; k < steps; ++k) {
    const auto& r = run.timeseries.rows[k];
    const auto& n = nominal.timeseries.rows[k];
    double origin = 0.0;
    for (int q = 0; q < static_cast<int>(cols.size()); ++q) {
      const double e = r[cols[q]] - n[cols[q]];
      d.l2_all += e * e;
      if (std::find(origin_queues.begin(), origin_queues.end(), q) != origin_queues.end()) {
        d.l2_origin += e * e;
        d.linf_origin = std::max(d.linf_origin, std::abs(e));
        origin += r[cols[q]];
      }
    }
    d.origin.push_back(origin);
  }
  d.l2_origin = std::sqrt(d.l2_origin);
  d.l2_all = std::sqrt(d.l2_all);
  return d;
}

co_sim::RunResult Run(const network::Scenario& s, const std::string& controller,
                      const std::string& disturbance, const TwoLevelStudyRequest& args) {
  co_sim::RunRequest r;
  r.plant = "flow";
  r.controller = controller;
  r.disturbance = disturbance;
  r.out_dir = (std::filesystem::path(args.out_dir) / fmt::format("{}-{}", controller, disturbance)).string();
  r.plots = args.plots;
  std::string dir;
  return co_sim::RunScenario(s, r, &dir);
}

struct SlowRow {
  std::string controller;
  double l2_origin = 0.0, linf_origin = 0.0, l2_all = 0.0;
  std::vector<double> origin;  ///< the origin queues' summed trajectory, per step
};

struct SlowStudy {
  int every = 1;
  std::vector<SlowRow> rows;           ///< vlp, two-level, two-level without perturbation
  std::vector<double> nominal_origin;  ///< the nominal trajectory of the MPC run every `every` steps
};

// origin_queue.png: Fig. 3.7's panel for the MPC every step and, when run, for the MPC every m steps.
void PlotOrigin(const TwoLevelStudyRequest& args, const Deviation& nominal, const Deviation& vlp,
                const Deviation& two, const SlowStudy* slow) {
  const std::filesystem::path dir(args.out_dir);
  auto at = [](const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : NAN; };
  {
    std::string d = "# step nominal vlp two-level [nominal_m vlp_m two-level_m]\n";
    for (std::size_t k = 0; k < nominal.origin.size(); ++k) {
      d += fmt::format("{} {} {} {}", k, nominal.origin[k], at(vlp.origin, k), at(two.origin, k));
      if (slow) {
        d += fmt::format(" {} {} {}", at(slow->nominal_origin, k), at(slow->rows[0].origin, k),
                         at(slow->rows[1].origin, k));
      }
      d += "\n";
    }
    core::WriteFileAtomically((dir / "origin_queue.dat").string(), d);
  }
  {
    std::ostringstream g;
    g << fmt::format("set terminal pngcairo size 900,{} noenhanced\nset output 'origin_queue.png'\n",
                     slow ? 900 : 500)
      << (slow ? "set multiplot layout 2,1\n" : "") << "set xlabel 'step k'\nset ylabel 'carts'\nset grid\n"
      << "set title 'Origin queue (thesis Fig. 3.7), MPC every step'\n"
      << "plot 'origin_queue.dat' u 1:2 w l lw 2 t 'nominal (vlp, no perturbation)', "
      << "'' u 1:3 w l t 'vlp, perturbed', '' u 1:4 w l dt 2 lw 2 t 'two-level, perturbed'\n";
    if (slow) {
      g << fmt::format("set title 'Origin queue, MPC every {} steps (thesis 3.5), feedback every step'\n",
                       slow->every)
        << "plot 'origin_queue.dat' u 1:5 w l lw 2 t 'nominal (MPC, no perturbation)', "
        << "'' u 1:6 w l t 'vlp, perturbed', '' u 1:7 w l dt 2 lw 2 t 'two-level, perturbed'\n"
        << "unset multiplot\n";
    }
    core::WriteFileAtomically((dir / "origin_queue.gp").string(), g.str());
  }
  const std::string log = (dir / "origin_queue.log").string();
  if (!core::RunGnuplot({"gnuplot", (dir / "origin_queue.gp").string(), dir.string(), log}).ok())
    throw core::RuntimeError("gnuplot failed; see " + log);
}

// The queues per step of a closed loop on the flow model, run here rather than by the engine: the engine
// calls every controller at the scenario's one period, while the §3.5 variant needs the MPC every m steps
// and the feedback every step. `every`: how often `controller` is called (its plan is followed in between);
// a failed solve falls back as in the engine (co_sim::PlanSupervisor, the vertical view's zero flows).
std::vector<Eigen::VectorXd> SimulateQueues(const network::Scenario& s, const model::VerticalModel& m,
                                            model::Controller& controller, int every, int horizon,
                                            const model::DisturbanceSequence* disturbance, int steps) {
  model::VerticalPlant plant(m);
  plant.Reset();
  std::vector<Eigen::VectorXd> queues{plant.Queues()};
  mpc::VerticalHoldController hold(m);
  co_sim::PlanSupervisor supervisor(controller, hold);
  const int np = m.demand().size();
  for (int k = 0; k < steps; ++k) {
    if (k % every == 0) supervisor.Step(plant.Observe(), model::NominalForecast(s, m.demand(), k, horizon));
    const model::ControlPlan& plan = supervisor.in_force();
    const int j = k - plan.first_step;
    const Eigen::VectorXd u = j >= 0 && j < static_cast<int>(plan.inputs.size())
                                  ? plan.inputs[j]
                                  : Eigen::VectorXd::Zero(m.num_inputs());
    Eigen::VectorXd demand = model::NominalDemandAtStep(s, m.demand(), k);
    if (disturbance != nullptr) demand += disturbance->At(k, np);
    plant.Advance(demand, u);
    queues.push_back(plant.Queues());
  }
  return queues;
}

SlowRow MeasureQueues(const std::string& name, const std::vector<Eigen::VectorXd>& run,
                      const std::vector<Eigen::VectorXd>& nominal, const std::vector<int>& origins) {
  SlowRow r;
  r.controller = name;
  for (std::size_t k = 0; k < run.size(); ++k) {
    const Eigen::VectorXd e = run[k] - nominal[k];
    r.origin.push_back(0.0);
    for (int o : origins) r.origin.back() += run[k][o];
    r.l2_all += e.squaredNorm();
    for (int o : origins) {
      r.l2_origin += e[o] * e[o];
      r.linf_origin = std::max(r.linf_origin, std::abs(e[o]));
    }
  }
  r.l2_origin = std::sqrt(r.l2_origin);
  r.l2_all = std::sqrt(r.l2_all);
  return r;
}

// §3.5's variant: the MPC updated every m steps. vlp alone follows its plan for m steps; two-level re-solves
// its MPC every m steps too, but its feedback acts every step.
SlowStudy SlowMpcStudy(const network::Scenario& s, const model::VerticalModel& m,
                       const mpc::TwoLevelOptions& t, const model::DisturbanceSequence& dist,
                       const std::vector<int>& origins, int every, int steps) {
  const int h = t.mpc.horizon_steps;
  mpc::VerticalLpMpc nominal_mpc(m, t.mpc), vlp_mpc(m, t.mpc);
  const auto nominal = SimulateQueues(s, m, nominal_mpc, every, h, nullptr, steps);
  const auto vlp = SimulateQueues(s, m, vlp_mpc, every, h, &dist, steps);
  mpc::TwoLevelOptions slow = t;
  slow.mpc_every_steps = every;
  mpc::TwoLevelController two(m, slow), two_nominal(m, slow);
  const auto tl = SimulateQueues(s, m, two, 1, h, &dist, steps);
  const auto tln = SimulateQueues(s, m, two_nominal, 1, h, nullptr, steps);
  SlowStudy study;
  study.every = every;
  study.rows = {MeasureQueues("vlp", vlp, nominal, origins), MeasureQueues("two-level", tl, nominal, origins),
                MeasureQueues("two-level nominal", tln, nominal, origins)};
  for (const Eigen::VectorXd& x : nominal) {
    study.nominal_origin.push_back(0.0);
    for (int o : origins) study.nominal_origin.back() += x[o];
  }
  return study;
}

// The decentralised gain per queue (carts/s per cart of deviation), null when the synthesis failed.
nlohmann::json KDiagonal(const mpc::L2SynthesisResult& syn) {
  if (!syn.feasible()) return nullptr;
  std::vector<double> k(syn.k.rows());
  for (int i = 0; i < syn.k.rows(); ++i) k[i] = syn.k(i, i);
  return k;
}

double Number(const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); }

// The tables of `two-level-study`, from its study.json.
std::string StudyTable(const nlohmann::json& j, const TwoLevelStudyRequest& args) {
  std::string t;
  t += fmt::format("two-level study {} (perturbation 'perturbed': ||d~||_2^2 = {:.4g}, flow plant)\n",
                   j["scenario"].get<std::string>(), j["disturbance_energy"].get<double>());
  t += fmt::format("{:<18} {:>16} {:>16} {:>18} {:>15} {:>13} {:>10}\n", "controller", "L2 dev origin",
                   "Linf dev origin", "L2 dev all queues", "gamma achieved", "on-time share", "cost");
  for (const auto& r : j["runs"]) {
    t += fmt::format("{:<18} {:>16.4f} {:>16.4f} {:>18.4f} {:>15.4f} {:>13.4f} {:>10.1f}\n",
                     r["controller"].get<std::string>(), Number(r["l2_origin_deviation"]),
                     Number(r["linf_origin_deviation"]), Number(r["l2_all_queues_deviation"]),
                     Number(r["gamma_achieved"]), Number(r["on_time_share"]), Number(r["closed_loop_cost"]));
  }
  const nlohmann::json& syn = j["synthesis"];
  if (syn["feasible"].get<bool>()) {
    t += fmt::format(
        "gamma promised by the synthesis (soft (3.33), c_gamma = {}): {:.4f}; lambda = {:.4f}, "
        "lambda_max(gamma Q) = {:.4f}\n",
        Number(syn["c_gamma"]), Number(syn["gamma_promised"]), Number(syn["lambda"]),
        Number(syn["lambda_max_gamma_q"]));
  } else {
    t += fmt::format("synthesis infeasible: feedback off\n");
  }
  t += fmt::format("two-level without perturbation: max |deviation| of the origin queue = {:.3g}\n",
                   Number(j["two_level_nominal_max_deviation"]));
  if (j.contains("mpc_every_steps")) {
    t += fmt::format(
        "\nMPC updated every {} steps (thesis 3.5; closed loop on the flow model, deviation from the "
        "nominal trajectory of that MPC):\n",
        j["mpc_every_steps"]["m"].get<int>());
    t += fmt::format("{:<18} {:>16} {:>16} {:>18} {:>15}\n", "controller", "L2 dev origin", "Linf dev origin",
                     "L2 dev all queues", "gamma achieved");
    for (const auto& r : j["mpc_every_steps"]["runs"]) {
      t += fmt::format("{:<18} {:>16.4f} {:>16.4f} {:>18.4f} {:>15.4f}\n", r["controller"].get<std::string>(),
                       Number(r["l2_origin_deviation"]), Number(r["linf_origin_deviation"]),
                       Number(r["l2_all_queues_deviation"]), Number(r["gamma_achieved"]));
    }
  }
  t += fmt::format("outputs: {}/study.json{}\n", args.out_dir,
                   args.plots ? ", origin_queue.png, one run dir per run" : "");
  return t;
}

}  // namespace

std::string TwoLevelStudyRequest::Validate() const {
  if (mpc_every_steps < 1) return fmt::format("--mpc-every {} must be >= 1", mpc_every_steps);
  return "";
}

TwoLevelStudyResult RunTwoLevelStudy(const network::Scenario& s, const TwoLevelStudyRequest& request) {
  if (const std::string error = request.Validate(); !error.empty())
    throw core::InputError("bagflow two-level-study", error);
  if (s.view != network::View::kVertical) {
    throw core::InputError(s.source_path, fmt::format("two-level-study needs the vertical view, not '{}'",
                                                      network::ToString(s.view)));
  }
  TwoLevelStudyRequest args = request;
  if (args.out_dir.empty()) args.out_dir = fmt::format("runs/{}-two-level-study", s.name);
  std::filesystem::create_directories(args.out_dir);
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::VerticalModel m = model::VerticalModel::Build(s, graph);
  const int steps = static_cast<int>(std::lround(s.time.duration_s / s.time.dt_s));
  const model::DisturbanceSequence dist = model::MakeDisturbance(s, m.demand(), "perturbed", steps);
  double energy = 0.0;
  for (const Eigen::VectorXd& w : dist.per_step) energy += w.squaredNorm();
  std::vector<int> origins;
  for (int p = 0; p < m.demand().size(); ++p) origins.push_back(m.DemandQueue(p));

  // The synthesis exactly as the `two-level` controller runs it (co_sim/assemble_vertical.cc).
  mpc::TwoLevelOptions t;
  t.mpc = mpc::VerticalLpMpcOptions::FromSpec(s.controller);
  t.synthesis.c_gamma = t.mpc.weights.c_gamma;
  const mpc::TwoLevelController probe(m, t);
  const mpc::L2SynthesisResult& syn = probe.synthesis();

  const co_sim::RunResult nominal = Run(s, "vlp", "nominal", args);
  const co_sim::RunResult vlp = Run(s, "vlp", "perturbed", args);
  const co_sim::RunResult two = Run(s, "two-level", "perturbed", args);
  const co_sim::RunResult two_nominal = Run(s, "two-level", "nominal", args);
  const Deviation dn = Measure(nominal, nominal, origins), dv = Measure(vlp, nominal, origins),
                  dt = Measure(two, nominal, origins), dtn = Measure(two_nominal, nominal, origins);
  const double d_norm = std::sqrt(energy);
  nlohmann::json j = {
      {"scenario", s.name},
      {"disturbance", "perturbed"},
      {"disturbance_energy", energy},
      {"synthesis",
       {{"form", "soft (3.33)"},
        {"c_gamma", t.synthesis.c_gamma},
        {"feasible", syn.feasible()},
        {"gamma_promised", syn.feasible() ? nlohmann::json(syn.gamma) : nlohmann::json()},
        {"lambda", syn.feasible() ? nlohmann::json(syn.lambda) : nlohmann::json()},
        {"lambda_max_gamma_q", syn.feasible() ? nlohmann::json(syn.lambda_max_gamma_q) : nlohmann::json()},
        {"k_diagonal", KDiagonal(syn)}}},
      {"two_level_nominal_max_deviation", dtn.linf_origin}};
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [name, run, d] : {std::tuple{"vlp", &vlp, &dv}, std::tuple{"two-level", &two, &dt}}) {
    rows.push_back(
        {{"controller", name},
         {"l2_origin_deviation", d->l2_origin},
         {"linf_origin_deviation", d->linf_origin},
         {"l2_all_queues_deviation", d->l2_all},
         {"gamma_achieved", d->l2_all / d_norm},
         {"gamma_achieved_origin", d->l2_origin / d_norm},
         {"on_time_share", run->kpi.on_time_share},
         {"closed_loop_cost",
          run->kpi.closed_loop_cost ? nlohmann::json(*run->kpi.closed_loop_cost) : nlohmann::json()}});
  }
  j["runs"] = rows;
  std::optional<SlowStudy> slow;
  if (args.mpc_every_steps > 1) {
    slow = SlowMpcStudy(s, m, t, dist, origins, args.mpc_every_steps, steps);
    nlohmann::json sj = nlohmann::json::array();
    for (const SlowRow& r : slow->rows) {
      sj.push_back({{"controller", r.controller},
                    {"l2_origin_deviation", r.l2_origin},
                    {"linf_origin_deviation", r.linf_origin},
                    {"l2_all_queues_deviation", r.l2_all},
                    {"gamma_achieved", r.l2_all / d_norm}});
    }
    j["mpc_every_steps"] = {{"m", args.mpc_every_steps}, {"runs", sj}};
  }
  TwoLevelStudyResult result;
  result.out_dir = args.out_dir;
  result.json = j.dump(2);
  result.table = StudyTable(j, args);
  core::WriteFileAtomically((std::filesystem::path(args.out_dir) / "study.json").string(),
                            result.json + "\n");
  if (args.plots) PlotOrigin(args, dn, dv, dt, slow ? &*slow : nullptr);
  return result;
}

}  // namespace bagflow::studies
