#include "deck/record_doc.hpp"

namespace linkfem {

namespace {
std::vector<std::vector<RecordDoc> (*)()>& makers() {
  static std::vector<std::vector<RecordDoc> (*)()> m;  // filled during static initialisation
  return m;
}
}  // namespace

bool register_record_docs(std::vector<RecordDoc> (*make)()) {
  makers().push_back(make);
  return true;
}

std::vector<RecordDoc> record_docs() {
  std::vector<RecordDoc> out;
  for (auto* make : makers())
    for (auto& d : make()) out.push_back(std::move(d));
  return out;
}

const RecordDoc* find_record_doc(const std::vector<RecordDoc>& docs, const std::string& keyword) {
  for (const auto& d : docs)
    if (d.keyword == keyword) return &d;
  return nullptr;
}

}  // namespace linkfem
