// Material plug-ins: the example plug-in (examples/plugins/mohr_coulomb, built
// in this tree by tests/regression/plugin_loading) against the compiled-in law,
// its strength against the closed form c0 + mu p, and every bad plug-in's error.
// gtest_discover_tests runs each TEST in its own process, so a plug-in loaded
// by one test is not there in the next (the loader never unloads).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "deck/record.hpp"
#include "material_point_driver.hpp"
#include "materials/link_damage_plastic.hpp"
#include "model/model_input.hpp"
#include "registry/material_registry.hpp"
#include "registry/plugin_api.hpp"
#include "registry/plugin_loader.hpp"
#include "registry/plugin_material.hpp"

namespace fs = std::filesystem;
using namespace linkfem;

namespace {

std::string plugin(const std::string& name) {
  return std::string(LINKFEM_TEST_PLUGIN_DIR) + "/lib" + name + ".so";
}

/// Whether the loader kept test plug-in `name` (it must not after an error).
bool was_loaded(const std::string& name) {
  for (const auto& l : loaded_plugins())
    if (l.path == fs::canonical(plugin(name)).string()) return true;
  return false;
}

/// A material made the way a deck makes it: one Material record, parsed
/// against the registered declaration, then the factory.
std::unique_ptr<LinkMaterial> material(const std::string& line) {
  const auto records = tokenize_deck(line, "test.in");
  const MaterialFactory* f = nullptr;
  ParamSpec spec;
  const ParamValues v =
      parse_record(records.at(0), {true, true, 0, 0}, [&](const Token& t) -> const ParamSpec& {
        f = MaterialRegistry::instance().find(t.text);
        if (!f) throw InputError(t.loc, "unknown material " + t.text);
        spec = f->params();
        return spec;
      });
  return f->make(v);
}

/// The message of the InputError fn throws ("" if none).
template <class Fn>
std::string error_of(Fn fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const SourceLoc kWhere{"deck.in", 3, 8};

const char* kMc = "Material 1 MohrCoulombDamage kn 1 ks 0.4 eps0 1e-4 epsf 5e-4 c0 2e-4 mu ";
const char* kLdp = "Material 2 LinkDamagePlastic kn 1 ks 0.4 eps0 1e-4 epsf 5e-4 c0 2e-4 tanphi ";

/// Drive both materials along the same strain path, committing every step,
/// and require the same stress, tangent (all three kinds) and history.
void expect_same_path(const LinkMaterial& a, const LinkMaterial& b, const std::vector<Vec3>& path) {
  test::MaterialPoint pa(a), pb(b);
  ASSERT_EQ(a.history_names(), b.history_names());
  for (size_t k = 0; k < path.size(); ++k) {
    for (TangentKind kind : {TangentKind::Elastic, TangentKind::Secant, TangentKind::Consistent}) {
      ASSERT_TRUE(pa.evaluate(path[k], kind));
      ASSERT_TRUE(pb.evaluate(path[k], kind));
      // Both evaluate the same closed forms in the same order: equal to rounding.
      EXPECT_LE((pa.sigma() - pb.sigma()).norm(), 1e-15) << "step " << k;
      EXPECT_LE((pa.tangent() - pb.tangent()).norm(), 1e-12) << "step " << k;
    }
    for (size_t i = 0; i < pa.trial().size(); ++i) EXPECT_NEAR(pa.trial()[i], pb.trial()[i], 1e-15) << k;
    pa.commit();
    pb.commit();
  }
}

/// A strain path: piecewise linear through the given corners, n steps each.
std::vector<Vec3> path_through(const std::vector<Vec3>& corners, int n) {
  std::vector<Vec3> out;
  for (size_t c = 1; c < corners.size(); ++c)
    for (int k = 1; k <= n; ++k)
      out.push_back(corners[c - 1] + (corners[c] - corners[c - 1]) * (double(k) / n));
  return out;
}

}  // namespace

TEST(PluginLoader, LoadsTheExampleAndRegistersItWithItsPathAsOrigin) {
  const LoadedPlugin& p = load_plugin(plugin("mohr_coulomb"), kWhere);
  EXPECT_EQ(p.materials, std::vector<std::string>{"MohrCoulombDamage"});
  const MaterialFactory* f = MaterialRegistry::instance().find("MohrCoulombDamage");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->origin, fs::canonical(plugin("mohr_coulomb")).string());
  EXPECT_EQ(MaterialRegistry::instance().find("LinkElastic")->origin, "built-in");
  // A second load of the same file is the first one, not a clash.
  EXPECT_EQ(&load_plugin(plugin("mohr_coulomb"), kWhere), &p);
  EXPECT_EQ(loaded_plugins().size(), 1u);
}

