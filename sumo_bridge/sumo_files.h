#pragma once
/// \file
/// Internal to sumo_bridge: what the export and the physics measurement both write and run — netconvert with
/// the export's options, and a .sumocfg with the processing options of docs/sumo-export.md.

#include <string>

namespace bagflow::sumo_bridge::internal {

/// netconvert's inputs and output; `log_path` gets its stdout and stderr.
struct NetconvertJob {
  std::string nodes_path, edges_path, connections_path, net_path, log_path;
  bool internal_links = true;   ///< false: --no-internal-links (carts jump across junctions)
  std::string netconvert_path;  ///< "" = the one CMake found (SUMO_NETCONVERT)
  std::string sumo_home = "/usr/share/sumo";
};

/// Runs netconvert as a child process (an argument vector, no shell) with small junctions and the
/// scenario's coordinates kept, then makes the network relocatable (WriteNetRelocatable). Throws
/// core::RuntimeError naming `what`, the exit code and the log's tail.
void RunNetconvert(const NetconvertJob& job, const std::string& what);

/// Rewrites netconvert's header comment of `net_path` so that the file is the same wherever and whenever it
/// was made: the date of "generated on …" goes, and the folder of its inputs (the network's own folder) is
/// cut from their paths. Only the comment changes: SUMO reads the same network.
void WriteNetRelocatable(const std::string& net_path);

/// A .sumocfg: <name>.net.xml, `route_files` (comma-separated), <name>.add.xml, the step length, no
/// teleports, collisions only warned.
std::string SumoConfigXml(const std::string& name, const std::string& route_files, double step_s);

}  // namespace bagflow::sumo_bridge::internal
