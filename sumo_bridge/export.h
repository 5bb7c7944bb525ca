#pragma once
/// \file
/// Export of a scenario's layout to SUMO (docs/sumo-export.md): plain XML node, edge and
/// connection files, netconvert run as a child process to build the network, an additional file with one
/// parking area per station stack (stacks, EBS, depot), a route file with the cart's vType and a .sumocfg
/// that opens in sumo-gui.
///
/// Tracks become single-lane one-way edges with the scenario's length and speed. Only the scenario's
/// transitions become connections. Node view: each station is a spur, an in-edge "<station>.in" from its
/// junction to the station node and an out-edge "<station>.out" back, with the station's parking area on the
/// in-spur. Link view: every track except the loading stations' origin links (bag conveyors, not tracks)
/// becomes an edge, and a loading station's source link connects to its origin link's successors.

#include <string>
#include <vector>

#include "network/network_graph.h"
#include "network/scenario.h"

namespace bagflow::sumo_bridge {

/// How to export. The defaults give what docs/sumo-export.md describes.
struct ExportOptions {
  std::string output_dir;  ///< where the files go; created when missing
  std::string name;        ///< base name of the files; "" = the scenario's name
  /// The netconvert program; "" = the one CMake found at build time (SUMO_NETCONVERT), else "netconvert" in
  /// PATH.
  std::string netconvert_path;
  std::string sumo_home = "/usr/share/sumo";  ///< SUMO_HOME in netconvert's environment
  double spur_length_m = 10.0;                ///< node view: length of a station's in- and out-spur edges
  double parking_length_m =
      10.0;  ///< a parking area covers the last this many metres of its edge (or all of it)
  /// Lane width. Junctions, and with them the internal lanes a cart drives across them (a distance the flow
  /// model does not have), grow with it; DCV tracks are narrow.
  double lane_width_m = 0.5;
  bool internal_links = true;  ///< false: netconvert --no-internal-links (carts jump across junctions)
  /// Node view: a station's out-spur has the right of way at its junction (edge priority 1 over the tracks'
  /// default −1, rightOfWay="edgePriority"), so carts leaving a station do not wait for every gap in the
  /// ring.
  bool station_exit_priority = true;
  /// Node view: a station's node lies to the right of the through direction at its junction (tracks in and
  /// out), so that, in SUMO's right-hand traffic, entering the in-spur and leaving the out-spur are both
  /// right turns that cross nothing. False: pointing away from the layout's centre.
  bool station_right_side = true;
  double layout_spacing_m =
      40.0;  ///< automatic layout: distance between neighbouring junctions on the circle
  /// SUMO's own detectors (sumo_bridge/detectors.h) on every exported edge: a lane-area detector over the
  /// lane and an induction loop at its end, writing e2.xml and e1.xml next to the additional file.
  /// Detectors do not change how vehicles drive.
  bool detectors = false;
  double detector_period_s = 60.0;  ///< their aggregation interval