TEST(PluginLoader, BuiltInsAndPluginsShareOneRegistrationPath) {
  // A plug-in's LINKFEM_PLUGIN_MATERIAL and a built-in's LINKFEM_REGISTER_MATERIAL
  // both make MaterialFactory::of<Class>(name); only the origin differs.
  PluginContext ctx("/somewhere/libx.so");
  ctx.add_material<LinkDamagePlastic>("LinkDamagePlastic");
  const MaterialFactory* builtin = MaterialRegistry::instance().find("LinkDamagePlastic");
  ASSERT_NE(builtin, nullptr);
  ASSERT_EQ(ctx.materials().size(), 1u);
  EXPECT_EQ(ctx.materials()[0].origin, "/somewhere/libx.so");
  EXPECT_EQ(ctx.materials()[0].params().describe(), builtin->params().describe());
  // ...and the deck reads a plug-in's material through the same registry lookup.
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const auto m = material(std::string(kMc) + "0.5");
  EXPECT_EQ(m->history_names(), (std::vector<std::string>{"kappa", "omega", "eps_sp1", "eps_sp2", "dissipated"}));
}

TEST(PluginLoader, ExampleEqualsTheCompiledInLawWithoutFriction) {
  // mu = tanphi = 0: the two laws are the same everywhere (docs/model.md §5, the study's case).
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const auto mc = material(std::string(kMc) + "0"), ldp = material(std::string(kLdp) + "0");
  // Tension through the peak (eps0 = 1e-4) into softening with shear, unloading
  // into compression, shear reversal, and reloading in tension.
  expect_same_path(*mc, *ldp,
                   path_through({{0, 0, 0},
                                 {3e-4, 2e-4, -1e-4},
                                 {1e-4, 6e-4, 1e-4},
                                 {-5e-4, -8e-4, 3e-4},
                                 {-2e-4, 1e-3, -1e-3},
                                 {6e-4, 1e-3, -1e-3}},
                                7));
}

TEST(PluginLoader, ExampleEqualsTheCompiledInLawWhereverShearYieldsInCompression) {
  // With friction the laws coincide while sigma_N <= 0 (c0(1-w) + mu max(-sN,0)
  // = c0(1-w) - sN tanphi there); keep shear elastic whenever sigma_N > 0.
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const auto mc = material(std::string(kMc) + "0.6"), ldp = material(std::string(kLdp) + "0.6");
  expect_same_path(*mc, *ldp,
                   path_through({{0, 0, 0},
                                 {-4e-4, 0, 0},
                                 {-4e-4, 2e-3, 5e-4},
                                 {-1e-3, 3e-3, -1e-3},
                                 {-2e-4, 1e-3, -2e-4},
                                 {-2e-4, 1.2e-3, -1.9e-4}},
                                9));
}

TEST(PluginLoader, ExampleKeepsTheDamagedCohesionInTension) {
  // Where the laws differ: in tension the plug-in's cap is c0(1 - w) (no
  // max(-sN,0) term), the compiled-in one c0(1 - w) - sN tanphi.
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const auto mc = material(std::string(kMc) + "0.6");
  test::MaterialPoint p(*mc);
  const double eN = 2e-4, eps0 = 1e-4, epsf = 5e-4, c0 = 2e-4;
  p.evaluate({eN, 5e-3, 0});
  const double omega = 1 - eps0 / eN * std::exp(-(eN - eps0) / epsf);  // (34), by hand
  EXPECT_NEAR(p.sigma()[0], (1 - omega) * eN, 1e-18);
  EXPECT_NEAR(p.sigma()[1], c0 * (1 - omega), 1e-18);
  EXPECT_NEAR(p.trial()[1], omega, 1e-15);
}

