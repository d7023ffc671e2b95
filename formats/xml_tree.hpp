// libxml2 as swh's readers of outside XML use it (EAF, the iXML chunk of a WAV): a document that
// frees itself, parsed without network access or entity expansion, and the few lookups they need.
#pragma once

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace swh::formats {

using XmlDocument = std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)>;

struct XmlRead {
  XmlDocument doc{nullptr, xmlFreeDoc};  // null when libxml2 cannot read it (xmlGetLastError())
  // Set when the document says (or XML assumes) UTF-8 but holds other bytes, which were read as
  // Windows-1252: where the first one is, for the reader's warnings.
  std::optional<std::string> encoding_warning;
};

// The parsed document. `options` adds to the safe ones, e.g. XML_PARSE_RECOVER for what
// recorders write. A document in an encoding it declares (ISO-8859-1, UTF-16 with its mark) is
// libxml2's to read; one that claims UTF-8 but is not is repaired (mostly_utf8_to_utf8) and
// warned of, as capture software's other text.
XmlRead read_xml(std::string_view bytes, const std::string& source, int options = 0);

bool xml_named(const xmlNode* node, const char* name);
std::string xml_attribute(xmlNode* node, const char* name);  // "" when absent
std::string xml_text(xmlNode* node);  // the text inside, entities and CDATA resolved
// The first element of this name at or below `node`, in document order; nullptr when none.
xmlNode* first_element(xmlNode* node, const char* name);

template <typename Visit>
void for_each_child(xmlNode* parent, const char* name, Visit visit) {
  for (xmlNode* n = parent->children; n; n = n->next)
    if (xml_named(n, name)) visit(n);
}

}  // namespace swh::formats
