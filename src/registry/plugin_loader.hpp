#pragma once
/// Loading material plug-ins (shared libraries built against an installed
/// LinkFEM, see src/registry/plugin_api.hpp and docs/writing-a-material.md).
/// A plug-in is opened once per process and never closed: the factories and
/// the vtables of the materials it made live in its code.
#include <string>
#include <vector>

#include "deck/record.hpp"
#include "util/error.hpp"

namespace linkfem {

/// The environment variable holding extra folders to look for plug-ins in
/// (':'-separated, like LD_LIBRARY_PATH).
inline constexpr const char* kPluginPathVariable = "LINKFEM_PLUGIN_PATH";

struct LoadedPlugin {
  std::string path;                    ///< canonical path of the shared library
  std::vector<std::string> materials;  ///< deck names it registered, in its order
};

/// The folders of LINKFEM_PLUGIN_PATH, in order (empty entries dropped).
std::vector<std::string> plugin_search_path();

/// Where the plug-in `name` is: an absolute name as it is; otherwise
/// base_dir/name (base_dir: the deck's folder, or "" for the working
/// directory), then dir/name for each dir of `search`. The first regular file
/// wins. Throws InputError at `where` listing every place looked at.
std::string find_plugin(const std::string& name, const std::string& base_dir,
                        const std::vector<std::string>& search, const SourceLoc& where);

/// Open the plug-in at `path` (RTLD_NOW | RTLD_LOCAL), check that it was built
/// against this LinkFEM version, call its registration function and add the
/// materials it registered, all or none. Loading the same file again is a
/// no-op that returns the first load. Throws InputError at `where`, naming
/// the plug-in, for: a file that is not a loadable shared library, a missing
/// entry point, another LinkFEM version, a material name already registered
/// (built-in or by another plug-in) or registered twice, or a registration
/// function that throws.
const LoadedPlugin& load_plugin(const std::string& path, const SourceLoc& where);

/// find_plugin() then load_plugin() with LINKFEM_PLUGIN_PATH as the search path.
/// A bare file name that is found nowhere but names a plug-in already loaded
/// (e.g. with --plugin DIR/libx.so) is that plug-in.
const LoadedPlugin& find_and_load_plugin(const std::string& name, const std::string& base_dir,
                                         const SourceLoc& where);

/// Load the plug-in of every `Plugin "PATH"` record of a deck, in file order,
/// PATH resolved by find_plugin() against the deck's folder, then
/// LINKFEM_PLUGIN_PATH. Errors point at the record (or its path token).
void load_plugin_records(const std::vector<Record>& records, const std::string& deck_dir);

/// The plug-ins loaded so far in this process, in load order.
std::vector<LoadedPlugin> loaded_plugins();

/// The ABI tag this LinkFEM was compiled with (LINKFEM_PLUGIN_ABI_TAG).
const char* linkfem_abi_tag();

}  // namespace linkfem
