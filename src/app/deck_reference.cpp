// The reference is built from the same ParamSpecs, RecordDocs and usage texts the
// parsers check against, so a test can compare it with the committed document.
#include "app/deck_reference.hpp"

#include <iterator>
#include <map>
#include <string>
#include <utility>

#include "app/commands.hpp"
#include "deck/param_text.hpp"
#include "deck/record_doc.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/element_registry.hpp"
#include "registry/material_registry.hpp"

namespace linkfem {

namespace {

struct OptionDoc {
  const char* name;
  const char* value;
  const char* default_value;
  const char* doc;
};

// Options of `linkfem DECK` itself, then the PETSc-database options LinkFEM
// reads (PetscOptionsGet*): each is named here once; the test deck_reference
// checks that every one the sources read is listed.
const OptionDoc kDeckCommandOptions[] = {
    {"-o, --output", "OUTDIR", "the deck's `Output dir`", "output folder, relative to the working directory"},
    {"--plugin", "LIB", "—", "load a material plug-in (relative to the working directory, then LINKFEM_PLUGIN_PATH); repeatable"},
    {"--max-input-mb", "N", "256", "largest deck or packing file read, in MiB"},
    {"--restart", "FILE.h5", "—", "continue a quasistatic run from its checkpoint.h5 (docs/hdf5.md)"},
    {"--overwrite", "(flag)", "off", "replace an earlier run's files in the output folder (without it such a folder is refused)"},
};

const OptionDoc kLinkfemOptions[] = {
    {"-linkfem_partition", "metis|ptscotch|contiguous", "metis",
     "partitioner of the particles over the ranks (docs/parallel.md)"},
    {"-linkfem_stabilization", "EPS", "1e-8",
     "relative shift ε·S of the preconditioning matrix that keeps the zero-energy modes (docs/architecture.md)"},
    {"-linkfem_count_modes", "true|false", "true up to 3 000 DOFs",
     "count the zero-energy modes (a sparse factorisation) in a homogenization"},
    {"-linkfem_hardware_bound", "(flag)", "off",
     "a homogenization measures the memory bandwidth and one SpMV and reports its phases in those units"},
    {"-linkfem_sweep_reuse", "0|1", "1",
     "a sweep keeps the link graph, matrices and solver set-up of a (packing, I_R) for all k_S/k_N"},
    {"-linkfem_stop_after_step", "K", "0 (never)",
     "end a quasistatic run after step K's outputs and checkpoint, as an interruption would (tests)"},
    {"-linkfem_restart", "FILE.h5", "—", "set by `--restart`"},
};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string option_table(const OptionDoc* begin, const OptionDoc* end) {
  std::string s = "| option | value | default | meaning |\n|---|---|---|---|\n";
  for (const OptionDoc* o = begin; o != end; ++o)
    s += std::string("| `") + o->name + "` | " + escape(o->value) + " | " + escape(o->default_value) + " | " +
         escape(o->doc) + " |\n";
  return s;
}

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
  auto cell = [](const std::string& v) { return v.empty() ? std::string("—") : escape(v); };
  for (const auto& d : spec.decls()) {
    std::string unit = "—";
    if (d.type == ParamType::Real) unit = kUnits.count(d.name) ? kUnits.at(d.name) : "?";
    const std::string range = d.choices.empty() ? range_text(d) : "one of " + [&] {
      std::string c;
      for (const auto& w : d.choices) c += (c.empty() ? "" : ", ") + w;
      return c;
    }();
    s += "| `" + d.name + "` | " + type_name(d) + " | " + cell(default_text(d)) + " | " + cell(range) + " | " +
         unit + " | " + cell(d.doc) + " |\n";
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
    for (const auto& k : d.extra_keys) s += "| `" + k.at(0) + "` | " + escape(k.at(1)) + " | " + escape(k.at(2)) + " |\n";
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

  s += "## Command line\n### linkfem DECK [options] [PETSc options]\n" +
       option_table(std::begin(kDeckCommandOptions), std::end(kDeckCommandOptions)) +
       "\nEvery PETSc option (`-ksp_`, `-pc_`, `-snes_`, `-log_view`, ...) passes through.\n\n"
       "### -linkfem_* options (PETSc options database)\n" +
       option_table(std::begin(kLinkfemOptions), std::end(kLinkfemOptions)) + "\n";
  const std::pair<const char*, const char*> usages[] = {
      {"pack", pack_usage()}, {"sweep", sweep_usage()}, {"calibrate", calibrate_usage()}};
  for (const auto& [name, text] : usages) s += std::string("### linkfem ") + name + "\n```text\n" + text + "```\n\n";
  s += "### linkfem --list [--plugin LIB]... [--markdown]\nThe registered materials, elements and analyses with "
       "their keys; `--markdown` prints this reference.\n";
  return s;
}

}  // namespace linkfem
