#include "mpc/link_positive_system.h"

namespace bagflow::mpc {
namespace {

positive::SparseMatrix Diagonal(const Eigen::VectorXd& d) {
  return Eigen::MatrixXd(d.asDiagonal()).sparseView();
}

}  // namespace

// ξ' = T ξ with T = diag(1 on queues, 60 on delay states (carts/s → carts/min)); u' = 60 u, ω' = 60 ω:
// A' = T A T⁻¹, B₁' = T B₁ / 60, B₂' = T B₂ / 60, z' = diag(1/l) C T⁻¹ (densities, carts/m).
LinkPositiveSystem BuildLinkPositiveSystem(const model::LinkModel& m, bool loaded_only) {
  const network::Scenario& s = m.scenario();
  const int n_aug = m.num_states(), n_q = m.num_queue_states();
  LinkPositiveSystem g;
  for (int i = 0; i < n_aug; ++i) {
    const bool empty_queue = i < n_q && m.states()[i].kind == model::LinkStateKind::kEmpty;
    if (!(loaded_only && empty_queue)) g.kept_states.push_back(i);
  }
  const int n = static_cast<int>(g.kept_states.size());
  Eigen::VectorXd t = Eigen::VectorXd::Constant(n_aug, kSecondsPerMinute);
  t.head(n_q).setOnes();
  std::vector<Eigen::Triplet<double>> select_entries, c_entries;
  int outputs = 0;
  for (int r = 0; r < n; ++r) {
    const int i = g.kept_states[r];
    select_entries.emplace_back(r, i, 1.0);
    if (i < n_q)
      c_entries.emplace_back(outputs++, r, 1.0 / m.state_length_m()[i]);  // densities of kept queues
  }
  positive::SparseMatrix select(n, n_aug);
  select.setFromTriplets(select_entries.begin(), select_entries.end());
  const positive::SparseMatrix select_t = select.transpose();
  g.system.a = select * Diagonal(t) * m.A() * Diagonal(t.cwiseInverse()) * select_t;
  g.system.b1 = select * Diagonal(t) * m.B1() / kSecondsPerMinute;
  g.system.b2 = select * Diagonal(t) * m.B2() / kSecondsPerMinute;
  g.system.c.resize(outputs, n);
  g.system.c.setFromTriplets(c_entries.begin(), c_entries.end());
  g.system.FillZeroFeedthrough();
  g.omega_max_per_min = Eigen::VectorXd::Zero(m.num_disturbances());
  for (const auto& [od, bound] : s.demand.disturbance.bound_bags_per_s) {
    const int pair = m.demand().Find(s.StationIndex(od.first), s.StationIndex(od.second));
    if (pair >= 0) g.omega_max_per_min[pair] = bound * kSecondsPerMinute;
  }
  const Eigen::VectorXd x_max = m.AugmentedXMax();
  g.x_max.resize(n);
  for (int r = 0; r < n; ++r) {
    g.state_names.push_back(m.state_names().Name(g.kept_states[r]));
    g.x_max[r] = x_max[g.kept_states[r]] * t[g.kept_states[r]];
  }
  g.g_rows = m.G();
  g.u_max_per_min = m.u_max() * kSecondsPerMinute;
  g.dropped_states = n_aug - n;
  return g;
}

}  // namespace bagflow::mpc
