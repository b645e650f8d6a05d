#include "model/model_input.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "deck/record_doc.hpp"
#include "packing/generator.hpp"
#include "packing/packing_io.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/element_registry.hpp"
#include "registry/material_registry.hpp"
#include "registry/plugin_loader.hpp"

namespace linkfem {

namespace {

const std::vector<std::string> kModelRecords = {"Analysis", "Cell",  "Packing", "Links",
                                                "Material", "Particle", "Link", "Output", "Plugin"};

// Material ids and image shifts are stored as int: larger values must not wrap
// silently onto another material or image.
constexpr double kMaxId = std::numeric_limits<int>::max();

ParamSpec cell_spec() { return {}; }

ParamSpec packing_spec() {
  ParamSpec s;
  s.string("file", "packing file (`# cell Cx Cy Cz` then `x y z r` lines, or YADE `#format x_y_z_r`)");
  s.flag("generate", "make a jammed packing by simulated compression");
  s.integer("n", "number of particles to generate").min(2);
  s.integer("seed", "random seed of the generator").min(0).value(1);
  s.real("radius", "particle radius R of the generated packing").positive().value(1.0);
  s.string("radii", "size distribution of the generated packing: \"uniform RMIN RMAX\", \"lognormal MEDIAN "
                    "SIGMA\", \"fuller DMIN DMAX [Q]\", \"sieve FILE\" (docs/packing.md)");
  s.check([](const ParamValues& v) {
    if (v.given("file") == v.flag("generate"))
      throw v.error("", "expected exactly one of 'file \"PATH\"' or 'generate n N ...'");
    if (v.flag("generate") && !v.given("n")) throw v.error("", "'generate' needs 'n N'");
    if (v.given("file") && (v.given("n") || v.given("seed") || v.given("radius")))
      throw v.error("", "'n', 'seed' and 'radius' belong to 'generate', not to 'file'");
    if (v.given("file") && v.given("radii"))
      throw v.error("radii", "'radii' belongs to 'generate', not to 'file' (a packing file gives its radii)");
    if (v.given("radius") && v.given("radii"))
      throw v.error("radii", "'radius' and 'radii' exclude each other (the distribution gives the radii)");
  });
  return s;
}

ParamSpec links_spec() {
  ParamSpec s;
  s.real("ratio", "interaction ratio I_R: link when L <= 2*I_R*R (geometry sphere, required there)").min(1.0);
  s.integer("material", "material id of the links").required().min(0).max(kMaxId);
  s.real("area", "facet area A (default pi*R^2, eq. (1))").positive();
  s.word("geometry", {"sphere", "power"},
         "facets: 'sphere' (pi min(Ri,Rj)^2 at the midpoint) or 'power' (the faces of the periodic power diagram: "
         "area, centroid; docs/model.md)")
      .text("sphere");
  s.check([](const ParamValues& v) {
    if (v.string("geometry") == "sphere" && !v.given("ratio"))
      throw v.error("", "missing required key 'ratio' (interaction ratio I_R: link when L <= 2*I_R*R)");
    if (v.string("geometry") == "power" && v.given("ratio"))
      throw v.error("ratio", "'ratio' does not apply to geometry power (the links are the faces of the power diagram)");
    if (v.string("geometry") == "power" && v.given("area"))
      throw v.error("area", "'area' does not apply to geometry power (each facet is a face of the power diagram)");
  });
  s.word("element", {}, "element of interior links").text("ParticleLink");
  s.word("periodic_element", {}, "element of links crossing the cell boundary").text("PeriodicLink");
  return s;
}

ParamSpec particle_spec() {
  ParamSpec s;
  s.real("coords", "centre X Y Z", 3).required();
  s.real("radius", "radius R").required().positive();
  return s;
}

ParamSpec link_spec() {
  ParamSpec s;
  s.integer("particles", "particle ids I J", 2).required().min(0);
  s.integer("image", "image shift KX KY KZ of particle J", 3).values({0, 0, 0}).min(-kMaxId).max(kMaxId);
  s.integer("material", "material id").required().min(0).max(kMaxId);
  s.real("area", "facet area A (default pi*min(Ri,Rj)^2)").positive();
  return s;
}

ParamSpec output_spec() {
  ParamSpec s;
  s.string("dir", "output folder, relative to the deck (without this record: out/DECKNAME beside the deck)")
      .required();
  return s;
}

/// Lengths (cell sides, radii) outside [kMinLength, kMaxLength] are refused:
/// volumes and energies are products of three lengths (and a stiffness), which
/// double precision holds only within ~1e±308.
constexpr double kMinLength = 1e-100, kMaxLength = 1e100;

void check_length_range(const Packing& p, const SourceLoc& where, const std::string& source) {
  if (p.size() == 0) return;
  const auto [rmin, rmax] = std::minmax_element(p.r.begin(), p.r.end());
  const double cmin = p.cell.minCoeff(), cmax = p.cell.maxCoeff();
  std::ostringstream m;
  m.precision(3);
  if (cmin < kMinLength || cmax > kMaxLength)
    m << "the cell sides (" << p.cell.x() << ", " << p.cell.y() << ", " << p.cell.z() << ")";
  else if (*rmin < kMinLength || *rmax > kMaxLength)
    m << "the radii (" << *rmin << " to " << *rmax << ")";
  else
    return;
  m << " of " << source << " lie outside [" << kMinLength << ", " << kMaxLength
    << "]: coordinates out of range (the cell volume and the link energies, products of three lengths, "
       "would over- or underflow double precision); rescale the lengths, e.g. to R = 1";
  throw InputError(where, m.str());
}

RecordDoc model_record_doc(const std::string& keyword) {
  RecordDoc d;
  d.keyword = keyword;
  if (keyword == "Cell") {
    d.form = "Cell C | Cell Cx Cy Cz";
    d.doc = "Sides of the periodic cell (length); one value is a cube. Optional when the packing file has a "
            "'# cell' line.";
  } else if (keyword == "Packing") {
    d.form = "Packing file \"PATH\" | Packing generate n N [seed S] [radius R | radii \"DIST\"]";
    d.doc = "The particles: a packing file (relative to the deck) or a jammed packing made by the generator "
            "(docs/packing.md).";
    d.types = {{"", packing_spec()}};
  } else if (keyword == "Links") {
    d.form = "Links ratio I_R material ID [area A] [element NAME] [periodic_element NAME] | Links geometry power "
             "material ID [element NAME] [periodic_element NAME]";
    d.doc = "Link every pair of particles with L <= 2 I_R R, through every periodic image (docs/model.md section 1-2); "
            "with 'geometry power', every pair sharing a face of the periodic power diagram, with the face's area "
            "and centroid as the facet (docs/packing.md, 'Facet geometry').";
    d.types = {{"", links_spec()}};
  } else if (keyword == "Particle") {
    d.form = "Particle ID coords X Y Z radius R";
    d.doc = "One particle given explicitly (instead of a Packing record; needs a Cell record).";
    d.types = {{"", particle_spec()}};
  } else if (keyword == "Link") {
    d.form = "Link ID particles I J [image KX KY KZ] material M [area A]";
    d.doc = "One link given explicitly, from particle I to the image of particle J shifted by k = (KX, KY, KZ) cells.";
    d.types = {{"", link_spec()}};
  } else if (keyword == "Output") {
    d.form = "Output dir \"PATH\"";
    d.doc = "The output folder, relative to the deck. Without this record: out/DECKNAME beside the deck "
            "(DECKNAME: the deck's file name without its extension). `-o OUTDIR` on the command line "
            "overrides both and is relative to the working directory.";
    d.types = {{"", output_spec()}};
  } else if (keyword == "Plugin") {
    d.form = "Plugin \"LIB.so\"";
    d.doc = "Load a material plug-in: relative to the deck, then on LINKFEM_PLUGIN_PATH "
            "(docs/writing-a-material.md).";
  }
  return d;
}

std::vector<RecordDoc> model_record_docs() {
  std::vector<RecordDoc> out;
  for (const auto& kw : kModelRecords)
    if (kw != "Analysis" && kw != "Material") out.push_back(model_record_doc(kw));
  return out;
}
LINKFEM_REGISTER_RECORD_DOCS(model, model_record_docs);

}  // namespace

std::string resolve_path(const std::string& deck_dir, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || deck_dir.empty()) return path;
  return (fs::path(deck_dir) / path).lexically_normal().string();
}

