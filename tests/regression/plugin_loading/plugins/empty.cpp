// A plug-in that registers nothing.
#include "registry/plugin_api.hpp"

LINKFEM_PLUGIN() {}
