#include "sumo_bridge/xml.h"

#include <cctype>

namespace bagflow::sumo_bridge::internal {
namespace {

std::string XmlUnescape(std::string_view text) {
  static const std::pair<std::string_view, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    bool replaced = false;
    if (text[i] == '&') {
      for (const auto& [entity, c] : kEntities) {
        if (text.substr(i, entity.size()) == entity) {
          out.push_back(c);
          i += entity.size();
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out.push_back(text[i++]);
  }
  return out;
}

// Parses `name="value"` pairs of one tag body (the text between the element name and '>').
std::map<std::string, std::string> ParseAttributes(std::string_view body) {
  std::map<std::string, std::string> attributes;
  std::size_t i = 0;
  while (i < body.size()) {
    while (i < body.size() && (std::isspace(static_cast<unsigned char>(body[i])) || body[i] == '/')) ++i;
    const std::size_t key_start = i;
    while (i < body.size() && body[i] != '=' && !std::isspace(static_cast<unsigned char>(body[i]))) ++i;
    const std::string key(body.substr(key_start, i - key_start));
    while (i < body.size() && body[i] != '"' && body[i] != '\'') ++i;
    if (i >= body.size()) break;
    const char quote = body[i++];
    const std::size_t value_end = body.find(quote, i);
    if (value_end == std::string_view::npos) break;
    attributes[key] = XmlUnescape(body.substr(i, value_end - i));
    i = value_end + 1;
  }
  return attributes;
}

}  // namespace

std::string XmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

std::string XmlElement::Attribute(const std::string& key) const {
  const auto it = attributes.find(key);
  return it == attributes.end() ? "" : it->second;
}

std::vector<XmlElement> ScanElements(std::string_view text, const std::set<std::string>& names) {
  std::vector<XmlElement> elements;
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string_view::npos) {
    if (text.substr(i, 4) == "<!--") {
      const std::size_t end = text.find("-->", i + 4);
      if (end == std::string_view::npos) break;
      i = end + 3;
      continue;
    }
    std::size_t name_end = i + 1;
    while (name_end < text.size() && !std::isspace(static_cast<unsigned char>(text[name_end])) &&
           text[name_end] != '>' && text[name_end] != '/') {
      ++name_end;
    }
    const std::string name(text.substr(i + 1, name_end - i - 1));
    const std::size_t tag_end = text.find('>', name_end);
    if (tag_end == std::string_view::npos) break;
    if (names.contains(name)) {
      elements.push_back({name, ParseAttributes(text.substr(name_end, tag_end - name_end))});
    }
    i = tag_end + 1;
  }
  return elements;
}

}  // namespace bagflow::sumo_bridge::internal
