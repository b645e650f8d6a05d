#pragma once
/// What a LinkFEM plug-in includes: a shared library that adds link materials
/// without touching the project. A plug-in's .cpp implements LinkMaterial
/// (materials/link_material.hpp, the interface the built-in materials use) and
/// ends with its one registration function:
///
///   LINKFEM_PLUGIN() {
///     LINKFEM_PLUGIN_MATERIAL(MohrCoulombDamage, "MohrCoulombDamage");
///   }
///
/// LINKFEM_PLUGIN() defines the two exported C entry points the loader looks
/// for (src/registry/plugin_loader.hpp): linkfem_plugin_abi_version(), which
/// returns the LinkFEM version and C++ library ABI the plug-in was compiled
/// against, and linkfem_plugin_register(), the body written after the macro.
/// LINKFEM_PLUGIN_MATERIAL builds its factory with MaterialFactory::of<Class>,
/// exactly as LINKFEM_REGISTER_MATERIAL does for built-in materials; the
/// loader then adds it to the same MaterialRegistry, with the plug-in's path as
/// its origin. Do not use LINKFEM_REGISTER_MATERIAL in a plug-in: a static
/// registrar runs while the library is being opened, before the loader can
/// name the plug-in in an error.
#include <string>
#include <utility>
#include <vector>

#include "registry/material_registry.hpp"

#ifndef LINKFEM_VERSION
#error "LINKFEM_VERSION undefined: build the plug-in with find_package(LinkFEM), linking LinkFEM::linkfem"
#endif

#define LINKFEM_PLUGIN_STR2_(x) #x
#define LINKFEM_PLUGIN_STR_(x) LINKFEM_PLUGIN_STR2_(x)
#if defined(_GLIBCXX_USE_CXX11_ABI)
#define LINKFEM_PLUGIN_CXXABI_ "cxx11abi=" LINKFEM_PLUGIN_STR_(_GLIBCXX_USE_CXX11_ABI)
#else
#define LINKFEM_PLUGIN_CXXABI_ "cxx11abi=none"
#endif

/// The ABI tag baked into a plug-in at its compile time, and into LinkFEM at
/// its own: "VERSION ABI", e.g. "0.1.0 cxx11abi=1". std::string and
/// std::function cross the plug-in boundary, so the standard library's string
/// ABI must match as well as the LinkFEM version.
#define LINKFEM_PLUGIN_ABI_TAG LINKFEM_VERSION " " LINKFEM_PLUGIN_CXXABI_

namespace linkfem {

/// Handed to a plug-in's registration function. It only collects factories;
/// the loader checks them (names clashing with registered materials or with
/// each other) and adds them all to the registry, or none, after the function
/// has returned. Nothing here throws, so no exception has to cross the C
/// entry point.
class PluginContext {
 public:
  explicit PluginContext(std::string origin) : origin_(std::move(origin)) {}

  /// Queue a material factory; its origin is set to this plug-in's path.
  void add_material(MaterialFactory f) {
    f.origin = origin_;
    materials_.push_back(std::move(f));
  }
  /// Queue the factory of class M (static params(), constructor from ParamValues).
  template <class M>
  void add_material(const std::string& name) {
    add_material(MaterialFactory::of<M>(name));
  }

  /// The plug-in's path as the loader resolved it.
  const std::string& origin() const { return origin_; }
  const std::vector<MaterialFactory>& materials() const { return materials_; }

 private:
  std::string origin_;
  std::vector<MaterialFactory> materials_;
};

}  // namespace linkfem

/// Names of the two entry points (the loader looks them up by these).
#define LINKFEM_PLUGIN_ABI_SYMBOL "linkfem_plugin_abi_version"
#define LINKFEM_PLUGIN_REGISTER_SYMBOL "linkfem_plugin_register"

extern "C" {
using linkfem_plugin_abi_version_fn = const char* (*)();
using linkfem_plugin_register_fn = void (*)(linkfem::PluginContext*);
}

/// Defines both entry points; the braces that follow are the body of the
/// registration function (which sees its context as `linkfem_plugin_context`).
#define LINKFEM_PLUGIN()                                                                    \
  extern "C" __attribute__((visibility("default"))) const char* linkfem_plugin_abi_version() { \
    return LINKFEM_PLUGIN_ABI_TAG;                                                          \
  }                                                                                         \
  extern "C" __attribute__((visibility("default"))) void linkfem_plugin_register(           \
      ::linkfem::PluginContext* linkfem_plugin_context)

/// Inside LINKFEM_PLUGIN() { ... }: register material class Class under the
/// deck name Name, the way LINKFEM_REGISTER_MATERIAL registers a built-in one.
#define LINKFEM_PLUGIN_MATERIAL(Class, Name) linkfem_plugin_context->add_material<Class>(Name)
