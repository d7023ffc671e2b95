// The catalog's proposals for analysts, appended as runs of the proposer (tables
// proposal_runs, proposals).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/annotation_action.hpp"
#include "store/annotation_kind.hpp"
#include "store/catalog_part.hpp"

namespace swh::store {

// One run of the proposer over a take: what it read and which version proposed.
struct ProposalRunRecord {
  std::int64_t id = 0;
  std::int64_t take_id = 0;
  std::int64_t alignment_id = 0;  // the phrases proposed within
  std::string algorithm;          // review::kProposerVersion
  std::string inputs;             // JSON: what was read (alignment, streams by SHA-256)
  std::string note;
  std::string created_at;
};

// A proposed point or span for analysts. Its state is derived from the analysts' changes to
// the annotation item made of it: "proposed" until one confirms, moves or rejects it.
struct ProposalRecord {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  AnnotationKind kind = AnnotationKind::pitch_accent;  // not gesture_class or note
  int phrase = -1;    // position in the alignment's phrases; -1 when outside every phrase
  std::string side;   // "left", "right"; empty for speech
  std::string label;  // the word of an accent; a phase's name (preparation, stroke, ...)
  double time_s = 0, end_s = 0;  // on the take's clock (its audio); equal for points
  double score = 0;              // 0–1
  int rank = 0;                  // 1 = the best of its kind in its phrase
  int gesture = -1;              // the stroke and phases of one gesture share it
  std::string details;           // JSON: the parts of the score, landmark flags
  // Derived: the latest change's action; none while it is as proposed.
  std::optional<AnnotationAction> state;
};

// Proposal runs are history: each appends one with its proposals.
class ProposalTable : public CatalogPart {
 public:
  using CatalogPart::CatalogPart;

  std::int64_t add_run(const ProposalRunRecord& run, const std::vector<ProposalRecord>& proposals);
  std::optional<ProposalRunRecord> latest_run(std::int64_t take_id);
  std::vector<ProposalRecord> of_run(std::int64_t run_id);  // by kind, phrase, rank, time
  std::optional<ProposalRecord> find(std::int64_t proposal_id);
};

}  // namespace swh::store