ModelInput read_model_input(const Deck& deck, const TextFileReader& read_file, bool load_packing) {
  ModelInput in;
  in.deck_path = deck.path;
  in.deck_dir = std::filesystem::path(deck.path).parent_path().string();
  in.deck_text = deck.text;
  // Paths in a deck are relative to the deck; each deck has its own default folder.
  in.output_dir = resolve_path(in.deck_dir, "out/" + std::filesystem::path(deck.path).stem().string());

  // Plug-ins first, wherever their records are: they add material types.
  load_plugin_records(deck.records, in.deck_dir);

  // The analysis decides which further record keywords are valid: find it first.
  const Record* analysis_rec = nullptr;
  for (const auto& r : deck.records)
    if (r.keyword.text == "Analysis") {
      if (analysis_rec)
        throw InputError(r.loc(), "second Analysis record (the first is at " + analysis_rec->loc().str() + ")");
      analysis_rec = &r;
    }
  if (!analysis_rec)
    throw InputError(SourceLoc{deck.path, 0, 0}, "no Analysis record (expected e.g. 'Analysis homogenization')");
  const AnalysisFactory* analysis = nullptr;
  ParamSpec analysis_params;
  in.analysis_params = parse_record(*analysis_rec, {false, true, 0, 0}, [&](const Token& t) -> const ParamSpec& {
    analysis = AnalysisRegistry::instance().find(t.text);
    if (!analysis)
      throw InputError(t.loc, "unknown analysis '" + t.text + "'" +
                                  did_you_mean(t.text, AnalysisRegistry::instance().names()));
    analysis_params = analysis->params();
    return analysis_params;
  });
  in.analysis = analysis->name;
  std::vector<std::string> known = kModelRecords;
  if (!analysis->builds_model) known = {"Analysis", "Output", "Plugin"};
  known.insert(known.end(), analysis->records.begin(), analysis->records.end());

  std::optional<Vec3> cell;
  SourceLoc cell_loc;
  const Record* packing_rec = nullptr;
  std::map<long, SourceLoc> particle_seen;
  std::map<long, SourceLoc> link_seen;
  std::vector<std::pair<long, ParamValues>> particles;
  bool output_seen = false;
  for (const auto& r : deck.records) {
    const std::string& kw = r.keyword.text;
    if (kw == "Analysis" || kw == "Plugin") continue;
    if (std::find(analysis->records.begin(), analysis->records.end(), kw) != analysis->records.end()) {
      in.analysis_records.push_back(r);
      continue;
    }
    if (!analysis->builds_model && kw != "Output" &&
        std::find(kModelRecords.begin(), kModelRecords.end(), kw) != kModelRecords.end())
      throw InputError(r.loc(), "a '" + kw + "' record does not belong in an 'Analysis " + in.analysis +
                                    "' deck: this analysis makes its own models (its records: " + [&] {
                                      std::string s;
                                      for (const auto& k : known) s += (s.empty() ? "" : ", ") + k;
                                      return s;
                                    }() + ")");
    if (kw == "Cell") {
      if (cell) throw InputError(r.loc(), "second Cell record (the first is at " + cell_loc.str() + ")");
      const ParamValues v = parse_record(r, {false, false, 1, 3}, cell_spec());
      const auto& c = v.positional();
      if (c.size() == 2) throw InputError(r.loc(), "Cell expects 1 value (cube) or 3 values (Cx Cy Cz), got 2");
      for (double x : c)
        if (!(x > 0)) throw InputError(r.loc(), "Cell sides must be > 0");
      cell = c.size() == 1 ? Vec3(c[0], c[0], c[0]) : Vec3(c[0], c[1], c[2]);
      cell_loc = r.loc();
    } else if (kw == "Packing") {
      if (packing_rec) throw InputError(r.loc(), "second Packing record (the first is at " + packing_rec->loc().str() + ")");
      packing_rec = &r;
    } else if (kw == "Links") {
      if (in.links_rule) throw InputError(r.loc(), "second Links record (the first is at " + in.links_rule->loc.str() + ")");
      const ParamValues v = parse_record(r, {}, links_spec());
      LinksRule rule;
      rule.geometry = v.string("geometry");
      if (v.given("ratio")) rule.ratio = v.real("ratio");
      rule.material = static_cast<int>(v.integer("material"));
      if (v.given("area")) rule.area = v.real("area");
      rule.element = v.string("element");
      rule.periodic_element = v.string("periodic_element");
      for (const auto& [key, name] : {std::pair{"element", rule.element}, {"periodic_element", rule.periodic_element}})
        if (!ElementRegistry::instance().find(name))
          throw v.error(key, "unknown element '" + name + "'" + did_you_mean(name, ElementRegistry::instance().names()));
      rule.loc = r.loc();
      in.links_rule = rule;
    } else if (kw == "Material") {
      const MaterialFactory* factory = nullptr;
      ParamSpec spec;
      const ParamValues v = parse_record(r, {true, true, 0, 0}, [&](const Token& t) -> const ParamSpec& {
        factory = MaterialRegistry::instance().find(t.text);
        if (!factory)
          throw InputError(t.loc, "unknown material type '" + t.text + "'" +
                                      did_you_mean(t.text, MaterialRegistry::instance().names()));
        spec = factory->params();
        return spec;
      });
      const int id = static_cast<int>(*v.id());
      if (in.materials.count(id))
        throw InputError(r.loc(), "duplicate Material id " + std::to_string(id) + " (first defined at " +
                                      in.materials[id].loc.str() + ")");
      in.materials[id] = {id, factory->name, factory->create(v, id, r.loc()), r.loc()};
    } else if (kw == "Particle") {
      ParamValues v = parse_record(r, {true, false, 0, 0}, particle_spec());
      const long id = *v.id();
      if (particle_seen.count(id))
        throw InputError(r.loc(), "duplicate Particle id " + std::to_string(id) + " (first defined at " +
                                      particle_seen[id].str() + ")");
      particle_seen[id] = r.loc();
      particles.emplace_back(id, std::move(v));
    } else if (kw == "Link") {
      const ParamValues v = parse_record(r, {true, false, 0, 0}, link_spec());
      const long id = *v.id();
      if (link_seen.count(id))
        throw InputError(r.loc(), "duplicate Link id " + std::to_string(id) + " (first defined at " +
                                      link_seen[id].str() + ")");
      link_seen[id] = r.loc();
      ExplicitLink l;
      l.id = id;
      const auto pij = v.integers("particles");
      l.i = pij[0];
      l.j = pij[1];
      const auto img = v.integers("image");
      l.image = Eigen::Vector3i(int(img[0]), int(img[1]), int(img[2]));
      l.material = static_cast<int>(v.integer("material"));
      if (v.given("area")) l.area = v.real("area");
      l.loc = r.loc();
      in.explicit_links.push_back(l);
    } else if (kw == "Output") {
      if (output_seen) throw InputError(r.loc(), "second Output record");
      output_seen = true;
      in.output_dir = resolve_path(in.deck_dir, parse_record(r, {}, output_spec()).string("dir"));
    } else {
      throw InputError(r.loc(), "unknown record '" + kw + "'" + did_you_mean(kw, known) +
                                    " (this analysis accepts records: " + [&] {
                                      std::string s;
                                      for (const auto& k : known) s += (s.empty() ? "" : ", ") + k;
                                      return s;
                                    }() + ")");
    }
  }

  if (!analysis->builds_model) return in;

  // The particles: a packing file, a generated packing, or Particle records.
  if (packing_rec && !particles.empty())
    throw InputError(packing_rec->loc(), "a deck has either a Packing record or Particle records, not both "
                                         "(first Particle at " + particle_seen.begin()->second.str() + ")");
  if (packing_rec) {
    const ParamValues v = parse_record(*packing_rec, {}, packing_spec());
    if (v.given("file")) {
      const std::string path = resolve_path(in.deck_dir, v.string("file"));
      if (load_packing) {
        in.packing = parse_packing(read_file(path, v.loc("file")), path, cell);
        check_length_range(in.packing, v.loc("file"), "'" + path + "'");
      }
      in.packing_source = path;
    } else {
      GeneratorOptions opt;
      opt.n = v.integer("n");
      opt.seed = static_cast<std::uint64_t>(v.integer("seed"));
      opt.radius = v.real("radius");
      if (opt.n < 16) throw v.error("n", "the generator needs n >= 16");
      if (opt.radius < kMinLength || opt.radius > kMaxLength) {
        std::ostringstream m;
        m.precision(3);
        m << "radius " << opt.radius << " lies outside [" << kMinLength << ", " << kMaxLength
          << "]: coordinates out of range (the cell volume and the link energies would over- or underflow "
             "double precision); rescale the lengths, e.g. to R = 1";
        throw v.error("radius", m.str());
      }
      if (v.given("radii")) {
        try {
          opt.radii = parse_radii_spec(v.string("radii"), "radii");
        } catch (const InputError& e) {
          throw v.error("radii", e.message());
        }
        // The table is read where the packing is made (rank 0), relative to the deck.
        if (opt.radii.kind == SizeDistribution::Kind::sieve && load_packing) {
          const std::string path = resolve_path(in.deck_dir, opt.radii.sieve_file);
          parse_sieve_table(read_file(path, v.loc("radii")), path, opt.radii);
          try {
            check_size_distribution(opt.radii, "radii");
          } catch (const InputError& e) {
            throw v.error("radii", e.message());
          }
        }
      }
      if (load_packing) in.packing = generate_packing(opt);
      in.packing_source = "generated (n " + std::to_string(opt.n) + ", seed " + std::to_string(opt.seed) +
                          (opt.radii.equal() ? "" : ", radii " + opt.radii.describe()) + ")";
    }
  } else if (!particles.empty()) {
    if (!cell) throw InputError(particles.front().second.record_loc(), "Particle records need a Cell record");
    in.packing.cell = *cell;
    std::vector<int> lines;
    for (const auto& [id, v] : particles) {
      const auto c = v.reals("coords");
      Vec3 x(c[0], c[1], c[2]);
      for (int d = 0; d < 3; ++d)
        if (x[d] < 0 || x[d] >= (*cell)[d])
          throw v.error("coords", "particle " + std::to_string(id) + " lies outside the cell [0, C)");
      in.packing.x.push_back(x);
      in.packing.r.push_back(v.real("radius"));
      in.particle_ids.push_back(id);
      lines.push_back(v.record_loc().line);
    }
    // As for packing files: coincident particles otherwise fail later, in an
    // element, without a place (or look like rattlers).
    in.packing_source = "Particle records";
    if (load_packing) {
      check_coincident(in.packing, lines, deck.path);
      check_length_range(in.packing, cell_loc, "the Cell and Particle records");
    } else {
      in.packing = Packing{};
    }  // only rank 0 keeps (and checks) the particles
  } else {
    throw InputError(SourceLoc{deck.path, 0, 0},
                     "no particles: expected a 'Packing file \"PATH\"' record, 'Packing generate n N', or "
                     "Particle records");
  }

  // Links: a rule, explicit records, or both is an error.
  if (in.links_rule && !in.explicit_links.empty())
    throw InputError(in.explicit_links.front().loc, "a deck has either a Links record or Link records, not both");
  if (!in.links_rule && in.explicit_links.empty())
    throw InputError(SourceLoc{deck.path, 0, 0}, "no links: expected e.g. 'Links ratio 1.05 material 1'");
  auto check_material = [&](int id, const SourceLoc& loc) {
    if (!in.materials.count(id))
      throw InputError(loc, "reference to undefined Material " + std::to_string(id));
  };
  if (in.links_rule) check_material(in.links_rule->material, in.links_rule->loc);
  if (in.links_rule && in.links_rule->geometry == "sphere" && load_packing) {
    // The link search needs the cell to exceed the interaction range; say so at
    // the Links record rather than later without a place.
    const double rmax = *std::max_element(in.packing.r.begin(), in.packing.r.end());
    const double range = 2.0 * in.links_rule->ratio * rmax;
    if (!(range < in.packing.cell.minCoeff())) {
      std::ostringstream m;
      m << "interaction range 2*I_R*R = " << range << " (I_R " << in.links_rule->ratio << ", largest R "
        << rmax << ") is not smaller than the smallest cell side " << in.packing.cell.minCoeff()
        << ": use a larger cell or a smaller interaction ratio";
      throw InputError(in.links_rule->loc, m.str());
    }
  }
  std::map<long, size_t> index_of;
  for (size_t a = 0; a < in.particle_ids.size(); ++a) index_of[in.particle_ids[a]] = a;
  for (auto& l : in.explicit_links) {
    check_material(l.material, l.loc);
    for (long* p : {&l.i, &l.j}) {
      auto it = index_of.find(*p);
      if (it == index_of.end())
        throw InputError(l.loc, "Link " + std::to_string(l.id) + " refers to undefined Particle " + std::to_string(*p));
      *p = static_cast<long>(it->second);
    }
    if (l.i == l.j && l.image.isZero())
      throw InputError(l.loc, "Link " + std::to_string(l.id) + " joins a particle to itself");
  }
  return in;
}

}  // namespace linkfem
