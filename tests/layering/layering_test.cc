// The layering of docs/architecture.md, checked on the source tree: a layer includes only the layers below
// it, and vendor headers stop at a .cc file of their own layer.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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
    {"co_sim", {"co_sim", "mpc", "model", "sumo_plant", "solvers", "network", "core"}},
    {"studies",
     {"studies", "co_sim", "mpc", "model", "positive", "solvers", "sumo_plant", "sumo_bridge", "network",
      "core"}},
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

TEST(Layering, PrivateHeadersStayInTheirLayer) {
  std::vector<std::string> layers = {"apps", "fuzz", "bench", "tests"};
  for (const auto& [layer, allowed] : kAllowed) layers.push_back(layer);
  for (const std::string& layer : layers) {
    for (const fs::path& file : SourcesOf(layer)) {
      for (const Include& inc : IncludesOf(file)) {
        if (!inc.header.ends_with("_internal.h")) continue;
        const std::string owner = inc.header.substr(0, inc.header.find('/'));
        EXPECT_EQ(owner, layer) << inc.file << " includes " << inc.header << ", private to " << owner;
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
                                   {std::regex("^yaml-cpp/"), "network"},
                                   {std::regex("^mpi\\.h$"), "apps"}};
  std::vector<std::string> layers = {"apps", "fuzz", "bench", "tests"};
  for (const auto& [layer, allowed] : kAllowed) layers.push_back(layer);
  for (const std::string& layer : layers) {
    for (const fs::path& file : SourcesOf(layer)) {
      for (const Include& inc : IncludesOf(file)) {
        for (const Rule& rule : rules) {
          if (!std::regex_search(inc.header, rule.header)) continue;
          // A layer's private header (<name>_internal.h) may hold the vendor's types: only that layer's own
          // files include it (PrivateHeadersStayInTheirLayer).
          const bool private_header = file.filename().string().ends_with("_internal.h");
          const bool ok = layer == rule.layer && (file.extension() == ".cc" || private_header);
          EXPECT_TRUE(ok) << inc.file << " includes " << inc.header << ": only " << rule.layer
                          << "/*.cc and its *_internal.h may";
        }
      }
    }
  }
}

// The run assembly (run.cc, assemble*.cc) builds the SUMO plants; the rest of co_sim sees a model::Plant
// and nothing of SUMO.
TEST(Layering, CoSimSeesSumoOnlyThroughThePlantsOfTheRunAssembly) {
  for (const fs::path& file : SourcesOf("co_sim")) {
    const std::string name = file.filename().string();
    const bool assembly = name == "run.cc" || (name.starts_with("assemble") && file.extension() == ".cc");
    for (const Include& inc : IncludesOf(file)) {
      EXPECT_FALSE(inc.header.starts_with("sumo_bridge/") || inc.header.starts_with("libsumo/"))
          << inc.file << " includes " << inc.header << ": co_sim reaches SUMO only through sumo_plant/";
      if (inc.header.starts_with("sumo_plant/")) {
        EXPECT_TRUE(assembly) << inc.file << " includes " << inc.header
                              << ": only co_sim/run.cc and co_sim/assemble*.cc build the SUMO plants";
      }
    }
  }
}

// The declarations in `protected:` sections of the classes and structs in `source` that declare data (not
// functions, types or using-declarations). A scan of the text, enough for our headers: comments and string
// literals are skipped, template arguments do not count as parentheses, and what follows '=' is an
// initializer.
std::vector<std::string> ProtectedDataMembers(const std::string& source) {
  std::string text;  // without comments and string literals
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (source.compare(i, 2, "//") == 0) {
      i = source.find('\n', i);
      if (i == std::string::npos) break;
    } else if (source.compare(i, 2, "/*") == 0) {
      i = source.find("*/", i) + 1;
    } else if (source[i] == '"') {
      for (++i; i < source.size() && source[i] != '"'; ++i) i += source[i] == '\\';
      text += "\"\"";
      continue;
    }
    if (i < source.size()) text += source[i];
  }
  auto is_data = [](std::string decl) {
    static const std::regex kSkip(R"(^\s*(using|friend|typedef|enum|template|static_assert)\b)");
    if (std::regex_search(decl, kSkip) || decl.find("operator") != std::string::npos) return false;
    decl = decl.substr(0, decl.find('='));
    for (std::size_t open; (open = decl.find('<')) != std::string::npos;) {  // template arguments
      std::size_t close = open;
      for (int depth = 0; close < decl.size(); ++close) {
        depth += decl[close] == '<' ? 1 : decl[close] == '>' ? -1 : 0;
        if (depth == 0) break;
      }
      decl.erase(open, close - open + 1);
    }
    return decl.find_first_not_of(" \t\n") != std::string::npos && decl.find('(') == std::string::npos;
  };
  struct Scope {
    bool type = false;  // a class or struct body
    std::string access;
  };
  static const std::regex kType(R"(\b(class|struct)\b)");
  static const std::regex kEnum(R"(\benum\b)");
  static const std::regex kLabel(R"(^\s*(public|protected|private)\s*:)");
  auto trimmed = [](const std::string& decl) {
    const std::size_t first = decl.find_first_not_of(" \t\n");
    return decl.substr(first, decl.find_last_not_of(" \t\n") - first + 1);
  };
  std::vector<Scope> scopes = {{}};
  std::vector<std::string> found;
  std::string decl;    // the statement read so far in the current scope
  std::string before;  // a type scope's statement before a body began ('int x{0};' or a function's body)
  bool after_body = false;
  for (const char c : text) {
    if (after_body && !std::isspace(static_cast<unsigned char>(c))) {
      after_body = false;
      if (c == ';' && scopes.back().type && scopes.back().access == "protected" && is_data(before))
        found.push_back(trimmed(before));
      if (c == ';') continue;
    }
    if (c == '{') {
      std::smatch keyword;
      const bool type = std::regex_search(decl, keyword, kType) && !std::regex_search(decl, kEnum) &&
                        decl.find('(') == std::string::npos;
      if (!type && scopes.back().type) before = decl;
      scopes.push_back({type, type && keyword[1] == "struct" ? "public" : "private"});
      decl.clear();
    } else if (c == '}') {
      const bool was_type = scopes.back().type;
      if (scopes.size() > 1) scopes.pop_back();
      after_body = !was_type && scopes.back().type;
      decl.clear();
    } else if (c == ';') {
      if (scopes.back().type && scopes.back().access == "protected" && is_data(decl))
        found.push_back(trimmed(decl));
      decl.clear();
    } else {
      decl += c;
      std::smatch label;
      if (scopes.back().type && std::regex_search(decl, label, kLabel)) {
        scopes.back().access = label[1];
        decl.clear();
      }
    }
  }
  return found;
}

TEST(Layering, TheProtectedDataScanFindsDataAndOnlyData) {
  const std::string source = R"(
    class A {
     public:
      int open_;
     protected:
      // int commented_;
      void F() const { int local = 1; (void)local; }
      virtual int G(int x) = 0;
      std::function<void(int)> callback_;
      int counted_{0};
      static constexpr double kLimit = 1.0;
      bool operator==(const A&) const = default;
      using Base = A;
      struct Inner { int inner_ = 0; };
      A(const A&) = delete;
     private:
      int hidden_ = 0;
    };
    struct B { protected: const std::vector<int>& ids() const { return ids_; } std::vector<int> ids_; };
  )";
  std::vector<std::string> found;
  for (const std::string& decl : ProtectedDataMembers(source)) {  // the declared name
    std::istringstream words(decl.substr(0, decl.find_first_of("={")));
    std::string last;
    for (std::string w; words >> w;) last = w;
    found.push_back(last);
  }
  EXPECT_EQ(found, (std::vector<std::string>{"callback_", "counted_", "kLimit", "ids_"}));
}