TEST(PluginLoader, ShearStrengthGrowsWithConfinementAsMuPredicts) {
  // One link held at sigma_N = -p (eps_N = -p/kn, no damage in compression),
  // sheared far past yield: the strength is c0 + mu p, so the slope of
  // strength against p is mu and the intercept c0.
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const double mu = 0.45, c0 = 2e-4;
  const auto mc = material(std::string(kMc) + "0.45");
  std::vector<double> ps{0, 1e-4, 2.5e-4, 7e-4}, tau;
  for (double pr : ps) {
    test::MaterialPoint pt(*mc);
    double t = 0;
    for (const Vec3& e : path_through({{0, 0, 0}, {-pr, 0, 0}, {-pr, 1e-2, 1e-2}}, 40)) {
      pt.step(e);
      t = std::hypot(pt.sigma()[1], pt.sigma()[2]);
    }
    EXPECT_NEAR(t, c0 + mu * pr, 1e-17) << "p = " << pr;
    tau.push_back(t);
  }
  for (size_t i = 1; i < ps.size(); ++i) EXPECT_NEAR((tau[i] - tau[0]) / (ps[i] - ps[0]), mu, 1e-11);
}

TEST(PluginLoader, ExampleTangentIsTheDerivativeOfItsStress) {
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const auto mc = material(std::string(kMc) + "0.5");
  // Away from kinks: elastic compression, yielding in compression, softening
  // in tension with yielding shear, unloading on the damaged secant.
  for (auto [committed_eps, eps] : std::vector<std::pair<Vec3, Vec3>>{{{0, 0, 0}, {-1e-4, 1e-5, 2e-5}},
                                                                      {{0, 0, 0}, {-3e-4, 1e-3, -4e-4}},
                                                                      {{0, 0, 0}, {2e-4, 1e-3, 5e-4}},
                                                                      {{3e-4, 0, 0}, {1e-4, 1e-5, 0}}}) {
    test::MaterialPoint pt(*mc);
    pt.step(committed_eps);
    ASSERT_TRUE(pt.evaluate(eps, TangentKind::Consistent));
    const Mat3 fd = pt.fd_tangent(eps, 1e-9);
    EXPECT_LE((pt.tangent() - fd).norm(), 1e-5 * pt.tangent().norm()) << eps.transpose();
  }
}

const char* kBrittle = "Material 1 BrittleLink kn 1 ks 0.25 eps0 1e-4 epsf 2e-4";

TEST(PluginLoader, BrittleLinkTangentIsTheDerivativeOfItsStress) {
  load_plugin(plugin("brittle_link"), kWhere);
  const auto m = material(kBrittle);
  // Softening in tension with shear, softening in shear under compression,
  // elastic inside the damaged surface, and crack closure.
  for (auto [committed_eps, eps] : std::vector<std::pair<Vec3, Vec3>>{{{0, 0, 0}, {3e-4, 1e-4, -2e-4}},
                                                                      {{0, 0, 0}, {-1e-4, 4e-4, 1e-4}},
                                                                      {{3e-4, 0, 0}, {1e-4, 1e-4, 0}},
                                                                      {{3e-4, 0, 0}, {-1e-4, 1e-4, 0}}}) {
    test::MaterialPoint pt(*m);
    pt.step(committed_eps);
    ASSERT_TRUE(pt.evaluate(eps, TangentKind::Consistent));
    const Mat3 fd = pt.fd_tangent(eps, 1e-10);
    EXPECT_LE((pt.tangent() - fd).norm(), 1e-5 * pt.tangent().norm()) << eps.transpose();
    EXPECT_LE((pt.tangent() - pt.tangent().transpose()).norm(), 1e-14 * pt.tangent().norm());
  }
}

TEST(PluginLoader, BrittleLinkDissipatesWhatItsHistorySays) {
  // Work done on the link along a radial path (tension and shear together) to
  // near-total damage, less the energy it still stores, against its
  // dissipation(): the closed form of the integral of 1/2 k_N kappa^2 d omega.
  load_plugin(plugin("brittle_link"), kWhere);
  const auto m = material(kBrittle);
  test::MaterialPoint pt(*m);
  const Vec3 dir(1.0, 0.6, -0.3);
  const int n = 200000;
  const double emax = 3e-3;
  double work = 0;
  Vec3 sigma_prev = Vec3::Zero();
  for (int i = 1; i <= n; ++i) {
    const Vec3 eps = (emax * i / n) * dir;
    const Vec3 sigma = pt.step(eps);
    work += 0.5 * (sigma + sigma_prev).dot(dir) * emax / n;  // trapezoid of sigma . d eps
    sigma_prev = sigma;
  }
  const Vec3 eps_end = emax * dir;
  const double stored = 0.5 * sigma_prev.dot(eps_end);
  const double dissipated = m->dissipation(pt.committed().data());
  EXPECT_GT(m->damage(pt.committed().data()), 0.99);
  EXPECT_TRUE(m->broken(pt.committed().data()));
  EXPECT_NEAR(work - stored, dissipated, 1e-8 * dissipated);
  // Fully broken, it has dissipated k_N eps0 (eps0/2 + epsf) per link volume.
  EXPECT_NEAR(dissipated, 1e-4 * (0.5e-4 + 2e-4), 0.01 * 1e-4 * (0.5e-4 + 2e-4));
}

