#include "formats/xml_tree.hpp"

namespace swh::formats {

XmlDocument read_xml(std::string_view bytes, const std::string& source, int options) {
  // No network access and no entity expansion: a document cannot make swh read other files.
  return XmlDocument(
      xmlReadMemory(
          bytes.data(), static_cast<int>(bytes.size()), source.c_str(), nullptr,
          XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_NOCDATA | options),
      xmlFreeDoc);
}

bool xml_named(const xmlNode* node, const char* name) {
  return node->type == XML_ELEMENT_NODE &&
         xmlStrcmp(node->name, reinterpret_cast<const xmlChar*>(name)) == 0;
}

std::string xml_attribute(xmlNode* node, const char* name) {
  xmlChar* value = xmlGetProp(node, reinterpret_cast<const xmlChar*>(name));
  if (!value) return "";
  std::string out(reinterpret_cast<const char*>(value));
  xmlFree(value);
  return out;
}

std::string xml_text(xmlNode* node) {
  xmlChar* value = xmlNodeGetContent(node);
  if (!value) return "";
  std::string out(reinterpret_cast<const char*>(value));
  xmlFree(value);
  return out;
}

xmlNode* first_element(xmlNode* node, const char* name) {
  for (; node; node = node->next) {
    if (node->type != XML_ELEMENT_NODE) continue;
    if (xml_named(node, name)) return node;
    if (xmlNode* below = first_element(node->children, name)) return below;
  }
  return nullptr;
}

}  // namespace swh::formats
