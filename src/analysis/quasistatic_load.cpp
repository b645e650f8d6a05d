#include "analysis/quasistatic_load.hpp"

#include <stdexcept>

#include "deck/params.hpp"
#include "deck/record_doc.hpp"

namespace linkfem {

namespace {

ParamSpec uniaxial_spec() {
  ParamSpec s;
  s.real("direction", "load axis d (global components; normalised)", 3);
  s.real("angles", "load axis as azimuth phi (from x towards y) and elevation theta (from the xy-plane), degrees", 2);
  s.real("strain", "target of the driven strain eps'_11 along d").required();
  s.integer("steps", "number of nominal increments").required().min(1);
  s.check([](const ParamValues& v) {
    if (v.given("direction") == v.given("angles"))
      throw v.error("", "give exactly one of 'direction DX DY DZ' or 'angles PHI THETA'");
  });
  return s;
}

ParamSpec shear_spec() {
  ParamSpec s;
  s.real("plane", "normal n of the shear plane (global components)", 3);
  s.real("direction", "slip direction d in the plane (its component along n is removed)", 3);
  s.real("angle", "rotation about z, degrees: d = (cos A, sin A, 0), n = (-sin A, cos A, 0)");
  s.real("strain", "target of the driven engineering shear gamma'_12 = 2 eps'_12").required();
  s.integer("steps", "number of nominal increments").required().min(1);
  s.check([](const ParamValues& v) {
    const bool vectors = v.given("plane") || v.given("direction");
    if (vectors == v.given("angle"))
      throw v.error("", "give either 'plane NX NY NZ direction DX DY DZ' or 'angle A'");
    if (vectors && !(v.given("plane") && v.given("direction")))
      throw v.error("", "a shear load needs both 'plane NX NY NZ' and 'direction DX DY DZ'");
  });
  return s;
}

ParamSpec strain_spec() {
  ParamSpec s;
  s.real("strain", "target global strains Exx Eyy Ezz Eyz Ezx Exy (engineering shear)", 6).required();
  s.integer("steps", "number of nominal increments").required().min(1);
  return s;
}

std::vector<RecordDoc> load_record_docs() {
  RecordDoc d;
  d.keyword = "Load";
  d.form = "Load uniaxial|shear|strain key value ...";
  d.doc = "One load segment, applied in file order from the state the previous one left: the driven "
          "component goes to its target in `steps` nominal increments, the other five frame stresses stay "
          "zero (`strain`: all six global strains prescribed).";
  d.types = {{"uniaxial", uniaxial_spec()}, {"shear", shear_spec()}, {"strain", strain_spec()}};
  return {d};
}
LINKFEM_REGISTER_RECORD_DOCS(load, load_record_docs);

Vec3 vec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

}  // namespace

std::vector<LoadSegment> parse_load_records(const std::vector<Record>& records, const SourceLoc& analysis_loc) {
  static const ParamSpec uni = uniaxial_spec(), shear = shear_spec(), strain = strain_spec();
  std::vector<LoadSegment> out;
  for (const Record& rec : records) {
    if (rec.keyword.text != "Load") continue;
    const ParamValues v = parse_record(rec, {false, true, 0, 0}, [&](const Token& t) -> const ParamSpec& {
      if (t.text == "uniaxial") return uni;
      if (t.text == "shear") return shear;
      if (t.text == "strain") return strain;
      throw InputError(t.loc, "Load: unknown load type '" + t.text + "' (expected uniaxial, shear or strain)");
    });
    LoadSegment seg;
    seg.loc = rec.loc();
    seg.steps = v.integer("steps");
    try {
      if (v.type() == "uniaxial") {
        const Vec3 d = v.given("direction") ? vec3(v.reals("direction"))
                                            : direction_from_angles(v.reals("angles")[0], v.reals("angles")[1]);
        seg.frame.Q = frame_from_axis(d);
        seg.frame.driven = 0;
        seg.target = v.real("strain");
      } else if (v.type() == "shear") {
        if (v.given("angle")) {
          const Vec3 d = direction_from_angles(v.real("angle"), 0);
          seg.frame.Q = frame_from_shear(Vec3(-d.y(), d.x(), 0), d);
        } else {
          seg.frame.Q = frame_from_shear(vec3(v.reals("plane")), vec3(v.reals("direction")));
        }
        seg.frame.driven = 5;
        seg.target = v.real("strain");
      } else {
        const auto e = v.reals("strain");
        for (int i = 0; i < 6; ++i) seg.target_all[i] = e[i];
        seg.frame.driven = -1;
      }
    } catch (const std::invalid_argument& e) {
      throw v.error("", e.what());
    }
    seg.frame.R = voigt_strain_rotation(seg.frame.Q);
    out.push_back(seg);
  }
  if (out.empty())
    throw InputError(analysis_loc,
                     "Analysis quasistatic needs at least one Load record (e.g. 'Load uniaxial direction 1 0 0 "
                     "strain 1e-3 steps 100')");
  return out;
}

}  // namespace linkfem
