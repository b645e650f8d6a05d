// A plug-in whose registration function throws.
#include <stdexcept>

#include "registry/plugin_api.hpp"

LINKFEM_PLUGIN() {
  throw std::runtime_error("cannot read my calibration table");
}
