#pragma once
/// The reference text of a deck record, kept next to the code that parses it, so
/// `linkfem --list --markdown` (docs/deck-reference.md) prints what the parser accepts.
#include <string>
#include <utility>
#include <vector>

#include "deck/params.hpp"

namespace linkfem {

struct RecordDoc {
  std::string keyword;  ///< "Load"
  std::string form;     ///< the record's shape, e.g. `Load TYPE key value ...`
  std::string doc;      ///< what it does, one or two sentences
  /// Its keys, per type word ("" for a record without one).
  std::vector<std::pair<std::string, ParamSpec>> types;
  /// Keys a ParamSpec cannot express (lists of any length): name, values, meaning.
  std::vector<std::vector<std::string>> extra_keys;
};

/// Every registered record description, in registration order.
std::vector<RecordDoc> record_docs();
const RecordDoc* find_record_doc(const std::vector<RecordDoc>& docs, const std::string& keyword);

/// Registers the descriptions of a group of records, made on demand; returns true
/// (for a static initialiser).
bool register_record_docs(std::vector<RecordDoc> (*make)());

}  // namespace linkfem

#define LINKFEM_REGISTER_RECORD_DOCS(tag, make) \
  static const bool linkfem_registered_record_docs_##tag [[maybe_unused]] = ::linkfem::register_record_docs(make)
