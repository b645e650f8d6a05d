// A plug-in with the version entry point but no registration function.
#include "registry/plugin_api.hpp"

extern "C" __attribute__((visibility("default"))) const char* linkfem_plugin_abi_version() {
  return LINKFEM_PLUGIN_ABI_TAG;
}
