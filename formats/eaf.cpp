// EAF 3.0 through libxml2 (reading) and in the schema's order (writing).
#include "formats/eaf.hpp"

#include <charconv>
#include <map>
#include <memory>

#include "core/text.hpp"
#include "formats/xml_tree.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

Error malformed(const std::string& source, long line, const std::string& what) {
  ErrorPosition where = ErrorPosition::of(source);
  if (line > 0) where.line = static_cast<int>(line);
  return Error(Errc::parse_error, what, where,
               "save the document from ELAN again, or export it again");
}

std::optional<std::int64_t> milliseconds(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string xml(const std::string& text) {
  return escape_markup(text);
}

std::string origin(const std::optional<std::int64_t>& ms) {
  return ms ? " TIME_ORIGIN=\"" + std::to_string(*ms) + "\"" : "";
}

}  // namespace

const EafTier* EafDocument::tier(std::string_view id) const {
  for (const EafTier& t : tiers)
    if (t.id == id) return &t;
  return nullptr;
}

std::string EafDocument::property(std::string_view name) const {
  for (const auto& [n, v] : properties)
    if (n == name) return v;
  return "";
}

EafDocument parse_eaf(std::string_view bytes, const std::string& source) {
  const XmlRead read = read_xml(bytes, source);
  const XmlDocument& doc = read.doc;
  if (!doc) {
    const xmlError* e = xmlGetLastError();
    throw malformed(source, e ? e->line : 0,
                    std::string("not well-formed XML: ") +
                        (e && e->message ? std::string(e->message).substr(0, 200) : "unreadable"));
  }
  xmlNode* root = xmlDocGetRootElement(doc.get());
  if (!root || !xml_named(root, "ANNOTATION_DOCUMENT")) {
    throw malformed(source, root ? xmlGetLineNo(root) : 0,
                    "not an ELAN document: its root is not ANNOTATION_DOCUMENT");
  }
  EafDocument out;
  if (read.encoding_warning) out.warnings.push_back(*read.encoding_warning);
  out.author = xml_attribute(root, "AUTHOR");
  out.date = xml_attribute(root, "DATE");
  std::map<std::string, std::optional<std::int64_t>> slots;
  for_each_child(root, "HEADER", [&](xmlNode* header) {
    for_each_child(header, "MEDIA_DESCRIPTOR", [&](xmlNode* m) {
      out.media.push_back({xml_attribute(m, "MEDIA_URL"), xml_attribute(m, "MIME_TYPE"),
                           xml_attribute(m, "RELATIVE_MEDIA_URL"),
                           milliseconds(xml_attribute(m, "TIME_ORIGIN"))});
    });
    for_each_child(header, "LINKED_FILE_DESCRIPTOR", [&](xmlNode* l) {
      out.linked_files.push_back({xml_attribute(l, "LINK_URL"), xml_attribute(l, "MIME_TYPE"),
                                  xml_attribute(l, "RELATIVE_LINK_URL"),
                                  milliseconds(xml_attribute(l, "TIME_ORIGIN"))});
    });
    for_each_child(header, "PROPERTY", [&](xmlNode* p) {
      out.properties.push_back({xml_attribute(p, "NAME"), xml_text(p)});
    });
  });
  for_each_child(root, "TIME_ORDER", [&](xmlNode* order) {
    for_each_child(order, "TIME_SLOT", [&](xmlNode* slot) {
      const std::string value = xml_attribute(slot, "TIME_VALUE");
      std::optional<std::int64_t> ms = milliseconds(value);
      if (!value.empty() && !ms) {
        throw malformed(source, xmlGetLineNo(slot),
                        "time slot " + xml_attribute(slot, "TIME_SLOT_ID") + " has the value \"" +
                            value + "\", not milliseconds");
      }
      slots[xml_attribute(slot, "TIME_SLOT_ID")] = ms;
    });
  });
  for_each_child(root, "TIER", [&](xmlNode* tier) {
    EafTier& t = out.tiers.emplace_back();
    t.id = xml_attribute(tier, "TIER_ID");
    t.linguistic_type = xml_attribute(tier, "LINGUISTIC_TYPE_REF");
    t.parent = xml_attribute(tier, "PARENT_REF");
    t.annotator = xml_attribute(tier, "ANNOTATOR");
    for_each_child(tier, "ANNOTATION", [&](xmlNode* annotation) {
      for (xmlNode* a = annotation->children; a; a = a->next) {
        if (a->type != XML_ELEMENT_NODE) continue;
        EafAnnotation& e = t.annotations.emplace_back();
        e.id = xml_attribute(a, "ANNOTATION_ID");
        e.cve_ref = xml_attribute(a, "CVE_REF");
        for_each_child(a, "ANNOTATION_VALUE", [&](xmlNode* v) { e.value = xml_text(v); });
        if (xml_named(a, "ALIGNABLE_ANNOTATION")) {
          for (const char* ref : {"TIME_SLOT_REF1", "TIME_SLOT_REF2"}) {
            const std::string id = xml_attribute(a, ref);
            auto slot = slots.find(id);
            if (slot == slots.end()) {
              throw malformed(source, xmlGetLineNo(a),
                              "annotation " + e.id + " of tier " + t.id + " names time slot \"" +
                                  id + "\", which the document lacks");
            }
            (ref[13] == '1' ? e.start_ms : e.end_ms) = slot->second;
          }
        } else {
          e.ref = xml_attribute(a, "ANNOTATION_REF");
        }
      }
    });
  });
  for_each_child(root, "LINGUISTIC_TYPE", [&](xmlNode* type) {
    out.linguistic_types.push_back({xml_attribute(type, "LINGUISTIC_TYPE_ID"),
                                    xml_attribute(type, "CONTROLLED_VOCABULARY_REF"),
                                    xml_attribute(type, "TIME_ALIGNABLE") != "false"});
  });
  for_each_child(root, "CONTROLLED_VOCABULARY", [&](xmlNode* cv) {
    EafVocabulary& v = out.vocabularies.emplace_back();
    v.id = xml_attribute(cv, "CV_ID");
    for_each_child(cv, "DESCRIPTION", [&](xmlNode* d) { v.description = xml_text(d); });
    for_each_child(cv, "CV_ENTRY_ML", [&](xmlNode* entry) {
      std::string value;
      for_each_child(entry, "CVE_VALUE", [&](xmlNode* cve) {
        if (value.empty()) value = xml_text(cve);
      });
      v.entries.push_back({xml_attribute(entry, "CVE_ID"), value});
    });
  });
  return out;
}

