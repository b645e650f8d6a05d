#include "fem/history.hpp"

namespace linkfem {

HistoryStore::HistoryStore(const Model& model) {
  offset_.assign(model.links.size() + 1, 0);
  for (size_t e = 0; e < model.links.size(); ++e)
    offset_[e + 1] = offset_[e] + model.links[e].material->history_size();
  committed_.assign(offset_.back(), 0.0);
  for (size_t e = 0; e < model.links.size(); ++e)
    if (size(e) > 0) model.links[e].material->init_history(committed_.data() + offset_[e]);
  trial_ = previous_ = committed_;
}

}  // namespace linkfem
