// ELAN's annotation format (EAF 3.0, www.mpi.nl/tools/elan/EAFv3.0.xsd) as swh reads and
// writes it: media and linked files with their time origins, time slots in milliseconds,
// tiers of time-aligned and referring annotations, controlled vocabularies. Read with libxml2
// (no network, no entity expansion); written in the schema's element order.
//
//   EafDocument doc = parse_eaf(read_file("sample.eaf"), "sample.eaf");
//   for (const EafTier& t : doc.tiers) t.annotations[0].value;
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swh::formats {

struct EafMedia {
  std::string url, mime_type, relative_url;
  std::optional<std::int64_t> time_origin_ms;  // the media's time at the document's 0
};

struct EafLinkedFile {
  std::string url, mime_type, relative_url;
  std::optional<std::int64_t> time_origin_ms;
};

struct EafAnnotation {
  std::string id;
  std::optional<std::int64_t> start_ms, end_ms;  // none: an unaligned slot, or a reference
  std::string value;
  std::string cve_ref;  // the controlled-vocabulary entry, when chosen from one
  std::string ref;      // a referring annotation's parent
};

struct EafTier {
  std::string id, linguistic_type, parent, annotator;
  std::vector<EafAnnotation> annotations;
};

struct EafVocabulary {
  std::string id, description;
  std::vector<std::pair<std::string, std::string>> entries;  // id, value
};

struct EafLinguisticType {
  std::string id, vocabulary;  // the controlled vocabulary its tiers use, if any
  bool time_alignable = true;
};

struct EafDocument {
  std::string author, date;
  std::vector<EafMedia> media;
  std::vector<EafLinkedFile> linked_files;
  std::vector<std::pair<std::string, std::string>> properties;  // name, value
  std::vector<EafTier> tiers;
  std::vector<EafLinguisticType> linguistic_types;
  std::vector<EafVocabulary> vocabularies;
  std::vector<std::string> warnings;  // what was read though it looked wrong (an encoding)
  const EafTier* tier(std::string_view id) const;     // nullptr when absent
  std::string property(std::string_view name) const;  // empty when absent
};

// Throws swh::Error (parse_error, with the line) for text that is not well-formed XML or not an
// ANNOTATION_DOCUMENT, an annotation naming a time slot the document lacks, or a time slot
// whose value is not a number.
EafDocument parse_eaf(std::string_view bytes, const std::string& source);

// EAF 3.0 text (UTF-8). Time slots are made from the annotations' times (each annotation's
// start_ms and end_ms must be set); ids are assigned when empty.
std::string eaf_text(const EafDocument& document);

}  // namespace swh::formats