  /// "" when valid, else the first rule broken, with the value.
  std::string Validate() const;
};

enum class EdgeKind {
  kTrack,    ///< a scenario track
  kSpurIn,   ///< node view: junction → station node (the station's virtual in-link)
  kSpurOut,  ///< node view: station node → junction (the station's virtual out-link)
};

const char* ToString(EdgeKind kind);

/// One edge of the exported network.
struct ExportedEdge {
  std::string id;  ///< the track id, or "<station>.in" / "<station>.out" (the graph's virtual-link ids)
  EdgeKind kind = EdgeKind::kTrack;
  std::string from_node;
  std::string to_node;
  double length_m = 0.0;
  double speed_mps = 0.0;
  int track = -1;    ///< index into Scenario::tracks, or -1 for spurs
  int station = -1;  ///< index into Scenario::stations for spurs, or -1
  int link = -1;     ///< index into NetworkGraph::links(): the fleet's track index (sumo_bridge/fleet.h)
};

/// A permitted transition from one edge to the next (SUMO connection, lane 0 to lane 0).
struct ExportedConnection {
  std::string from_edge;
  std::string to_edge;
  bool operator==(const ExportedConnection&) const = default;
  auto operator<=>(const ExportedConnection&) const = default;
};

/// A station's storage: a SUMO parking area with roadsideCapacity = the station's capacity.
struct ExportedParkingArea {
  std::string id;  ///< "pa_<station>"
  int station = -1;
  std::string edge_id;  ///< the edge the area lies on (lane "<edge>_0")
  double start_m = 0.0;
  double end_m = 0.0;
  int capacity_carts = 0;
};

/// A track's capacity in the flow model next to what its SUMO lane holds.
struct TrackCapacity {
  std::string track_id;
  double length_m = 0.0;
  int model_capacity_carts = 0;  ///< the model's x_max (given, or ⌊length / (cart length + gap)⌋)
  int sumo_capacity_carts =
      0;  ///< ⌊length / (cart length + minGap)⌋ carts standing on the lane; 0 if not exported
  bool exported = true;  ///< false for link-view origin links (bag conveyors, no SUMO edge)
};

/// What the export wrote and built.
struct ExportResult {
  std::string nodes_path, edges_path, connections_path;  ///< netconvert's inputs
  std::string net_path;                                  ///< netconvert's output
  std::string additional_path, routes_path, config_path;
  std::string netconvert_log_path;  ///< netconvert's stdout and stderr
  /// The detectors' output files SUMO writes (ExportOptions::detectors); "" without detectors.
  std::string lane_area_output_path, induction_loop_output_path;
  std::vector<std::string> files_written;  ///< all of the above but the log, in writing order
  std::string vtype_id = "dcv";            ///< the cart's vType in the route file
  std::vector<ExportedEdge> edges;
  std::vector<ExportedConnection> connections;  ///< sorted
  std::vector<ExportedParkingArea> parking_areas;
  std::vector<TrackCapacity> capacities;  ///< one per scenario track, in file order
  int net_edge_count = 0;        ///< non-internal edges in the .net.xml (checked to equal edges.size())
  int net_connection_count = 0;  ///< connections between non-internal edges in the .net.xml (checked too)
  int internal_lane_count = 0;   ///< junction-crossing lanes netconvert built
  double internal_length_mean_m =
      0.0;  ///< their mean length: extra distance per junction crossed, vs the model
  double internal_length_max_m = 0.0;
};

/// Exports `scenario` (node or link view) with its derived `graph` and builds the SUMO network. Throws
/// core::InputError for invalid options, the vertical view, or a layout SUMO cannot represent (e.g. two
/// junctions at one position, a transition between tracks that do not meet; scenario validation refuses
/// these first), and core::RuntimeError when a file cannot be written, netconvert fails (with the tail of
/// its output) or its network differs from the export.
ExportResult ExportSumo(const network::Scenario& scenario, const network::NetworkGraph& graph,
                        const ExportOptions& options);

/// What ExportSumo would build — edges, connections, parking areas and capacities, in `ExportResult` —
/// without writing a file or running netconvert (`options.output_dir` may be empty). Throws as ExportSumo
/// does for the scenario; a validated scenario is never refused (tests/fuzz check it).
ExportResult PlanSumoExport(const network::Scenario& scenario, const network::NetworkGraph& graph,
                            const ExportOptions& options = {});

/// Carts standing on a lane of `length_m`: ⌊length / (cart length + min gap)⌋ (a quotient within 1e-6 of an
/// integer counts as that integer).
int SumoLaneCapacity(double length_m, double cart_length_m, double min_gap_m);

/// The non-internal part of a SUMO network file.
struct NetFileSummary {
  std::vector<std::string> edge_ids;            ///< edges whose id does not start with ':', in file order
  std::vector<ExportedConnection> connections;  ///< between such edges, sorted and without duplicates
  std::vector<double> internal_lane_lengths_m;  ///< every internal lane (id starting with ':'), in file order
};

/// Reads a .net.xml written by netconvert. Throws core::RuntimeError when it cannot be read.
NetFileSummary ReadNetFile(const std::string& net_path);

}  // namespace bagflow::sumo_bridge
