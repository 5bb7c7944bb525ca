#include "sumo_plant/handling_servers.h"

#include <algorithm>

namespace bagflow::sumo_plant {

HandlingServers::HandlingServers(const network::Scenario& scenario) : scenario_(scenario) {
  for (const network::Station& st : scenario.stations) {
    const int servers = std::max(1, st.servers);
    stations_.push_back({std::vector<double>(servers, 0.0), std::vector<double>(servers, 0.0)});
  }
}

double HandlingServers::Reserve(int station, bool out, double now_s) {
  std::vector<double>& free = out ? stations_[station].free_out_s : stations_[station].free_in_s;
  auto server = std::min_element(free.begin(), free.end());
  const network::Station& st = scenario_.stations[station];
  const double start = std::max(now_s, *server);
  *server = start + (out ? st.out_time_s : st.in_time_s);
  return *server;
}

}  // namespace bagflow::sumo_plant
