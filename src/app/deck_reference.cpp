// The reference is built from the same ParamSpecs, RecordDocs and usage texts the
// parsers check against, so a test can compare it with the committed document.
#include "app/deck_reference.hpp"

#include <map>
#include <string>
#include <utility>

#include "app/commands.hpp"
#include "app/linkfem_options.hpp"
#include "deck/param_text.hpp"
#include "deck/record_doc.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/element_registry.hpp"
#include "registry/material_registry.hpp"
#include "registry/plugin_loader.hpp"
#include "util/progress_line.hpp"

namespace linkfem {

namespace {

// The unit of a real-valued key, by its name: a key name means the same quantity
// in every record (docs/model.md, "Units"). A real key missing here prints "?",
// which the test deck_reference refuses.
const std::map<std::string, std::string> kUnits = {
    {"kn", "stress"}, {"ks", "stress"}, {"c0", "stress"}, {"eps0", "1"}, {"epsf", "1"}, {"tanphi", "1"},
    {"radius", "length"}, {"coords", "length"}, {"area", "length²"}, {"ratio", "1"}, {"layer", "1 (× R_max)"},
    {"strain", "1"}, {"angle", "degree"}, {"angles", "degree"}, {"direction", "1"}, {"plane", "1"},
    {"implex_tolerance", "1 (× peak)"}, {"min_step", "1 (× increment)"},
    {"dissipation_stall_step", "1 (× first post-peak increment)"}, {"stop_ratio", "1 (× peak)"},
    {"separated_ratio", "1 (× peak)"}};

std::string keys(const ParamSpec& spec) {
  if (spec.decls().empty()) return "No keys.\n";
  std::string s = "| key | type | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& d : spec.decls()) {
    std::string unit = "—";
    if (d.type == ParamType::Real) unit = kUnits.count(d.name) ? kUnits.at(d.name) : "?";
    const std::string range = d.choices.empty() ? range_text(d) : "one of " + [&] {
      std::string c;
      for (const auto& w : d.choices) c += (c.empty() ? "" : ", ") + w;
      return c;
    }();
    s += "| `" + d.name + "` | " + type_name(d) + " | " + table_cell(default_text(d)) + " | " + table_cell(range) +
         " | " + unit + " | " + table_cell(d.doc) + " |\n";
  }
  return s;
}

std::string record_section(const RecordDoc& d, const std::string& heading) {
  std::string s = heading + " " + d.keyword + "\n`" + d.form + "`\n\n" + d.doc + "\n\n";
  for (const auto& [type, spec] : d.types) {
    if (!type.empty()) s += "`" + d.keyword + " " + type + "`:\n\n";
    s += keys(spec) + "\n";
  }
  if (!d.extra_keys.empty()) {
    s += "| key | values | meaning |\n|---|---|---|\n";
    for (const auto& k : d.extra_keys) s += "| `" + k.at(0) + "` | " + table_cell(k.at(1)) + " | " + table_cell(k.at(2)) + " |\n";
    s += "\n";
  }
  return s;
}

}  // namespace

std::string deck_reference_markdown() {
  std::string s =
      "# Deck and command-line reference\n\n"
      "Made by `linkfem --list --markdown` from the declarations the parsers check a deck against; "
      "ctest `deck_reference` fails when this file differs from what the binary prints "
      "(regenerate: `build/linkfem --list --markdown > docs/deck-reference.md`).\n\n"
      "A deck has one record per line, `Keyword [ID] [TYPE] key value ...`, `#` comments, records in "
      "any order. Paths in a deck (`Packing file`, `Plugin`, `Output dir`, `Sweep packings`) are "
      "relative to the deck; paths on the command line are relative to the working directory. "
      "Units: any consistent set (docs/model.md, \"Units\"); `length` is the packing's unit, "
      "`stress` that of k_N, `1` dimensionless (a fraction of what the unit column names), `—` not a "
      "physical quantity (a count, a word, a path).\n\n"
      "In the key tables, *required* keys must be given; a key with neither *required* nor a "
      "default may be left out.\n\n"
      "## Model records\n\n";
  const auto docs = record_docs();
  for (const auto& d : docs)
    if (d.keyword != "Load" && d.keyword != "Sweep") s += record_section(d, "###");

  s += "## Materials\n`Material ID TYPE key value ...`: the link material of the links whose `Links` or "
       "`Link` record names this ID.\n\n";
  for (const auto& name : MaterialRegistry::instance().names()) {
    const auto* f = MaterialRegistry::instance().find(name);
    s += "### " + name + (f->origin == "built-in" ? "" : " (" + f->origin + ")") + "\n" + keys(f->params()) + "\n";
  }
  s += "## Elements\nNamed by `Links element NAME periodic_element NAME`: ";
  bool first = true;
  for (const auto& name : ElementRegistry::instance().names()) {
    s += std::string(first ? "" : ", ") + "`" + name + "`";
    first = false;
  }
  s += ".\n\n## Analyses\n`Analysis TYPE key value ...`, one per deck.\n\n";
  for (const auto& name : AnalysisRegistry::instance().names()) {
    const auto* f = AnalysisRegistry::instance().find(name);
    s += "### " + name + "\n" + f->doc + "\n\n" + keys(f->params()) + "\n";
    for (const auto& kw : f->records)
      if (const RecordDoc* d = find_record_doc(docs, kw)) s += record_section(*d, "####");
  }

  // The same declarations the parsers apply and each command's --help prints.
  s += "## Command line\n";
  const std::pair<const char*, CommandText> commands[] = {
      {"linkfem DECK", deck_command_text()},
      {"-linkfem_* options (PETSc options database)", describe(linkfem_options_spec())},
      {"linkfem pack", pack_command_text()},
      {"linkfem sweep", sweep_command_text()},
      {"linkfem calibrate", calibrate_command_text()},
      {"linkfem --list", list_command_text()}};
  for (const auto& [title, text] : commands) s += std::string("### ") + title + "\n" + text.markdown + "\n";
  s += std::string("### Environment\n") + "| variable | default | what it does |\n|---|---|---|\n" + "| `" +
       kPluginPathVariable + "` | — | ':'-separated folders searched for a material plug-in named by file name |\n" +
       "| `" + kProgressIntervalVariable + "` | " + default_number(kProgressInterval) +
       " | seconds between the progress lines of a run, pack, sweep or calibrate when the output is not a terminal "
       "(0: every state); a terminal shows one line rewritten in place |\n\n";
  s.pop_back();
  return s;
}

}  // namespace linkfem
