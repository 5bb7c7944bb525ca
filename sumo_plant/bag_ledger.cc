#include "sumo_plant/bag_ledger.h"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"

namespace bagflow::sumo_plant {

void BagLedger::Add(const std::vector<ReleasedBag>& released) {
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

int BagLedger::Take(int pair, const std::string& cart_id) {
  if (pair < 0 || waiting_[pair].empty()) return -1;
  const int bag = waiting_[pair].front();
  waiting_[pair].erase(waiting_[pair].begin());
  bags_[bag].cart = cart_id;
  return bag;
}

void BagLedger::MarkDelivered(int bag, double t_s) {
  bags_[bag].delivery_s = t_s;
  ++delivered_;
}

int BagLedger::Waiting() const {
  int n = 0;
  for (const auto& w : waiting_) n += static_cast<int>(w.size());
  return n;
}

std::vector<int> BagLedger::WaitingInArrivalOrder() const {
  std::vector<int> all;
  for (const std::vector<int>& w : waiting_) all.insert(all.end(), w.begin(), w.end());
  std::sort(all.begin(), all.end());  // bag ids are in order of release
  return all;
}

std::vector<int> BagLedger::ArrivedByDestination(const model::DemandIndex& demand, int destinations) const {
  std::vector<int> n(destinations, 0);
  for (const BagRecord& b : bags_) ++n[demand.pairs()[b.demand_pair].destination];
  return n;
}

std::vector<double> BagLedger::SystemTimesS() const {
  std::vector<double> times;
  for (const BagRecord& b : bags_) {
    if (b.delivery_s) times.push_back(*b.delivery_s - b.arrival_s);
  }
  return times;
}

std::string BagsCsv(const std::vector<BagRecord>& bags, const network::Scenario& s,
                    const model::DemandIndex& demand) {
  auto opt = [](const std::optional<double>& v) { return v ? core::CsvNumber(*v) : std::string(); };
  std::string out =
      "bag,origin,destination,arrival_s,cart,load_s,ebs_in_s,ebs_out_s,delivery_s,system_time_s\n";
  for (const BagRecord& b : bags) {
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

void WriteBagsCsv(const std::vector<BagRecord>& bags, const network::Scenario& scenario,
                  const model::DemandIndex& demand, const std::string& path) {
  core::WriteFileAtomically(path, BagsCsv(bags, scenario, demand));
}

}  // namespace bagflow::sumo_plant
