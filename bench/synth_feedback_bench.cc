// Bench of Thm 4.2's LP on ch4-robust's augmented link model (4.52): the feedback synthesis the CLI runs
// (loaded states, thesis units, U = 10 carts/min, M = I, Y₂ = 0), timed as the backend's solve.
#include <chrono>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/benches.h"
#include "model/link_model.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "positive/invariance.h"

namespace bagflow::bench {
namespace {

// The loaded part of (4.52) in the thesis' units (as apps/synth_feedback_command.cc builds it).
positive::PositiveSystem Ch4System(const model::LinkModel& m, const network::Scenario& s,
                                   Eigen::VectorXd& omega_max) {
  const int n_aug = m.num_states(), n_q = m.num_queue_states();
  std::vector<Eigen::Triplet<double>> keep, c;
  int n = 0, z = 0;
  for (int i = 0; i < n_aug; ++i) {
    if (i < n_q && m.states()[i].kind == model::LinkStateKind::kEmpty) continue;
    if (i < n_q) c.emplace_back(z++, n, 1.0 / m.state_length_m()[i]);
    keep.emplace_back(n++, i, 1.0);
  }
  positive::SparseMatrix select(n, n_aug);
  select.setFromTriplets(keep.begin(), keep.end());
  Eigen::VectorXd t = Eigen::VectorXd::Constant(n_aug, 60.0);
  t.head(n_q).setOnes();
  const positive::SparseMatrix to = Eigen::MatrixXd(t.asDiagonal()).sparseView();
  const positive::SparseMatrix from = Eigen::MatrixXd(t.cwiseInverse().asDiagonal()).sparseView();
  positive::PositiveSystem sys;
  sys.a = select * to * m.A() * from * positive::SparseMatrix(select.transpose());
  sys.b1 = select * to * m.B1() / 60.0;
  sys.b2 = select * to * m.B2() / 60.0;
  sys.c.resize(z, n);
  sys.c.setFromTriplets(c.begin(), c.end());
  sys.FillZeroFeedthrough();
  omega_max = Eigen::VectorXd::Zero(m.num_disturbances());
  for (const auto& [od, bound] : s.demand.disturbance.bound_bags_per_s) {
    omega_max[m.demand().Find(s.StationIndex(od.first), s.StationIndex(od.second))] = bound * 60.0;
  }
  return sys;
}

BenchResult SynthFeedback() {
  const network::Scenario s =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch4-robust.yaml");
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::LinkModel m = model::LinkModel::Build(s, graph);
  Eigen::VectorXd omega_max;
  const positive::PositiveSystem sys = Ch4System(m, s, omega_max);
  positive::FeedbackOptions o;
  o.control_budget = Eigen::VectorXd::Constant(sys.num_inputs(), 10.0);
  o.min_box = Eigen::VectorXd::Ones(sys.n());
  o.y2_zero = true;
  std::vector<double> solve_ms, build_ms;
  positive::FeedbackResult f;
  for (int run = 0; run < 5; ++run) {
    f = positive::SynthesizeFeedback(sys, omega_max, o);
    solve_ms.push_back(f.lp.solve_ms);
    build_ms.push_back(f.lp.build_ms);
  }
  if (!f.feasible()) return {"ch4.synth_feedback.solve_ms", 0.0, "ms", {}, "LP not optimal: " + f.lp.message};
  return {"ch4.synth_feedback.solve_ms",
          Median(solve_ms),
          "ms",
          {{"rows", f.lp.rows},
           {"columns", f.lp.cols},
           {"nonzeros", f.lp.nonzeros},
           {"build_ms", Median(build_ms)},
           {"states", sys.n()},
           {"inputs", sys.num_inputs()},
           {"gamma", f.gamma},
           {"verified", f.verification.passed()},
           {"runs", 5}},
          ""};
}

}  // namespace

void RegisterSynthFeedbackBenches(BenchList& benches) {
  benches.push_back({"ch4.synth_feedback", [] { return std::vector<BenchResult>{SynthFeedback()}; }});
}

}  // namespace bagflow::bench
