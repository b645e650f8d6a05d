// A plug-in that claims to be built against another LinkFEM version.
#include "registry/plugin_api.hpp"

extern "C" __attribute__((visibility("default"))) const char* linkfem_plugin_abi_version() {
  return "0.0.1 " LINKFEM_PLUGIN_CXXABI_;
}
extern "C" __attribute__((visibility("default"))) void linkfem_plugin_register(linkfem::PluginContext*) {}
