#pragma once
/// \file
/// Internal to sumo_bridge: the little XML the export needs — escaping attribute values when writing SUMO's
/// input files, and scanning the start tags of netconvert's flat, machine-written output. Not a general
/// parser.

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace bagflow::sumo_bridge::internal {

/// `text` with &, <, >, " and ' replaced by entities, for an attribute value.
std::string XmlEscape(std::string_view text);

/// One start tag (or empty-element tag) with its attributes, entities decoded.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  /// The attribute's value, or "" when absent.
  std::string Attribute(const std::string& key) const;
};

/// Every start tag in `text` whose name is in `names`, in document order; comments are skipped.
std::vector<XmlElement> ScanElements(std::string_view text, const std::set<std::string>& names);

}  // namespace bagflow::sumo_bridge::internal
