// The session store on disk: immutable raw media named by their SHA-256 and made read-only
// once written, beside the catalog that records what they are.
//
//   STORE/catalog.sqlite            the catalog (store/catalog.hpp), WAL
//   STORE/objects/ab/ab12…ef        one raw file per distinct content, mode 0444
//   STORE/partial/                  copies in progress; what is left here was interrupted
//
// A file enters the store by being copied into partial/ while it is hashed, flushed to disk,
// made read-only and renamed to its hash: a crash leaves either nothing, a partial copy, or a
// whole object, never a damaged object under a hash name.
//
//   Store store = Store::open(resolve_store_location(flag).root, Store::Mode::create);
//   StoredObject wav = store.put("/drop/S01_L003_T02/S01_L003_T02.wav");
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "store/catalog.hpp"

namespace swh::store {

struct StoreLocation {
  std::string root;
  std::string
      source;  // "--store", "SWH_STORE", "config file /home/op/.config/swh/swh.conf", "default"
};

// `--store` if given; else the SWH_STORE environment variable; else `store = PATH` in the
// config file ($SWH_CONFIG, or $XDG_CONFIG_HOME/swh/swh.conf, or ~/.config/swh/swh.conf);
// else $XDG_DATA_HOME/swh/store or ~/.local/share/swh/store. Throws swh::Error
// (parse_error with the line) for a config file it cannot read.
StoreLocation resolve_store_location(const std::optional<std::string>& flag);
// The config file's text: `store = PATH` lines, `#` comments; the last `store` wins. Throws
// swh::Error (parse_error with `source` and the line) for anything else.
std::optional<std::string> parse_store_config(std::string_view text, const std::string& source);

struct StoredObject {
  std::string sha256;
  std::int64_t size = 0;
  std::string path;  // relative to the store root
  bool already_stored = false;
};

struct StoreProblem {
  std::string what;  // "missing object", "damaged object", "unregistered object", ...
  std::string path;
  std::string explanation;  // why it is there, or what to do
};

struct StoreCheck {
  std::size_t objects = 0, streams = 0, takes = 0;
  std::vector<StoreProblem> problems;   // inconsistencies: the store is not sound
  std::vector<StoreProblem> explained;  // leftovers of an interrupted ingest, with their reason
  bool sound() const { return problems.empty(); }
};

class Store {
 public:
  enum class Mode { read_only, read_write, create };
  // Throws swh::Error: not_found (no store there, unless `create`), io_error.
  static Store open(const std::string& root, Mode mode);

  const std::string& root() const { return root_; }
  store::Catalog& catalog() { return catalog_; }
  std::string absolute(const std::string& relative) const;  // of an object's stored path

  // Copies a file in under its content hash (or finds it already there). `progress` is told
  // the bytes copied so far. Throws swh::Error: not_found, io_error, conflict (the file
  // changed while it was copied: still being written).
  StoredObject put(const std::string& source,
                   const std::function<void(std::int64_t)>& progress = {});
  // Stores bytes swh made itself (a skeleton solved from markers) as put() stores a file.
  // Throws swh::Error (io_error).
  StoredObject put_bytes(std::string_view bytes);
  // What put() would name the file, without copying it.
  static std::string hash_file(const std::string& path);

  // Removes partial copies left by interrupted ingests (when no ingest is running); returns
  // how many.
  std::size_t clear_partial_copies();
  // Every catalogued object present with its size (and hash, when `rehash`), every stream's
  // object catalogued, every object on disk catalogued or explained.
  StoreCheck check(bool rehash);

 private:
  // The partial copy, complete and flushed, renamed to its object's place (or removed when
  // that object is already there).
  StoredObject finish_partial(const std::string& partial, const std::string& sha256,
                              std::int64_t size);
  Store(std::string root, store::Catalog catalog)
      : root_(std::move(root)), catalog_(std::move(catalog)) {}
  std::string root_;
  store::Catalog catalog_;
};

}  // namespace swh::store
