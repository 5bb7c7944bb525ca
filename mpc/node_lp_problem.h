#pragma once
/// \file
/// The sparse LP of the node-view LP-MPC and ILP-MPC (docs/lp-mpc.md; thesis (2.28)–(2.31)) over a fixed
/// horizon: built once from the node model, then per control step only column bounds (the observed x(k)), row
/// bounds (known arrivals, forecast demand), costs (the weights of (2.27) at k + j) and the 0/1 coefficients
/// of the delay taps (the frozen travel times) change. docs/lp-mpc.md describes the variables and rows.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "model/controller.h"
#include "model/node_cost.h"
#include "model/node_model.h"
#include "solvers/lp_backend.h"

namespace bagflow::mpc {

/// Travel times frozen over the horizon: delays[j][link] is the travel time, in steps, of a flow entering
/// `link` at step k + j (j = 0 … N_p − 1).
using FrozenDelays = std::vector<std::vector<int>>;

/// A solution of the LP read back in model terms.
struct NodeLpSolution {
  std::vector<Eigen::VectorXd> states;  ///< x(k + j), j = 0 … N_p (states[0] = the observed x(k))
  std::vector<Eigen::VectorXd> inputs;  ///< u(k + j), j = 0 … N_p − 1, carts/s, clamped to [0, u_max]
  /// Carts sent back from the end of a station out-link to the stack they came from (per LinkDest pair, per
  /// step); zero unless the tracks after the out-link are full (the plant's "waits in the stack",
  /// docs/design.md, "Plants enforce capacity").
  std::vector<Eigen::VectorXd> returned;
  double objective = 0.0;  ///< the predicted cost (2.27) with normalisers 1, plus any return penalty
  Eigen::VectorXd primal;  ///< the LP's whole column vector, unclamped (the NLP-MPC starts from it)
};

/// The LP, its layout and its updates. Not thread-safe.
class NodeLpProblem {
 public:
  /// `model` and `cost` must outlive the problem. `return_penalty` is the cost of one cart sent back from an
  /// out-link's end (a slack that keeps the LP feasible when the track after a station is full).
  NodeLpProblem(const model::NodeModel& model, const model::NodeCost& cost, int horizon_steps,
                double return_penalty);

  int horizon_steps() const { return horizon_; }
  int num_rows() const { return backend_->num_rows(); }
  int num_cols() const { return backend_->num_cols(); }
  /// Delay taps in the pattern (entries whose coefficient switches between 0 and −Δt).
  int num_taps() const { return static_cast<int>(taps_.size()); }

  /// Per control step: the observed state and arrivals, the forecast demand (bags/s; missing steps count as
  /// zero demand) and the weights of (2.27) at k + j.
  void SetStep(const model::Observation& observation, const model::Forecast& forecast);
  /// Switches the delay taps to `delays` (only the coefficients that change are written). With the operator
  /// cost it also sets the costs, which depend on where the frozen delays put each flow at the horizon's end.
  void SetDelays(const FrozenDelays& delays);
  /// A−LP (2.28): the travel times at the observed x(k) for every step of the horizon.
  FrozenDelays DelaysAt(const Eigen::VectorXd& state) const;
  /// (2.30): the travel times along a predicted trajectory, j = 0 … N_p − 1.
  FrozenDelays DelaysAlong(const std::vector<Eigen::VectorXd>& states) const;

  solvers::SolveResult Solve(const solvers::LpSolveOptions& options) { return backend_->Solve(options); }
  void ResetBasis() { backend_->ResetBasis(); }
  /// Reads the primal of an optimal (or limit-hit) solve back in model terms.
  NodeLpSolution Extract(const solvers::SolveResult& result) const;

  /// A delay tap: the entry (row, col) of the flow u_i(k + step) into `link` in the arrival row of
  /// k + step + delay.
  struct Tap {
    int row, col, link, step, delay;
    double value;  ///< current coefficient: −Δt when `delay` is the frozen one, else 0
  };
  /// For the NLP-MPC (mpc/node_nlp_mpc.h): the LP as last set by SetStep (bounds, costs), with the tap
  /// entries' coefficients as built (the NLP replaces them), and the taps.
  const solvers::LpProblem& lp() const { return lp_; }
  const std::vector<Tap>& taps() const { return taps_; }
  /// Column of u_i(k + j), j = 0 … N − 1, and of x_s(k + j), j = 0 … N. The dynamics row of state s at
  /// step j (x(j + 1) − x(j) + … = …) is j·num_states + s.
  int InputCol(int input, int j) const { return U(input, j); }
  int StateCol(int state, int j) const { return X(state, j); }

 private:
  struct Occupancy {
    int link;     ///< the track, or the station's in-link
    int station;  ///< −1 for a track
    double capacity;
    std::vector<int> in, out;  ///< inputs entering / leaving it
  };
  /// docs/lp-mpc.md, "Operator cost": the bags at a loading station at the horizon's end that have an
  /// empty cart to take them.
  struct Supply {
    int station, destination;  ///< the loading station and its (empty) destination
    int bag_row, empty_row;    ///< m_o ≤ Σ_z x_bag[o, z](N); m_o ≤ the empties o has at N
    double value;              ///< (waiting + on_time)·T_o per bag matched
    double most;               ///< what o loads in T_o steps
  };
  class Builder;

  /// docs/lp-mpc.md, "Operator cost": the weight ω_z of one undelivered bag for z at absolute step `step`.
  double UndeliveredWeight(int destination, int step) const;
  /// The operator cost's column costs at step k for the given frozen delays (mpc/node_lp_operator_cost.cc).
  Eigen::VectorXd OperatorCosts(int k, const FrozenDelays& delays) const;

  int U(int input, int j) const { return u0_ + j * num_inputs_ + input; }
  int X(int state, int j) const { return x0_ + j * num_states_ + state; }
  int C(int unit, int j) const { return c0_ + j * num_units_ + unit; }
  int R(int ret, int j) const { return r0_ + j * num_returns_ + ret; }

  const model::NodeModel& model_;
  const model::NodeCost& cost_;
  int horizon_;
  double return_penalty_;
  bool operator_cost_ = false;  ///< the scenario's `controller.cost` is `operator`
  int step_ = 0;                ///< k of the last SetStep
  int num_inputs_ = 0, num_states_ = 0, num_units_ = 0, num_returns_ = 0;
  int u0_ = 0, x0_ = 0, c0_ = 0, r0_ = 0, s0_ = 0;
  std::vector<Occupancy> units_;
  std::vector<int> return_pairs_;              ///< out-link LinkDest pairs with a return slack
  std::vector<std::vector<int>> arrival_row_;  ///< [pair][j]: the row its arrivals at k + j enter, or −1
  std::vector<Tap> taps_;
  std::vector<Supply> supplies_;  ///< operator cost only
  std::vector<Tap> supply_taps_;  ///< empties for a supply's station entering a link at `step`: −Δt when the
                                  ///< frozen delay ends beyond the horizon, else 0 (`delay` unused)
  std::unique_ptr<solvers::LpBackend> backend_;
  solvers::LpProblem lp_;                  ///< a copy of what the backend holds, taps aside
  Eigen::VectorXd row_lower_, row_upper_;  ///< the static parts of the row bounds
};

}  // namespace bagflow::mpc
