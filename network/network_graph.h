#pragma once
/// \file
/// The derived network of a scenario: the graph of the scenario's model view with its links (tracks and,
/// in the node view, the stations' virtual links of §2.2.1), the destinations z (V1: loading stations, for
/// empty carts; V3: unloading stations, for loaded carts), the sets L_z of links on some directed path to z,
/// shortest paths and nominal travel times in steps (virtual-link delays included) and the relative window
/// steps k¹_{v,z} = k_z^open − k^nom_{v,z}, k²_{v,z} = k_z^close − k^nom_{v,z}.
///
/// Which link may follow which depends on what the cart carries (docs/scenario-format.md, "Routing rules"):
/// loaded carts may pass the EBS but no other station; empty carts may pass the depot but no other station;
/// a station's virtual in-link (node view) or destination/source link (link view) ends the trip.
///
/// Boost.Graph is used inside network_graph.cc only.

#include <string>
#include <unordered_map>
#include <vector>

#include "network/scenario.h"

namespace bagflow::network {

/// Returned by the travel-time queries when the destination cannot be reached.
inline constexpr int kUnreachable = -1;

enum class LinkKind {
  kTrack,       ///< a real track (every link of the vertical and link views)
  kStationIn,   ///< node view: virtual in-link l^in of a station
  kStationOut,  ///< node view: virtual out-link l^out of a station
};

/// What a track is in the link view (§4.5); kNetwork in the other views.
enum class LinkRole { kNetwork, kOrigin, kSource, kDestination, kStorage, kDepot };

/// What a cart carries: decides which links it may enter.
enum class CartClass { kLoaded, kEmpty };

const char* ToString(LinkKind kind);
const char* ToString(LinkRole role);

/// A graph node: a junction, or (node view) a station's own node.
struct Node {
  std::string id;
  int junction = -1;  ///< index into Scenario::junctions, or -1
  int station = -1;   ///< index into Scenario::stations when the node is a station (node and vertical views)
};

struct Link {
  std::string id;  ///< the track id, or "<station>.in" / "<station>.out" for virtual links
  LinkKind kind = LinkKind::kTrack;
  LinkRole role = LinkRole::kNetwork;
  int track = -1;    ///< index into Scenario::tracks, or -1 for virtual links
  int station = -1;  ///< the station a virtual link belongs to, or that a link-view role refers to
  int from_node = -1;
  int to_node = -1;
  int delay_steps = 1;         ///< free-flow travel time (tracks) or virtual delay, in steps, at least 1
  double delay_exact = 1.0;    ///< the time / Δt before rounding
  bool delay_rounded = false;  ///< true when delay_exact was not a whole number of steps
  double length_m = 0.0;       ///< 0 for virtual links
  int capacity_carts = 0;      ///< 0 for virtual links (they hold no queue)
};

/// A destination z of the flow models.
struct Destination {
  std::string id;  ///< the station id
  int station = -1;
  CartClass cart_class = CartClass::kLoaded;  ///< loaded for unloading stations, empty for loading stations
  std::vector<int> terminal_links;            ///< links whose end is arrival at z
  int open_step = -1;   ///< unloading stations: k_z^open (⌈open / Δt⌉ after snapping)
  int close_step = -1;  ///< unloading stations: k_z^close
  bool window_rounded = false;
};

/// One rounding the model had to make (reported, never refused; docs/design.md, "Time steps and rounding").
struct Rounding {
  std::string what;  ///< e.g. "track '2-3': travel time 1.6 steps"
  double exact = 0.0;
  int steps = 0;
};

/// The derived network. Build it from a validated scenario (the loader does so while validating).
class NetworkGraph {
 public:
  /// Throws core::InputError naming the scenario file when the view's structure is inconsistent (e.g. a link
  /// view without successors); the loader runs this as part of validation.
  static NetworkGraph Build(const Scenario& scenario);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Destination>& destinations() const { return destinations_; }
  const std::vector<Rounding>& roundings() const { return roundings_; }
  double dt_s() const { return dt_s_; }
  View view() const { return view_; }

  int LinkIndex(const std::string& id) const;                 ///< -1 when absent
  int NodeIndex(const std::string& id) const;                 ///< -1 when absent
  int DestinationIndex(const std::string& station_id) const;  ///< -1 when the station is no destination

  /// The links a cart of `cart_class` may take after `link`.
  const std::vector<int>& Successors(int link, CartClass cart_class) const;
  /// Links leaving a node that a cart of `cart_class` may enter.
  std::vector<int> OutLinks(int node, CartClass cart_class) const;

  /// L_z: the links from whose start destination z can be reached (terminal links included), sorted.
  const std::vector<int>& LinksToDestination(int destination) const {
    return links_to_destination_[destination];
  }
  bool IsOnPathTo(int link, int destination) const;

  /// Steps from entering `link` to the end of z's terminal link on the shortest route, or kUnreachable.
  int NominalStepsFromLink(int link, int destination) const;
  /// k^nom_{v,z}: the least over the node's out-links a cart for z may take, or kUnreachable.
  int NominalStepsFromNode(int node, int destination) const;
  /// Steps from a station to z, starting where a cart leaving that station starts (node view: its out-link;
  /// vertical view: its node; link view: a loading station's origin link, an unloading station's successors).
  int NominalStepsFromStation(int station, int destination) const;
  /// The links of a shortest route from entering `link` to z (both ends included); empty when unreachable.
  std::vector<int> ShortestRoute(int link, int destination) const;

  /// k¹_{v,z} and k²_{v,z} of §2.2.1 for an unloading destination; kUnreachable-propagating is the caller's
  /// job.
  int RelativeOpenStep(int node, int destination) const;
  int RelativeCloseStep(int node, int destination) const;

 private:
  View view_ = View::kNode;
  std::unordered_map<std::string, int> link_index_;  ///< link id → index
  double dt_s_ = 0.0;
  std::vector<Node> nodes_;
  std::vector<Link> links_;
  std::vector<Destination> destinations_;
  std::vector<Rounding> roundings_;
  std::vector<std::vector<int>> successors_[2];         ///< per cart class, per link
  std::vector<bool> enterable_[2];                      ///< per cart class: may a cart of it be on the link
  std::vector<std::vector<int>> links_to_destination_;  ///< L_z per destination
  std::vector<std::vector<int>> nominal_steps_;         ///< [destination][link]
  std::vector<std::vector<int>> next_on_route_;         ///< [destination][link]: next link, or -1
};

}  // namespace bagflow::network
