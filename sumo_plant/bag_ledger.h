#pragma once
/// \file
/// The SUMO plants' single bags (docs/sumo-plant.md "Station logic", docs/outputs.md): each bag's record from
/// its arrival to its delivery, the queue of waiting bags per demand pair (oldest first), and bags.csv. A bag
/// is waiting, on a cart, stored or delivered; the ledger changes only through its methods, which keep those
/// apart.

#include <optional>
#include <string>
#include <vector>

#include "model/demand.h"
#include "network/scenario.h"
#include "sumo_plant/bag_release.h"

namespace bagflow::sumo_plant {

/// One bag's life (bags.csv). Times are model times (s since t = 0); nullopt = did not happen.
struct BagRecord {
  int id = 0;
  int demand_pair = -1;  ///< DemandIndex position (origin, destination)
  double arrival_s = 0.0;
  std::string label;  ///< the manifest's bag id; "" for a bag from rates (bags.csv shows `id` then)
  std::string cart;   ///< the cart it was loaded onto; "" while waiting
  std::optional<double> load_s, ebs_in_s, ebs_out_s, delivery_s;
};

class BagLedger {
 public:
  explicit BagLedger(int demand_pairs) : waiting_(demand_pairs) {}

  /// Released bags join their pairs' queues, in order (their ids are their places in records()).
  void Add(const std::vector<ReleasedBag>& released);
  /// The oldest waiting bag of a demand pair, taken off its queue and given to the cart `cart_id`; -1 when
  /// none waits (or `pair` < 0).
  int Take(int pair, const std::string& cart_id);
  void MarkLoaded(int bag, double t_s) { bags_[bag].load_s = t_s; }       ///< loaded; its cart leaves
  void MarkStored(int bag, double t_s) { bags_[bag].ebs_in_s = t_s; }     ///< into an EBS
  void MarkReleased(int bag, double t_s) { bags_[bag].ebs_out_s = t_s; }  ///< out of an EBS
  void MarkDelivered(int bag, double t_s);

  int Waiting(int pair) const { return static_cast<int>(waiting_[pair].size()); }
  int Waiting() const;  ///< over every pair
  /// Every waiting bag, oldest first (bag ids are in order of arrival).
  std::vector<int> WaitingInArrivalOrder() const;
  int delivered() const { return delivered_; }
  const std::vector<BagRecord>& records() const { return bags_; }
  const BagRecord& record(int bag) const { return bags_[bag]; }
  /// Bags arrived per NetworkGraph destination (`destinations` of them).
  std::vector<int> ArrivedByDestination(const model::DemandIndex& demand, int destinations) const;
  /// Per delivered bag, delivery − arrival, s.
  std::vector<double> SystemTimesS() const;

 private:
  std::vector<BagRecord> bags_;
  std::vector<std::vector<int>> waiting_;  ///< per demand pair: bag indices, oldest first
  int delivered_ = 0;
};

/// The text of bags.csv: `bag,origin,destination,arrival_s,cart,load_s,ebs_in_s,ebs_out_s,delivery_s,
/// system_time_s`, one row per bag (docs/outputs.md).
std::string BagsCsv(const std::vector<BagRecord>& bags, const network::Scenario& scenario,
                    const model::DemandIndex& demand);
/// Writes BagsCsv to `path`. Throws core::RuntimeError when it cannot be written.
void WriteBagsCsv(const std::vector<BagRecord>& bags, const network::Scenario& scenario,
                  const model::DemandIndex& demand, const std::string& path);

}  // namespace bagflow::sumo_plant
