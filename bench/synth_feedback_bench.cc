// Bench of Thm 4.2's LP on ch4-robust's augmented link model (4.52): the feedback synthesis the CLI runs
// (loaded states, thesis units, U = 10 carts/min, M = I, Y₂ = 0), timed as the backend's solve.
#include <chrono>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/benches.h"
#include "model/link_model.h"
#include "mpc/link_positive_system.h"
#include "network/network_graph.h"
#include "network/scenario_loader.h"
#include "positive/invariance.h"

namespace bagflow::bench {
namespace {

BenchResult SynthFeedback() {
  const network::Scenario s =
      network::LoadScenario(std::string(BAGFLOW_SOURCE_DIR) + "/scenarios/ch4-robust.yaml");
  const network::NetworkGraph graph = network::NetworkGraph::Build(s);
  const model::LinkModel m = model::LinkModel::Build(s, graph);
  const mpc::LinkPositiveSystem glue = mpc::BuildLinkPositiveSystem(m, /*loaded_only=*/true);
  const positive::PositiveSystem& sys = glue.system;
  const Eigen::VectorXd& omega_max = glue.omega_max_per_min;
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
