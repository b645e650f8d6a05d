#include "registry/plugin_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <deque>
#include <filesystem>
#include <set>

#include "registry/material_registry.hpp"
#include "registry/plugin_api.hpp"

namespace linkfem {

namespace {

namespace fs = std::filesystem;

// Process-wide, like the dynamic loader's own table it mirrors: a file opened
// once stays open, so a second Plugin record (or --plugin) naming the same
// file must find it here rather than register its materials again.
// A deque, so that the references load_plugin() returns stay valid.
std::deque<LoadedPlugin>& loaded() {
  static std::deque<LoadedPlugin> list;
  return list;
}

std::string version_part(const std::string& tag) {
  return tag.substr(0, tag.find(' '));
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

const char* linkfem_abi_tag() {
  return LINKFEM_PLUGIN_ABI_TAG;
}

std::vector<std::string> plugin_search_path() {
  std::vector<std::string> dirs;
  const char* env = std::getenv(kPluginPathVariable);
  if (!env) return dirs;
  const std::string s = env;
  size_t start = 0;
  while (start <= s.size()) {
    size_t end = s.find(':', start);
    if (end == std::string::npos) end = s.size();
    if (end > start) dirs.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return dirs;
}

std::string find_plugin(const std::string& name, const std::string& base_dir,
                        const std::vector<std::string>& search, const SourceLoc& where) {
  if (name.empty()) throw InputError(where, "empty plug-in path (expected e.g. Plugin \"libmymaterial.so\")");
  std::vector<std::string> tried;
  auto try_path = [&](const fs::path& p) {
    tried.push_back(p.lexically_normal().string());
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    // Something of that name that is no library is named as what it is, not "not found".
    if (fs::exists(st) && !fs::is_regular_file(st))
      throw InputError(where, "plug-in '" + name + "': '" + p.lexically_normal().string() + "' is " +
                                  (fs::is_directory(st) ? "a folder" : "not a regular file (a device, pipe or socket)") +
                                  ", expected a shared library (.so)");
    return is_file(p);
  };
  const fs::path n(name);
  if (n.is_absolute()) {
    if (try_path(n)) return n.lexically_normal().string();
  } else {
    const fs::path first = base_dir.empty() ? n : fs::path(base_dir) / n;
    if (try_path(first)) return first.lexically_normal().string();
    for (const auto& dir : search)
      if (try_path(fs::path(dir) / n)) return (fs::path(dir) / n).lexically_normal().string();
  }
  throw InputError(where, "plug-in '" + name + "' not found (looked for: " + joined(tried) +
                              "); give an absolute path, a path relative to the deck, or add its folder to " +
                              kPluginPathVariable);
}

const LoadedPlugin& load_plugin(const std::string& path, const SourceLoc& where) {
  std::error_code ec;
  fs::path canon = fs::canonical(path, ec);
  if (ec) throw InputError(where, "plug-in '" + path + "' cannot be opened: " + ec.message());
  const std::string p = canon.string();
  for (const auto& l : loaded())
    if (l.path == p) return l;
  auto fail = [&](const std::string& what) { return InputError(where, "plug-in '" + p + "' " + what); };

  // Not closed on the error paths either: its static initialisers have run and
  // may have left pointers into it behind (std::function targets, vtables).
  const std::vector<std::string> names_before = MaterialRegistry::instance().names();
  dlerror();
  void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw fail("cannot be loaded as a shared library: " + std::string(err ? err : "unknown error"));
  }
  if (MaterialRegistry::instance().names() != names_before)
    throw fail(
        "registered materials while it was being opened (a static LINKFEM_REGISTER_MATERIAL in a "
        "plug-in); register them in LINKFEM_PLUGIN() { LINKFEM_PLUGIN_MATERIAL(Class, \"Name\"); } instead");

  auto abi = reinterpret_cast<linkfem_plugin_abi_version_fn>(dlsym(handle, LINKFEM_PLUGIN_ABI_SYMBOL));
  if (!abi)
    throw fail("has no entry point '" LINKFEM_PLUGIN_ABI_SYMBOL
               "' (is it a LinkFEM plug-in? its source must contain LINKFEM_PLUGIN() { ... } from "
               "registry/plugin_api.hpp)");
  const char* abi_tag = abi();
  const std::string theirs = abi_tag ? abi_tag : "", ours = linkfem_abi_tag();
  if (version_part(theirs) != version_part(ours))
    throw fail("was built against LinkFEM " + version_part(theirs) + ", but this is LinkFEM " +
               version_part(ours) + ": rebuild the plug-in against this LinkFEM (find_package(LinkFEM " +
               version_part(ours) + " EXACT))");
  if (theirs != ours)
    throw fail("was built with another C++ standard library ABI ('" + theirs + "', this LinkFEM: '" + ours +
               "'): rebuild it with the compiler settings LinkFEM was built with");

  auto reg = reinterpret_cast<linkfem_plugin_register_fn>(dlsym(handle, LINKFEM_PLUGIN_REGISTER_SYMBOL));
  if (!reg)
    throw fail("has no entry point '" LINKFEM_PLUGIN_REGISTER_SYMBOL
               "' (its source must contain LINKFEM_PLUGIN() { LINKFEM_PLUGIN_MATERIAL(Class, \"Name\"); })");
  PluginContext ctx(p);
  try {
    reg(&ctx);
  } catch (const std::exception& e) {
    throw fail(std::string("failed in its registration function: ") + e.what());
  } catch (...) {
    throw fail("failed in its registration function (an exception that is not a std::exception)");
  }

  // Check everything before adding anything: a plug-in is registered whole or not at all.
  const MaterialRegistry& registry = MaterialRegistry::instance();
  if (ctx.materials().empty())
    throw fail(
        "registers no materials (its LINKFEM_PLUGIN() body has no LINKFEM_PLUGIN_MATERIAL(Class, \"Name\"))");
  std::set<std::string> seen;
  for (const auto& f : ctx.materials()) {
    if (f.name.empty() || f.name.find_first_of(" \t\r\n\"#") != std::string::npos)
      throw fail("registers a material named '" + f.name + "', which a deck cannot name (use a single word)");
    if (const MaterialFactory* other = registry.find(f.name))
      throw fail(
          "registers material '" + f.name + "', which is already registered (" +
          (other->origin == "built-in" ? std::string("built-in") : "by plug-in '" + other->origin + "'") +
          ")");
    if (!seen.insert(f.name).second) throw fail("registers material '" + f.name + "' twice");
    if (!f.params || !f.make) throw fail("material '" + f.name + "' has an empty factory");
    try {
      (void)f.params();
    } catch (const std::exception& e) {
      throw fail("material '" + f.name + "': its params() failed: " + e.what());
    }
  }
  LoadedPlugin done{p, {}};
  for (const auto& f : ctx.materials()) {
    done.materials.push_back(f.name);
    MaterialRegistry::instance().add(f);
  }
  loaded().push_back(std::move(done));
  return loaded().back();
}

const LoadedPlugin& find_and_load_plugin(const std::string& name, const std::string& base_dir,
                                         const SourceLoc& where) {
  std::string path;
  try {
    path = find_plugin(name, base_dir, plugin_search_path(), where);
  } catch (const InputError&) {
    // A bare file name already loaded from elsewhere (e.g. by --plugin) is that plug-in.
    if (fs::path(name).filename() == fs::path(name))
      for (const auto& l : loaded())
        if (fs::path(l.path).filename() == name) return l;
    throw;
  }
  return load_plugin(path, where);
}

void load_plugin_records(const std::vector<Record>& records, const std::string& deck_dir) {
  for (const Record& r : records) {
    if (r.keyword.text != "Plugin") continue;
    if (r.args.size() != 1 || r.args[0].kind != Token::Kind::String)
      throw InputError(
          r.args.empty() ? r.loc() : r.args[0].loc,
          "Plugin expects one quoted path to a shared library, e.g. Plugin \"libmymaterial.so\"");
    find_and_load_plugin(r.args[0].text, deck_dir, r.args[0].loc);
  }
}

std::vector<LoadedPlugin> loaded_plugins() {
  return {loaded().begin(), loaded().end()};
}

}  // namespace linkfem