TEST(PluginLoader, WhatAPluginMaterialThrowsNamesItsRecordMaterialAndLibrary) {
  // A material made as a deck makes it (MaterialFactory::create) forwards to
  // the plug-in's object, and its exceptions carry the record's place.
  load_plugin(plugin("throwing_material"), kWhere);
  const auto records = tokenize_deck("Material 4 ThrowingLink kn 2 throw_in evaluate", "deck.in");
  const MaterialFactory* f = MaterialRegistry::instance().find("ThrowingLink");
  ASSERT_NE(f, nullptr);
  const ParamSpec spec = f->params();
  const ParamValues v = parse_record(records.at(0), {true, true, 0, 0}, [&](const Token&) -> const ParamSpec& { return spec; });
  const auto m = f->create(v, 4, records.at(0).loc());
  EXPECT_EQ(m->elastic_stiffness(), Mat3(Vec3(2, 2, 2).asDiagonal()));
  test::MaterialPoint pt(*m);
  EXPECT_TRUE(pt.evaluate({1e-6, 0, 0}));
  EXPECT_DOUBLE_EQ(pt.sigma()[0], 2e-6);
  try {
    pt.evaluate({1e-4, 0, 0});
    ADD_FAILURE() << "no exception";
  } catch (const PluginFailure& e) {
    EXPECT_EQ(std::string(e.what()), "deck.in:1:1: Material 4 (ThrowingLink, from plug-in '" +
                                         fs::canonical(plugin("throwing_material")).string() +
                                         "'): evaluate() failed: ThrowingLink: strain table ends at 1e-5");
  }
}

