#pragma once
/// \file
/// The heuristic baselines on the link view (docs/design.md, "Model views", "SOA" and "Static baseline"),
/// applied at the nodes between links: at the end of each origin or network link the loaded flow for d is
/// split over the successors; destination links unload what they hold; the CDS dispatches empty carts to the
/// source links (SOA's empty rule there). The total outflow of a link is kept within u_max (4.43)–(4.45),
/// shared over destinations by their queues.

#include <string>
#include <vector>

#include "model/controller.h"
#include "model/link_model.h"

namespace bagflow::mpc {

/// Shared pieces of the two link-view heuristics.
class LinkHeuristic : public model::Controller {
 public:
  explicit LinkHeuristic(const model::LinkModel& model);
  network::View view() const override { return network::View::kLink; }
  model::ControlPlan Plan(const model::Observation& observation, const model::Forecast& forecast) override;

 protected:
  /// Split of the flow leaving queue state `from_state` over the route inputs `routes` (shares summing to 1
  /// over candidates with room; all 0 when none has room).
  virtual std::vector<double> RouteShares(const model::Observation& obs, const std::vector<double>& occupancy,
                                          int from_state, const std::vector<int>& routes) const = 0;
  /// CDS dispatch rates per dispatch input, carts/s, from the CDS's carts.
  virtual std::vector<double> Dispatches(const model::Observation& obs, const std::vector<double>& occupancy,
                                         const std::vector<int>& dispatch_inputs) const = 0;

  double Room(const std::vector<double>& occupancy, int link) const;
  /// Seconds from entering `link` to leaving destination z's link on the shortest route.
  double NominalSeconds(int link, int destination) const;
  /// Is `link` the EBS?
  bool IsEbs(int link) const;
  /// The EBS releases a cart for z once its nominal remaining time reaches the window's opening.
  bool EbsMayRelease(int step, int ebs_link, int destination) const;
  /// Waiting bags per loading station (on its origin link), and the carts heading to its source link.
  std::vector<double> BagsByStation(const model::Observation& obs) const;

  const model::LinkModel& model_;
  std::vector<std::vector<int>> routes_from_;  ///< per queue state: route inputs leaving it
};

/// SOA on the link view: loaded splits ∝ 1/max(|t + t_{x,y,d} − t_d^open|, Δt/2) with t_{x,y,d} = t_y(k) +
/// t*_{y,d} ((2.33) for t_y; the EBS candidate has no waiting); the CDS sends empties by the bag-queue
/// shares.
class LinkSoaController : public LinkHeuristic {
 public:
  using LinkHeuristic::LinkHeuristic;
  std::string name() const override { return "soa"; }
  /// (2.33) in seconds for link y, from its queue and the past inputs still travelling on it.
  double ClearanceTime(const model::Observation& obs, int link) const;

 protected:
  std::vector<double> RouteShares(const model::Observation& obs, const std::vector<double>& occupancy,
                                  int from_state, const std::vector<int>& routes) const override;
  std::vector<double> Dispatches(const model::Observation& obs, const std::vector<double>& occupancy,
                                 const std::vector<int>& dispatch_inputs) const override;
};

/// Static shortest-path routing on the link view: the shortest route's next link, or the way to the EBS when
/// the cart would arrive before its window opens; the CDS sends empties to the loading station with the most
/// waiting bags per empty cart heading there.
class LinkStaticController : public LinkHeuristic {
 public:
  explicit LinkStaticController(const model::LinkModel& model);
  std::string name() const override { return "static"; }

 protected:
  std::vector<double> RouteShares(const model::Observation& obs, const std::vector<double>& occupancy,
                                  int from_state, const std::vector<int>& routes) const override;
  std::vector<double> Dispatches(const model::Observation& obs, const std::vector<double>& occupancy,
                                 const std::vector<int>& dispatch_inputs) const override;

 private:
  std::vector<int> next_to_ebs_;  ///< per link: the successor on the shortest way to the EBS, or -1
};

}  // namespace bagflow::mpc
