// libxml2 as swh's readers of outside XML use it (EAF, the iXML chunk of a WAV): a document that
// frees itself, parsed without network access or entity expansion, and the few lookups they need.
#pragma once

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <memory>
#include <string>
#include <string_view>

namespace swh::formats {

using XmlDocument = std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)>;

// The parsed document, or a null one when libxml2 cannot read it (xmlGetLastError() says why).
// `options` adds to the safe ones, e.g. XML_PARSE_RECOVER for what recorders write.
XmlDocument read_xml(std::string_view bytes, const std::string& source, int options = 0);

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