std::string eaf_text(const EafDocument& d) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ANNOTATION_DOCUMENT AUTHOR=\"" +
                    xml(d.author) + "\" DATE=\"" + xml(d.date) +
                    "\" FORMAT=\"3.0\" VERSION=\"3.0\" "
                    "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
                    "xsi:noNamespaceSchemaLocation=\"http://www.mpi.nl/tools/elan/EAFv3.0.xsd\">\n";
  out += "    <HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\">\n";
  for (const EafMedia& m : d.media) {
    out += "        <MEDIA_DESCRIPTOR MEDIA_URL=\"" + xml(m.url) + "\" MIME_TYPE=\"" +
           xml(m.mime_type) + "\"" +
           (m.relative_url.empty() ? "" : " RELATIVE_MEDIA_URL=\"" + xml(m.relative_url) + "\"") +
           origin(m.time_origin_ms) + "/>\n";
  }
  for (const EafLinkedFile& l : d.linked_files) {
    out += "        <LINKED_FILE_DESCRIPTOR LINK_URL=\"" + xml(l.url) + "\" MIME_TYPE=\"" +
           xml(l.mime_type) + "\"" +
           (l.relative_url.empty() ? "" : " RELATIVE_LINK_URL=\"" + xml(l.relative_url) + "\"") +
           origin(l.time_origin_ms) + "/>\n";
  }
  std::size_t annotations = 0;
  for (const EafTier& t : d.tiers) annotations += t.annotations.size();
  for (const auto& [name, value] : d.properties) {
    out += "        <PROPERTY NAME=\"" + xml(name) + "\">" + xml(value) + "</PROPERTY>\n";
  }
  out += "        <PROPERTY NAME=\"lastUsedAnnotationId\">" + std::to_string(annotations) +
         "</PROPERTY>\n    </HEADER>\n    <TIME_ORDER>\n";
  // One slot per annotation end, in document order.
  std::size_t slot = 0;
  std::string tiers;
  std::size_t next_id = 0;
  std::string slots;
  for (const EafTier& t : d.tiers) {
    tiers += "    <TIER LINGUISTIC_TYPE_REF=\"" + xml(t.linguistic_type) + "\" TIER_ID=\"" +
             xml(t.id) + "\"" + (t.parent.empty() ? "" : " PARENT_REF=\"" + xml(t.parent) + "\"") +
             (t.annotator.empty() ? "" : " ANNOTATOR=\"" + xml(t.annotator) + "\"") + ">\n";
    for (const EafAnnotation& a : t.annotations) {
      const std::string start = "ts" + std::to_string(++slot), end = "ts" + std::to_string(++slot);
      slots += "        <TIME_SLOT TIME_SLOT_ID=\"" + start + "\" TIME_VALUE=\"" +
               std::to_string(a.start_ms.value_or(0)) + "\"/>\n";
      slots += "        <TIME_SLOT TIME_SLOT_ID=\"" + end + "\" TIME_VALUE=\"" +
               std::to_string(a.end_ms.value_or(0)) + "\"/>\n";
      const std::string id = a.id.empty() ? "a" + std::to_string(++next_id) : a.id;
      tiers += "        <ANNOTATION>\n            <ALIGNABLE_ANNOTATION ANNOTATION_ID=\"" +
               xml(id) + "\" TIME_SLOT_REF1=\"" + start + "\" TIME_SLOT_REF2=\"" + end + "\"" +
               (a.cve_ref.empty() ? "" : " CVE_REF=\"" + xml(a.cve_ref) + "\"") +
               ">\n                <ANNOTATION_VALUE>" + xml(a.value) +
               "</ANNOTATION_VALUE>\n            </ALIGNABLE_ANNOTATION>\n        </ANNOTATION>\n";
    }
    tiers += "    </TIER>\n";
  }
  out += slots + "    </TIME_ORDER>\n" + tiers;
  for (const EafLinguisticType& l : d.linguistic_types) {
    out +=
        "    <LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID=\"" + xml(l.id) +
        "\" TIME_ALIGNABLE=\"" + (l.time_alignable ? "true" : "false") + "\"" +
        (l.vocabulary.empty() ? "" : " CONTROLLED_VOCABULARY_REF=\"" + xml(l.vocabulary) + "\"") +
        "/>\n";
  }
  // Controlled vocabularies of EAF 2.8 and later name their language.
  out +=
      "    <LANGUAGE LANG_DEF=\"http://cdb.iso.org/lg/CDB-00130975-001\" LANG_ID=\"und\" "
      "LANG_LABEL=\"undetermined (und)\"/>\n";
  out +=
      "    <CONSTRAINT DESCRIPTION=\"Time subdivision of parent annotation's time interval, no "
      "time gaps allowed within this interval\" STEREOTYPE=\"Time_Subdivision\"/>\n"
      "    <CONSTRAINT DESCRIPTION=\"Symbolic subdivision of a parent annotation. Annotations "
      "cannot be time-aligned\" STEREOTYPE=\"Symbolic_Subdivision\"/>\n"
      "    <CONSTRAINT DESCRIPTION=\"1-1 association with a parent annotation\" "
      "STEREOTYPE=\"Symbolic_Association\"/>\n"
      "    <CONSTRAINT DESCRIPTION=\"Time alignable annotations within the parent annotation's "
      "time interval, gaps are allowed\" STEREOTYPE=\"Included_In\"/>\n";
  for (const EafVocabulary& v : d.vocabularies) {
    out += "    <CONTROLLED_VOCABULARY CV_ID=\"" + xml(v.id) +
           "\">\n        <DESCRIPTION LANG_REF=\"und\">" + xml(v.description) + "</DESCRIPTION>\n";
    for (const auto& [id, value] : v.entries) {
      out += "        <CV_ENTRY_ML CVE_ID=\"" + xml(id) +
             "\">\n            <CVE_VALUE LANG_REF=\"und\">" + xml(value) +
             "</CVE_VALUE>\n        </CV_ENTRY_ML>\n";
    }
    out += "    </CONTROLLED_VOCABULARY>\n";
  }
  out += "</ANNOTATION_DOCUMENT>\n";
  return out;
}

}  // namespace swh::formats
