// Reading one YAML document (network/yaml_reading_internal.h) and its plain-data copy (network/yaml_value.h).
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "network/scenario_bounds.h"
#include "network/yaml_reading_internal.h"
#include "network/yaml_value.h"

namespace bagflow::network {
namespace yaml_reading {
namespace {

// Where each document of a YAML stream starts; the events themselves are not needed.
class DocumentStarts : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
  }
  void OnMapEnd() override {}
  std::vector<YAML::Mark> marks;
};

}  // namespace

// The file as one YAML document: a second document ('---') is refused, not ignored. The documents are
// counted by a parser asked for at most two, not by YAML::LoadAll: yaml-cpp 0.7's LoadAll never returns on
// some malformed input (a stray ',' at block level makes every further call report one more empty
// document), growing without bound.
YAML::Node LoadSingleDocument(const std::string& yaml_text, const std::string& source) {
  if (yaml_text.size() > kMaxScenarioBytes) {
    throw core::InputError(source, fmt::format("the scenario holds {} bytes, more than the {} bagflow reads",
                                               yaml_text.size(), kMaxScenarioBytes));
  }
  YAML::Node doc;
  DocumentStarts starts;
  try {
    doc = YAML::Load(yaml_text);
    std::istringstream in(yaml_text);
    YAML::Parser parser(in);
    if (parser.HandleNextDocument(starts)) parser.HandleNextDocument(starts);
  } catch (const YAML::Exception& e) {
    throw core::InputError(
        source, fmt::format("line {}: not valid YAML: {}", e.mark.line + 1, core::Shortened(e.msg)));
  }
  if (starts.marks.size() > 1) {
    const int line = starts.marks[1].line;
    throw core::InputError(source,
                           fmt::format("{}a second YAML document (after '---', or where the YAML stops "
                                       "being one): a scenario file holds exactly one",
                                       line >= 0 ? fmt::format("line {}: ", line + 1) : ""));
  }
  return doc;
}

// What no entry may hold, checked over the whole document before it is read: keys that are not plain names,
// a key given twice in one map (yaml-cpp would keep the first silently), text longer than kMaxTextChars.
// Aliases are followed; the walk stops after kMaxYamlNodes nodes, so a document of nested aliases cannot
// make it run long.
void CheckDocument(const YAML::Node& doc, const std::string& source) {
  struct Item {
    YAML::Node node;
    std::string path;
  };
  std::vector<Item> stack = {{doc, ""}};
  std::size_t visited = 0;
  auto fail = [&](const YAML::Node& at, const std::string& path, const std::string& rule) {
    const int line = at.Mark().line;
    throw core::InputError(source, fmt::format("{}{}{}", line >= 0 ? fmt::format("line {}: ", line + 1) : "",
                                               path.empty() ? "" : core::Shortened(path) + ": ", rule));
  };
  while (!stack.empty()) {
    const Item item = std::move(stack.back());
    stack.pop_back();
    if (++visited > kMaxYamlNodes) {
      fail(item.node, item.path,
           fmt::format("the document has more than {} YAML nodes (aliases counted at each use)",
                       kMaxYamlNodes));
    }
    if (item.node.IsScalar() && item.node.Scalar().size() > kMaxTextChars) {
      fail(item.node, item.path,
           fmt::format("{} is {} characters long; a value holds at most {}", Echo(item.node.Scalar()),
                       item.node.Scalar().size(), kMaxTextChars));
    }
    if (item.node.IsSequence()) {
      for (std::size_t i = 0; i < item.node.size(); ++i)
        stack.push_back({item.node[i], fmt::format("{}[{}]", item.path, i)});
    }
    if (!item.node.IsMap()) continue;
    std::map<std::string, int> first_line;
    for (const auto& kv : item.node) {
      if (!kv.first.IsScalar()) fail(kv.first, item.path, "a key must be a plain name, not a list or a map");
      const std::string& key = kv.first.Scalar();
      const std::string path = item.path.empty() ? key : item.path + "." + key;
      if (key.size() > kMaxTextChars) fail(kv.first, item.path, fmt::format("key {} is too long", Echo(key)));
      const auto [seen, inserted] = first_line.emplace(key, kv.first.Mark().line + 1);
      if (!inserted) {
        fail(kv.first, path,
             fmt::format("the key is given twice in one map (first on line {}); give it once", seen->second));
      }
      stack.push_back({kv.second, path});
    }
  }
}

}  // namespace yaml_reading

namespace {

YamlValue ToValue(const YAML::Node& node) {
  YamlValue v;
  v.line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  if (node.IsScalar()) {
    v.kind = YamlValue::Kind::kScalar;
    v.scalar = node.Scalar();
  } else if (node.IsSequence()) {
    v.kind = YamlValue::Kind::kList;
    for (const YAML::Node& item : node) v.items.push_back(ToValue(item));
  } else if (node.IsMap()) {
    v.kind = YamlValue::Kind::kMap;
    for (const auto& kv : node) v.entries.push_back({kv.first.Scalar(), ToValue(kv.second)});
  }
  return v;
}

}  // namespace

const YamlValue* YamlValue::Find(const std::string& key) const {
  for (const auto& [name, value] : entries) {
    if (name == key) return &value;
  }
  return nullptr;
}

YamlValue LoadYamlValue(const std::string& text, const std::string& source) {
  const YAML::Node doc = yaml_reading::LoadSingleDocument(text, source);
  yaml_reading::CheckDocument(doc, source);
  return ToValue(doc);
}

}  // namespace bagflow::network
