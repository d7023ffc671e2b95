// The catalog's alignments: words, phones and phrases of each run, appended as history.
#include "store/catalog.hpp"

namespace swh::store {

std::int64_t Catalog::add_alignment(const AlignmentRecord& a,
                                    const std::vector<AlignedWordRecord>& words,
                                    const std::vector<AlignedPhoneRecord>& phones,
                                    const std::vector<AlignedPhraseRecord>& phrases) {
  sqlite::Statement insert = db_.prepare(
      "INSERT INTO alignments (take_id, stream_id, aligner, text, duration_s, score, loop_score, "
      "mismatch, "
      "suspect, suspect_words, generated, note, created_at) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
  insert.bind(1, a.take_id)
      .bind(2, a.stream_id)
      .bind(3, a.aligner)
      .bind(4, a.text)
      .bind(5, a.duration_s);
  insert.bind(6, a.score)
      .bind(7, a.loop_score)
      .bind(8, a.mismatch)
      .bind(9, static_cast<std::int64_t>(a.suspect ? 1 : 0));
  insert.bind(10, a.suspect_words)
      .bind(11, a.generated)
      .bind(12, a.note)
      .bind(13, a.created_at.empty() ? utc_now() : a.created_at);
  insert.run();
  const std::int64_t id = db_.last_insert_rowid();
  sqlite::Statement word = db_.prepare(
      "INSERT INTO aligned_words (alignment_id, position, token, display, variant, pronunciation, "
      "start_s, end_s, "
      "mismatch, phrase) VALUES (?,?,?,?,?,?,?,?,?,?)");
  for (const AlignedWordRecord& w : words) {
    word.bind(1, id)
        .bind(2, static_cast<std::int64_t>(w.position))
        .bind(3, w.token)
        .bind(4, w.display);
    word.bind(5, w.variant)
        .bind(6, w.pronunciation)
        .bind(7, w.start_s)
        .bind(8, w.end_s)
        .bind(9, w.mismatch);
    word.bind(10, static_cast<std::int64_t>(w.phrase));
    word.run();
    word.reset();
  }
  sqlite::Statement phone = db_.prepare(
      "INSERT INTO aligned_phones (alignment_id, word, position, phone, start_s, end_s) VALUES "
      "(?,?,?,?,?,?)");
  for (const AlignedPhoneRecord& p : phones) {
    phone.bind(1, id)
        .bind(2, static_cast<std::int64_t>(p.word))
        .bind(3, static_cast<std::int64_t>(p.position));
    phone.bind(4, p.phone).bind(5, p.start_s).bind(6, p.end_s);
    phone.run();
    phone.reset();
  }
  sqlite::Statement phrase = db_.prepare(
      "INSERT INTO aligned_phrases (alignment_id, position, edge_id, text, start_s, end_s, "
      "first_word, last_word) "
      "VALUES (?,?,?,?,?,?,?,?)");
  for (const AlignedPhraseRecord& p : phrases) {
    phrase.bind(1, id)
        .bind(2, static_cast<std::int64_t>(p.position))
        .bind(3, p.edge_id)
        .bind(4, p.text);
    phrase.bind(5, p.start_s).bind(6, p.end_s).bind(7, static_cast<std::int64_t>(p.first_word));
    phrase.bind(8, static_cast<std::int64_t>(p.last_word));
    phrase.run();
    phrase.reset();
  }
  return id;
}

std::optional<AlignmentRecord> Catalog::latest_alignment(std::int64_t take_id) {
  sqlite::Statement query = db_.prepare(
      "SELECT id, take_id, stream_id, aligner, text, duration_s, score, loop_score, mismatch, "
      "suspect, "
      "suspect_words, generated, note, created_at FROM alignments WHERE take_id = ? ORDER BY id "
      "DESC LIMIT 1");
  query.bind(1, take_id);
  if (!query.step()) return std::nullopt;
  AlignmentRecord a;
  a.id = query.column_int(0);
  a.take_id = query.column_int(1);
  a.stream_id = query.column_int(2);
  a.aligner = query.column_text(3);
  a.text = query.column_text(4);
  a.duration_s = query.column_double(5);
  a.score = query.column_double(6);
  a.loop_score = query.column_double(7);
  a.mismatch = query.column_double(8);
  a.suspect = query.column_int(9) != 0;
  a.suspect_words = query.column_text(10);
  a.generated = query.column_text(11);
  a.note = query.column_text(12);
  a.created_at = query.column_text(13);
  return a;
}

namespace {

// Every row a query over one alignment's id returns, each made into a record by `record`.
template <typename Record, typename Make>
std::vector<Record> rows_of_alignment(sqlite::Database& db, const char* sql,
                                      std::int64_t alignment_id, Make record) {
  sqlite::Statement query = db.prepare(sql);
  query.bind(1, alignment_id);
  std::vector<Record> out;
  while (query.step()) out.push_back(record(query));
  return out;
}

int int_column(const sqlite::Statement& row, int column) {
  return static_cast<int>(row.column_int(column));
}

}  // namespace

std::vector<AlignedWordRecord> Catalog::aligned_words(std::int64_t alignment_id) {
  return rows_of_alignment<AlignedWordRecord>(
      db_,
      "SELECT position, token, display, variant, pronunciation, start_s, end_s, mismatch, phrase "
      "FROM aligned_words WHERE alignment_id = ? ORDER BY position",
      alignment_id, [](const sqlite::Statement& row) {
        return AlignedWordRecord{int_column(row, 0),   row.column_text(1),   row.column_text(2),
                                 row.column_text(3),   row.column_text(4),   row.column_double(5),
                                 row.column_double(6), row.column_double(7), int_column(row, 8)};
      });
}

std::vector<AlignedPhoneRecord> Catalog::aligned_phones(std::int64_t alignment_id) {
  return rows_of_alignment<AlignedPhoneRecord>(
      db_,
      "SELECT word, position, phone, start_s, end_s FROM aligned_phones WHERE alignment_id = ? "
      "ORDER BY word, position",
      alignment_id, [](const sqlite::Statement& row) {
        return AlignedPhoneRecord{int_column(row, 0), int_column(row, 1), row.column_text(2),
                                  row.column_double(3), row.column_double(4)};
      });
}

std::vector<AlignedPhraseRecord> Catalog::aligned_phrases(std::int64_t alignment_id) {
  return rows_of_alignment<AlignedPhraseRecord>(
      db_,
      "SELECT position, edge_id, text, start_s, end_s, first_word, last_word FROM aligned_phrases "
      "WHERE alignment_id = ? ORDER BY position",
      alignment_id, [](const sqlite::Statement& row) {
        return AlignedPhraseRecord{int_column(row, 0),   row.column_text(1),   row.column_text(2),
                                   row.column_double(3), row.column_double(4), int_column(row, 5),
                                   int_column(row, 6)};
      });
}

}  // namespace swh::store
