#include "sumo_bridge/sumo_files.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/process.h"
#include "sumo_bridge/xml.h"

namespace bagflow::sumo_bridge::internal {

void RunNetconvert(const NetconvertJob& job, const std::string& what) {
  core::ProcessOptions process;
  process.argv = {job.netconvert_path.empty() ? BAGFLOW_NETCONVERT_PATH : job.netconvert_path, "--node-files",
                  job.nodes_path, "--edge-files", job.edges_path, "--connection-files", job.connections_path,
                  "--output-file", job.net_path, "--no-internal-links", job.internal_links ? "false" : "true",
                  "--offset.disable-normalization",
                  "true",  // keep the scenario's coordinates
                  "--default.spreadtype", "right",
                  // Small junctions: the internal lanes add distance the flow model does not have.
                  "--default.junctions.radius", "0.1", "--junctions.small-radius", "0.1",
                  "--junctions.limit-turn-speed", "-1",  // no curvature speed limit in small junctions
                  "--xml-validation", "never"};
  process.environment = {{"SUMO_HOME", job.sumo_home}};
  process.output_path = job.log_path;
  const core::ProcessResult ran = core::RunProcess(process);
  if (!ran.ok()) {
    throw core::RuntimeError(fmt::format("{}netconvert failed with exit code {} (log '{}'):\n{}", what,
                                         ran.exit_code, job.log_path, core::FileTail(job.log_path)));
  }
}

std::string SumoConfigXml(const std::string& name, const std::string& route_files, double step_s) {
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<configuration>\n"
      "    <input>\n"
      "        <net-file value=\"{0}.net.xml\"/>\n"
      "        <route-files value=\"{2}\"/>\n"
      "        <additional-files value=\"{0}.add.xml\"/>\n"
      "    </input>\n"
      "    <time>\n"
      "        <step-length value=\"{1}\"/>\n"
      "    </time>\n"
      "    <processing>\n"
      "        <time-to-teleport value=\"-1\"/>\n"
      "        <collision.action value=\"warn\"/>\n"
      "    </processing>\n"
      "</configuration>\n",
      XmlEscape(name), step_s, XmlEscape(route_files));
}

}  // namespace bagflow::sumo_bridge::internal
