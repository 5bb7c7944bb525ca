// The layering of SPEC §2 and STYLE.md, checked on the source tree: a layer includes only the layers below
// it, and vendor headers stop at a .cc file of their own layer.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace bagflow {
namespace {

namespace fs = std::filesystem;

// Which of our layers each layer may include (itself included).
const std::map<std::string, std::set<std::string>> kAllowed = {
    {"core", {"core"}},
    {"network", {"network", "core"}},
    {"solvers", {"solvers", "core"}},
    {"model", {"model", "network", "core"}},
    {"positive", {"positive", "solvers", "core"}},
    {"sumo_bridge", {"sumo_bridge", "network", "core"}},
    {"mpc", {"mpc", "model", "positive", "solvers", "network", "core"}},
    {"sumo_plant", {"sumo_plant", "model", "sumo_bridge", "network", "core"}},
    {"co_sim", {"co_sim", "mpc", "model", "sumo_plant", "network", "core"}},
};

struct Include {
  std::string file;
  std::string header;
};

std::vector<Include> IncludesOf(const fs::path& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<Include> result;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, kInclude)) result.push_back({file.string(), m[1]});
  }
  return result;
}

std::vector<fs::path> SourcesOf(const std::string& layer) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(BAGFLOW_SOURCE_DIR) / layer;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".h" || ext == ".cc") files.push_back(entry.path());
  }
  return files;
}

TEST(Layering, EachLayerIncludesOnlyTheLayersBelowIt) {
  for (const auto& [layer, allowed] : kAllowed) {
    for (const fs::path& file : SourcesOf(layer)) {
      for (const Include& inc : IncludesOf(file)) {
        const auto slash = inc.header.find('/');
        if (slash == std::string::npos) continue;
        const std::string target = inc.header.substr(0, slash);
        if (!kAllowed.count(target) && target != "apps" && target != "bench" && target != "tests") continue;
        EXPECT_TRUE(allowed.count(target)) << inc.file << " includes " << inc.header << ": layer '" << layer
                                           << "' may not depend on '" << target << "'";
      }
    }
  }
}

TEST(Layering, VendorHeadersStopAtTheirLayersSourceFiles) {
  struct Rule {
    std::regex header;
    std::string layer;
  };
  const std::vector<Rule> rules = {{std::regex("^libsumo/"), "sumo_bridge"},
                                   {std::regex("^(coin/|Clp|Ipopt|Ip[A-Z]|sdpa|dsdp)"), "solvers"},
                                   {std::regex("^boost/graph"), "network"},
                                   {std::regex("^yaml-cpp/"), "network"}};
  std::vector<std::string> layers = {"apps", "bench", "tests"};
  for (const auto& [layer, allowed] : kAllowed) layers.push_back(layer);
  for (const std::string& layer : layers) {
    for (const fs::path& file : SourcesOf(layer)) {
      for (const Include& inc : IncludesOf(file)) {
        for (const Rule& rule : rules) {
          if (!std::regex_search(inc.header, rule.header)) continue;
          const bool ok = layer == rule.layer && file.extension() == ".cc";
          EXPECT_TRUE(ok) << inc.file << " includes " << inc.header << ": only " << rule.layer << "/*.cc may";
        }
      }
    }
  }
}

}  // namespace
}  // namespace bagflow