// The SUMO plants' shared part is reached through methods: its subclasses cannot put it in a state it does
// not know about.
TEST(Layering, TheSumoPlantsHaveNoProtectedData) {
  const std::vector<fs::path> files = SourcesOf("sumo_plant");
  EXPECT_FALSE(files.empty());
  for (const fs::path& file : files) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    for (const std::string& decl : ProtectedDataMembers(text.str()))
      ADD_FAILURE() << file.string() << ": protected data member '" << decl << "'";
  }
}

// libsumo's exceptions are caught in one place, sumo_bridge/libsumo_call.cc, which maps them once: a refusal
// to a SumoResult value, a fatal error to core::RuntimeError.
TEST(Layering, OneFileCatchesLibsumosExceptions) {
  static const std::regex kCatch(R"(catch\s*\(\s*(const\s+)?libsumo::)");
  std::vector<std::string> layers = {"apps", "bench", "tests"};
  for (const auto& [layer, allowed] : kAllowed) layers.push_back(layer);
  std::vector<std::string> catching;
  for (const std::string& layer : layers) {
    for (const fs::path& file : SourcesOf(layer)) {
      std::ifstream in(file);
      std::stringstream text;
      text << in.rdbuf();
      const std::string source = text.str();
      if (std::regex_search(source, kCatch))
        catching.push_back(fs::relative(file, BAGFLOW_SOURCE_DIR).string());
    }
  }
  EXPECT_EQ(catching, (std::vector<std::string>{"sumo_bridge/libsumo_call.cc"}));
}

// The flow plants implement model::Plant themselves: no adapter files sit between them and the engine.
TEST(Layering, NoFlowPlantAdaptersRemain) {
  std::vector<std::string> layers = {"apps", "bench", "tests"};
  for (const auto& [layer, allowed] : kAllowed) layers.push_back(layer);
  for (const std::string& layer : layers) {
    for (const fs::path& file : SourcesOf(layer)) {
      EXPECT_EQ(file.stem().string().find("_flow_plant"), std::string::npos)
          << file.string() << ": an adapter between a flow plant and model::Plant";
    }
  }
}

// A run reaches what only a plant knows through model::Plant (Report, WriteOutputs), never by asking which
// plant it is: no library or command casts down.
TEST(Layering, NoDynamicCastInTheLibrariesOrTheCommands) {
  static const std::regex kCast(R"(\bdynamic_cast\s*<)");
  std::vector<std::string> layers = {"apps"};
  for (const auto& [layer, allowed] : kAllowed) layers.push_back(layer);
  for (const std::string& layer : layers) {
    for (const fs::path& file : SourcesOf(layer)) {
      std::ifstream in(file);
      std::stringstream text;
      text << in.rdbuf();
      EXPECT_FALSE(std::regex_search(text.str(), kCast)) << file.string() << " casts down with dynamic_cast";
    }
  }
}

}  // namespace
}  // namespace bagflow
