// libFuzzer target over the deck parser: the tokenizer (tokenize_deck) and the
// one validation pass of declared parameters (parse_record), with declarations
// shaped like the model's records. Besides crashes and sanitizer reports it
// checks the promise of the input layer: every error is an InputError that
// names the file and a line.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "deck/params.hpp"
#include "deck/record.hpp"

namespace {

using namespace linkfem;

[[noreturn]] void broken(const std::string& why) {
  std::fprintf(stderr, "fuzz_deck: %s\n", why.c_str());
  std::abort();
}

// Every error must point into the deck: the file, and a line unless it is about
// the whole file.
void check_error(const InputError& e) {
  if (e.loc().file != "fuzz.in" || e.loc().line < 1) broken("error without file:line: " + std::string(e.what()));
  if (e.message().empty()) broken("error without a message");
}

ParamSpec material_spec(const std::string& type) {
  ParamSpec s;
  s.real("kn", "normal stiffness").required().positive();
  s.real("ks", "shear stiffness").min(0.0).value(0.25);
  if (type == "LinkDamagePlastic") {
    s.real("eps0", "elastic limit").required().positive();
    s.real("tanphi", "friction").min(0.0).max(10.0).value(0.0);
  }
  s.check([](const ParamValues& v) {
    if (v.real("ks") > 10 * v.real("kn")) throw v.error("ks", "ks must be <= 10 kn");
  });
  return s;
}

ParamSpec links_spec() {
  ParamSpec s;
  s.real("ratio", "I_R").required().min(1.0);
  s.integer("material", "material id").required().min(0).max(2147483647);
  s.real("area", "facet area").positive();
  s.word("element", {"ParticleLink", "PeriodicLink"}, "element").text("ParticleLink");
  s.flag("verbose", "say more");
  s.string("file", "a path");
  return s;
}

ParamSpec particle_spec() {
  ParamSpec s;
  s.real("coords", "centre", 3).required();
  s.real("radius", "radius").required().positive();
  s.integer("image", "shift", 3).values({0, 0, 0}).min(-5).max(5);
  return s;
}

// The declarations, built once (LLVMFuzzerInitialize): they do not depend on
// the input, so building them per record would only slow each execution.
struct Specs {
  ParamSpec elastic = material_spec("LinkElastic"), damage = material_spec("LinkDamagePlastic");
  ParamSpec cell, particle = particle_spec(), links = links_spec();
};
const Specs* specs = nullptr;

// Parse one record as the model would, then read every value back.
void parse(const Record& r) {
  const std::string& kw = r.keyword.text;
  const Specs& s = *specs;
  const ParamSpec* spec = &s.links;
  ParamValues v;
  if (kw == "Material") {
    v = parse_record(r, {true, true, 0, 0}, [&](const Token& t) -> const ParamSpec& {
      if (t.text != "LinkElastic" && t.text != "LinkDamagePlastic")
        throw InputError(t.loc, "unknown material type '" + t.text + "'" +
                                    did_you_mean(t.text, {"LinkElastic", "LinkDamagePlastic"}));
      spec = t.text == "LinkElastic" ? &s.elastic : &s.damage;
      return *spec;
    });
  } else if (kw == "Cell") {
    spec = &s.cell;
    v = parse_record(r, {false, false, 1, 3}, *spec);
  } else if (kw == "Particle") {
    spec = &s.particle;
    v = parse_record(r, {true, false, 0, 0}, *spec);
  } else {
    v = parse_record(r, {}, *spec);
  }
  for (const auto& d : spec->decls()) {
    if (!v.has(d.name)) continue;
    switch (d.type) {
      case ParamType::Real: (void)v.reals(d.name); break;
      case ParamType::Int: (void)v.integers(d.name); break;
      case ParamType::String:
      case ParamType::Word: (void)v.string(d.name); break;
      case ParamType::Flag: (void)v.flag(d.name); break;
    }
    (void)v.loc(d.name);
  }
  (void)v.record_name();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  specs = new Specs;
  // describe() (the help text) depends only on the declarations: run once.
  for (const ParamSpec* p : {&specs->elastic, &specs->damage, &specs->particle, &specs->links})
    if (p->describe().empty()) broken("a declaration without a description");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<Record> records;
  try {
    records = tokenize_deck(text, "fuzz.in");
  } catch (const InputError& e) {
    check_error(e);
    return 0;
  }
  for (const auto& r : records) {
    if (r.keyword.loc.line < 1) broken("record without a line");
    try {
      parse(r);
    } catch (const InputError& e) {
      check_error(e);
    }
  }
  return 0;
}