TEST(PluginLoader, DeckPluginRecordIsLoadedBeforeMaterialsRelativeToTheDeck) {
  const fs::path dir = fs::temp_directory_path() / ("linkfem_plugin_deck_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string rel = fs::relative(plugin("mohr_coulomb"), dir).string();
  Deck deck;
  deck.path = (dir / "deck.in").string();
  // The Material record comes first on purpose: Plugin records are read before any Material.
  deck.text =
      "Analysis homogenization\nCell 4\nParticle 0 coords 1 1 1 radius 1\n"
      "Particle 1 coords 3 1 1 radius 1\nLink 0 particles 0 1 material 1\n" +
      std::string(kMc) + "0.5\nPlugin \"" + rel + "\"\n";
  deck.records = tokenize_deck(deck.text, deck.path);
  const ModelInput in =
      read_model_input(deck, [](const std::string&, const SourceLoc&) { return std::string(); });
  ASSERT_EQ(in.materials.count(1), 1u);
  EXPECT_EQ(in.materials.at(1).type, "MohrCoulombDamage");
  fs::remove_all(dir);
}

TEST(PluginLoader, PluginMaterialsGetTheDeclaredParameterChecks) {
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const std::string msg = error_of([] {
    material(
        "Material 1 MohrCoulombDamage kn 1 ks 0.4 eps0 1e-4 "
        "epsf 5e-4 c0 2e-4 tanphi 0.5");
  });
  EXPECT_NE(msg.find("test.in:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'tanphi'"), std::string::npos) << msg;
  const std::string neg = error_of([] { material(std::string(kMc) + "-0.1"); });
  EXPECT_NE(neg.find("mu"), std::string::npos) << neg;
}

TEST(PluginLoader, SearchPathVariableFindsAPluginByFileName) {
  ::setenv(kPluginPathVariable, ("/nonexistent:" + std::string(LINKFEM_TEST_PLUGIN_DIR)).c_str(), 1);
  EXPECT_EQ(plugin_search_path(), (std::vector<std::string>{"/nonexistent", LINKFEM_TEST_PLUGIN_DIR}));
  const std::string found = find_plugin("libmohr_coulomb.so", "/no/deck/dir", plugin_search_path(), kWhere);
  EXPECT_EQ(fs::canonical(found), fs::canonical(plugin("mohr_coulomb")));
  ::unsetenv(kPluginPathVariable);
}

// ---- bad plug-ins: each error names the plug-in and the place it was asked for.

TEST(PluginErrors, MissingFile) {
  const std::string msg = error_of([] { find_and_load_plugin("libnothere.so", "/some/deck/dir", kWhere); });
  EXPECT_EQ(
      msg.rfind("deck.in:3:8: plug-in 'libnothere.so' not found (looked for: /some/deck/dir/libnothere.so",
                0),
      0u)
      << msg;
  EXPECT_NE(msg.find("LINKFEM_PLUGIN_PATH"), std::string::npos) << msg;
}

TEST(PluginErrors, NotASharedLibrary) {
  const fs::path f =
      fs::temp_directory_path() / ("linkfem_not_a_plugin_" + std::to_string(::getpid()) + ".so");
  std::ofstream(f) << "this is text\n";
  const std::string msg = error_of([&] { load_plugin(f.string(), kWhere); });
  EXPECT_NE(msg.find("deck.in:3:8: plug-in '" + fs::canonical(f).string() +
                     "' cannot be loaded as a shared library"),
            std::string::npos)
      << msg;
  fs::remove(f);
}

TEST(PluginErrors, MissingEntryPoints) {
  const std::string none = error_of([] { load_plugin(plugin("no_entry"), kWhere); });
  EXPECT_NE(none.find("libno_entry.so' has no entry point 'linkfem_plugin_abi_version'"), std::string::npos)
      << none;
  const std::string reg = error_of([] { load_plugin(plugin("no_register"), kWhere); });
  EXPECT_NE(reg.find("libno_register.so' has no entry point 'linkfem_plugin_register'"), std::string::npos)
      << reg;
}

TEST(PluginErrors, OtherLinkFEMVersion) {
  const std::string msg = error_of([] { load_plugin(plugin("bad_version"), kWhere); });
  EXPECT_NE(
      msg.find("libbad_version.so' was built against LinkFEM 0.0.1, but this is LinkFEM " LINKFEM_VERSION),
      std::string::npos)
      << msg;
  EXPECT_FALSE(was_loaded("bad_version"));
}

TEST(PluginErrors, NameClashWithABuiltIn) {
  const std::string msg = error_of([] { load_plugin(plugin("clash_builtin"), kWhere); });
  EXPECT_NE(msg.find("deck.in:3:8: plug-in '" + fs::canonical(plugin("clash_builtin")).string() +
                     "' registers material 'LinkElastic', which is already registered (built-in)"),
            std::string::npos)
      << msg;
  EXPECT_EQ(MaterialRegistry::instance().find("LinkElastic")->origin, "built-in");
  EXPECT_FALSE(was_loaded("clash_builtin"));
}

TEST(PluginErrors, NameClashWithAnotherPlugin) {
  load_plugin(plugin("mohr_coulomb"), kWhere);
  const std::string msg = error_of([] { load_plugin(plugin("mohr_coulomb_copy"), kWhere); });
  EXPECT_NE(
      msg.find("libmohr_coulomb_copy.so' registers material 'MohrCoulombDamage', which is already registered "
               "(by plug-in '" +
               fs::canonical(plugin("mohr_coulomb")).string() + "')"),
      std::string::npos)
      << msg;
}

TEST(PluginErrors, RegistrationThatThrowsOrRegistersNothing) {
  const std::string t = error_of([] { load_plugin(plugin("throws"), kWhere); });
  EXPECT_NE(t.find("libthrows.so' failed in its registration function: cannot read my calibration table"),
            std::string::npos)
      << t;
  const std::string e = error_of([] { load_plugin(plugin("empty"), kWhere); });
  EXPECT_NE(e.find("libempty.so' registers no materials"), std::string::npos) << e;
}

TEST(PluginErrors, StaticRegistrarInAPlugin) {
  const std::string msg = error_of([] { load_plugin(plugin("static_registrar"), kWhere); });
  EXPECT_NE(msg.find("libstatic_registrar.so' registered materials while it was being opened"),
            std::string::npos)
      << msg;
  EXPECT_EQ(MaterialRegistry::instance().find("AnotherElasticFromPlugin"), nullptr);
}

TEST(PluginErrors, DeckRecordNeedsOneQuotedPath) {
  Deck deck;
  deck.path = "bad.in";
  deck.text = "Plugin libfoo.so\nAnalysis homogenization\n";
  deck.records = tokenize_deck(deck.text, deck.path);
  const std::string msg = error_of([&] { read_model_input(deck, {}); });
  EXPECT_EQ(msg.rfind("bad.in:1:8: Plugin expects one quoted path", 0), 0u) << msg;
}
