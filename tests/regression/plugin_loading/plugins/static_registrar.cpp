// A plug-in that (wrongly) uses the built-in materials' static registrar.
#include "materials/link_elastic.hpp"
#include "registry/plugin_api.hpp"

namespace {
using StaticElastic = linkfem::LinkElastic;
LINKFEM_REGISTER_MATERIAL(StaticElastic, "StaticElasticFromPlugin");
}  // namespace

LINKFEM_PLUGIN() {
  LINKFEM_PLUGIN_MATERIAL(linkfem::LinkElastic, "AnotherElasticFromPlugin");
}
