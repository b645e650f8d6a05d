// A plug-in that registers a name a built-in material already has.
#include "materials/link_elastic.hpp"
#include "registry/plugin_api.hpp"

LINKFEM_PLUGIN() {
  LINKFEM_PLUGIN_MATERIAL(linkfem::LinkElastic, "LinkElastic");
}
