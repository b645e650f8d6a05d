#include "app/linkfem_options.hpp"

#include <cctype>
#include <stdexcept>

#include "util/error.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {

namespace {

/// The values an option accepts, as the reference's value column shows them.
std::string value_text(const AnyOption& o) {
  if (std::holds_alternative<const BoolOption*>(o)) return "true|false";
  if (auto* w = std::get_if<const WordOption*>(&o)) {
    std::string s;
    for (const char* v : (*w)->words) s += (s.empty() ? "" : "|") + std::string(v);
    return s;
  }
  if (auto* i = std::get_if<const IntegerOption*>(&o)) return (*i)->value;
  return std::get<const RealOption*>(o)->value;
}

/// The reference's default column, made from the value the reader falls back on.
std::string default_text(const AnyOption& o) {
  if (auto* b = std::get_if<const BoolOption*>(&o)) {
    const BoolOption& d = **b;
    const std::string v = d.fallback ? "true" : "false";
    if (d.true_up_to_dofs < 0) return v;
    return "true up to " + std::to_string(d.true_up_to_dofs) + " DOFs" + (d.fallback ? "" : ", false above");
  }
  if (auto* w = std::get_if<const WordOption*>(&o)) return (*w)->fallback;
  if (auto* i = std::get_if<const IntegerOption*>(&o))
    return (*i)->fallback ? std::to_string(*(*i)->fallback) : (*i)->unset;
  return default_number(std::get<const RealOption*>(o)->fallback);
}

CommandFlag as_flag(const AnyOption& o) {
  const std::string range = option_range(o);
  const char* help = std::visit([](auto* p) { return p->help; }, o);
  return {option_name(o), value_text(o), default_text(o), std::string(help) + (range.empty() ? "" : "; " + range),
          {}};
}

}  // namespace

CommandSpec linkfem_options_spec() {
  CommandSpec spec{"", "linkfem ... -linkfem_NAME VALUE", "LinkFEM's own options in the PETSc options database, "
                   "given to any command that runs under PETSc (a deck, sweep, calibrate); a misspelt name or a "
                   "value out of range stops the run before any work.", {}, ""};
  for (const auto& o : linkfem_options()) spec.flags.push_back(as_flag(o));
  return spec;
}

std::string linkfem_option_help(const std::string& name) {
  for (const auto& o : linkfem_options())
    if (option_name(o) == name) return flag_lines({as_flag(o)});
  throw std::logic_error("no -linkfem_ option " + name);
}

std::vector<std::string> linkfem_option_names() {
  std::vector<std::string> names;
  for (const auto& o : linkfem_options()) names.push_back(option_name(o));
  return names;
}

void check_linkfem_options(const std::vector<std::string>& args) {
  for (size_t a = 0; a < args.size(); ++a) {
    const std::string& s = args[a];
    if (s.rfind("-linkfem_", 0) != 0) continue;
    const AnyOption* spec = nullptr;
    for (const auto& o : linkfem_options())
      if (s == option_name(o)) spec = &o;
    if (!spec)
      throw InputError("unknown option '" + s + "'" + did_you_mean(s, linkfem_option_names()) +
                       " (LinkFEM's own options: " + [] {
                         std::string l;
                         for (const auto& n : linkfem_option_names()) l += (l.empty() ? "" : ", ") + n;
                         return l;
                       }() + ")");
    // The value is the next word unless that is another option (a negative
    // number is a value, as PETSc reads it).
    std::string value;
    if (a + 1 < args.size()) {
      const std::string& n = args[a + 1];
      const bool option = n.size() > 1 && n[0] == '-' && !(std::isdigit((unsigned char)n[1]) || n[1] == '.');
      if (!option) value = args[++a];
    }
    check_option_value(*spec, value);
  }
}

}  // namespace linkfem
