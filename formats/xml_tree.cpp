#include "formats/xml_tree.hpp"

#include <algorithm>
#include <cctype>

#include "core/text_encoding.hpp"

namespace swh::formats {

namespace {

// The encoding the XML declaration names, lower-cased; "" when there is none (UTF-8 then, or
// UTF-16 by its byte-order mark).
std::string declared_encoding(std::string_view bytes) {
  if (!bytes.starts_with("<?xml")) return "";
  const std::string_view declaration = bytes.substr(0, bytes.find("?>"));
  const std::size_t key = declaration.find("encoding");
  if (key == std::string_view::npos) return "";
  const std::size_t quote = declaration.find_first_of("\"'", key);
  if (quote == std::string_view::npos) return "";
  const std::size_t end = declaration.find(declaration[quote], quote + 1);
  if (end == std::string_view::npos) return "";
  std::string name(declaration.substr(quote + 1, end - quote - 1));
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

bool claims_utf8(std::string_view bytes) {
  // A byte-order mark of UTF-16 or UTF-32 (or their NULs) is libxml2's to read.
  if (bytes.starts_with("\xFF\xFE") || bytes.starts_with("\xFE\xFF") ||
      bytes.substr(0, 4).find('\0') != std::string_view::npos)
    return false;
  const std::string name = declared_encoding(bytes);
  return name.empty() || name == "utf-8" || name == "utf8";
}

}  // namespace

XmlRead read_xml(std::string_view bytes, const std::string& source, int options) {
  XmlRead read;
  std::string repaired;
  if (claims_utf8(bytes)) {
    if (const std::optional<std::size_t> bad = first_non_utf8_byte(bytes)) {
      const std::size_t line =
          1 + static_cast<std::size_t>(
                  std::count(bytes.begin(), bytes.begin() + static_cast<long>(*bad), '\n'));
      read.encoding_warning = "the document is not the UTF-8 it says it is (first at byte " +
                              std::to_string(*bad) + ", line " + std::to_string(line) +
                              "): its other bytes were read as Windows-1252";
      repaired = mostly_utf8_to_utf8(bytes);
      bytes = repaired;
    }
  }
  // No network access and no entity expansion: a document cannot make swh read other files.
  read.doc.reset(xmlReadMemory(
      bytes.data(), static_cast<int>(bytes.size()), source.c_str(), nullptr,
      XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_NOCDATA | options));
  return read;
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
