// Typed accessors, defaults, --set overrides, the effective-config text and the case hash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/case_hash.hpp"
#include "core/config_parse.hpp"
#include "core/config_sections.hpp"
#include "core/did_you_mean.hpp"
#include "core/errors.hpp"

namespace {

const std::string hover =
    "[grid]\n"
    "file = \"grids/rotor.ugrid\"\n"
    "[freestream]\n"
    "mach = 0.0\n"
    "reynolds = 2.5e6\n"
    "[equations]\n"
    "type = \"rans-sa\"\n"
    "[solver]\n"
    "iterations = 2000\n"
    "[motion]\n"
    "axis = [0, 0, -1]\n"
    "[[output.probe]]\n"
    "name = \"tip\"\n"
    "quantity = \"cp\"\n"
    "location = [1.0, 0.0, 0.1]\n";

rmdo::Config parse(const std::string& text, const std::vector<std::string>& sets = {}) {
  return rmdo::parse_config(text, "cases/hover.toml", rmdo::case_schema(), sets);
}

TEST(ConfigAccess, TypedAccessorsReturnGivenValues) {
  const auto cfg = parse(hover);
  EXPECT_EQ(cfg.get<std::string>("grid.file"), "grids/rotor.ugrid");
  EXPECT_EQ(cfg.get<double>("freestream.mach"), 0.0);
  EXPECT_EQ(cfg.get<double>("freestream.reynolds"), 2.5e6);
  EXPECT_EQ(cfg.get<int>("solver.iterations"), 2000);
  EXPECT_EQ(cfg.get<std::int64_t>("solver.iterations"), 2000);
  EXPECT_EQ(cfg.get<std::vector<double>>("motion.axis"), (std::vector<double>{0.0, 0.0, -1.0}));
  EXPECT_EQ(cfg.where("solver.iterations"), "cases/hover.toml:9");
  EXPECT_TRUE(cfg.is_given("solver.iterations"));
}

TEST(ConfigAccess, DefaultsFillUngivenKeys) {
  const auto cfg = parse(hover);
  EXPECT_EQ(cfg.get<double>("equations.gamma"), 1.4);
  EXPECT_EQ(cfg.get<std::string>("grid.format"), "auto");
  EXPECT_EQ(cfg.get<bool>("output.vtk"), false);
  EXPECT_EQ(cfg.get<std::string>("time.scheme"), "bdf2");
  EXPECT_FALSE(cfg.is_given("equations.gamma"));
  EXPECT_EQ(cfg.where("equations.gamma"), "default");
  EXPECT_FALSE(cfg.has("time.step_s"));
  EXPECT_EQ(cfg.get_optional<double>("time.step_s"), std::nullopt);
  EXPECT_EQ(cfg.get_optional<double>("freestream.reynolds"), 2.5e6);
}

TEST(ConfigAccess, MisuseIsAProgrammingError) {
  const auto cfg = parse(hover);
  EXPECT_THROW(cfg.get<double>("solver.iterations"), std::logic_error);  // declared integer
  EXPECT_THROW(cfg.get<double>("solver.nonexistent"), std::logic_error);
  EXPECT_THROW(cfg.get<double>("time.step_s"), std::logic_error);  // optional and unset
  EXPECT_THROW(cfg.get<std::uint8_t>("solver.iterations"), std::logic_error);  // 2000 > 255
}

TEST(ConfigAccess, EnumsAndTableArrays) {
  enum class Eq { euler, laminar, rans_sa };
  const auto cfg = parse(hover);
  EXPECT_EQ(cfg.get_enum<Eq>("equations.type",
                             {{"euler", Eq::euler}, {"laminar", Eq::laminar}, {"rans-sa", Eq::rans_sa}}),
            Eq::rans_sa);
  const auto out = rmdo::output_params(cfg);
  ASSERT_EQ(out.probes.size(), 1u);
  EXPECT_EQ(out.probes[0].name, "tip");
  EXPECT_EQ(out.probes[0].quantity, "cp");
  EXPECT_EQ(out.probes[0].location[2], 0.1);
  EXPECT_EQ(cfg.records("output.probe")[0].line, 12u);
}

TEST(ConfigAccess, InputPathIsRelativeToTheCaseFile) {
  const auto cfg = parse(hover);
  EXPECT_EQ(cfg.input_path("grid.file"), std::filesystem::path("cases/grids/rotor.ugrid"));
  const auto cli = apply_overrides(cfg, {"grid.file=other.su2"});
  EXPECT_EQ(cli.input_path("grid.file"), std::filesystem::path("other.su2"));
}

TEST(ConfigOverrides, ValuesAreParsedWithTheDeclaredType) {
  const auto cfg = parse(hover, {"solver.cfl_max=500", "output.vtk=true", "motion.axis=[1, 0, 0]",
                                 "equations.type=laminar", "grid.file=\"quoted name.ugrid\"",
                                 "motion.center=0.5,0,0", "solver.kappa=-0.25"});
  EXPECT_EQ(cfg.get<double>("solver.cfl_max"), 500.0);
  EXPECT_TRUE(cfg.get<bool>("output.vtk"));
  EXPECT_EQ(cfg.get<std::vector<double>>("motion.axis"), (std::vector<double>{1.0, 0.0, 0.0}));
  EXPECT_EQ(cfg.get<std::vector<double>>("motion.center"), (std::vector<double>{0.5, 0.0, 0.0}));
  EXPECT_EQ(cfg.get<std::string>("equations.type"), "laminar");
  EXPECT_EQ(cfg.get<std::string>("grid.file"), "quoted name.ugrid");
  EXPECT_EQ(cfg.get<double>("solver.kappa"), -0.25);
  EXPECT_EQ(cfg.where("solver.cfl_max"), "--set solver.cfl_max=500");
}

TEST(ConfigOverrides, LaterOverrideWinsAndOverridesBeatTheFile) {
  const auto cfg = parse(hover, {"solver.iterations=10", "solver.iterations=20"});
  EXPECT_EQ(cfg.get<int>("solver.iterations"), 20);
}

TEST(ConfigOverrides, RequiredKeyMayComeFromSet) {
  const auto cfg = parse("[freestream]\nmach = 0.3\n", {"grid.file=box.ugrid"});
  EXPECT_EQ(cfg.get<std::string>("grid.file"), "box.ugrid");
}

std::string override_error(const std::vector<std::string>& sets) {
  try {
    apply_overrides(parse(hover), sets);
  } catch (const rmdo::InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ConfigOverrides, EveryBadOverrideIsReported) {
  EXPECT_EQ(override_error({"solver.cfl_mx=5"}),
            "--set solver.cfl_mx=5: [solver] unknown key 'cfl_mx'; did you mean --set solver.cfl_max=5?");
  EXPECT_EQ(override_error({"solvr.cfl_max=5"}),
            "--set solvr.cfl_max=5: unknown section [solvr]; did you mean --set solver.cfl_max=5?");
  EXPECT_EQ(override_error({"cfl_max=5"}),
            "--set cfl_max=5: expected section.key=value; did you mean --set turbulence.cfl_max=5 or --set "
            "solver.cfl_max=5?");
  EXPECT_EQ(override_error({"solver.cfl_max"}),
            "--set solver.cfl_max: expected section.key=value; did you mean --set solver.cfl_max=VALUE?");
  EXPECT_EQ(override_error({"solver.iterations=many"}),
            "--set solver.iterations=many: [solver] key 'iterations' must be an integer, got 'many'");
  EXPECT_EQ(override_error({"solver.iterations=1.5"}),
            "--set solver.iterations=1.5: [solver] key 'iterations' must be an integer, got '1.5'");
  EXPECT_EQ(override_error({"output.vtk=yes"}),
            "--set output.vtk=yes: [output] key 'vtk' must be a boolean (true or false), got 'yes'");
  EXPECT_EQ(override_error({"freestream.mach=-1"}),
            "--set freestream.mach=-1: [freestream] key 'mach' = -1.0 is outside the allowed range [0, 30]");
  EXPECT_EQ(override_error({"equations.type=rans"}),
            "--set equations.type=rans: [equations] key 'type' = 'rans' is not one of: euler, laminar, "
            "navier-stokes, rans-sa, rans-sa-neg");
  EXPECT_EQ(override_error({"output.probe=x"}),
            "--set output.probe=x: [output] key 'probe' is an array of tables and cannot be set with --set; "
            "edit the case file");
  EXPECT_EQ(override_error({"motion.axis=1,x,0"}),
            "--set motion.axis=1,x,0: [motion] key 'axis' must be an array of 3 numbers, got '1,x,0'");
  EXPECT_EQ(override_error({"solver.cfl_mx=5", "output.vtk=yes"}),
            "--set solver.cfl_mx=5: [solver] unknown key 'cfl_mx'; did you mean --set solver.cfl_max=5?\n"
            "--set output.vtk=yes: [output] key 'vtk' must be a boolean (true or false), got 'yes'");
  EXPECT_EQ(override_error({"time.step_s=0.01", "time.step_deg=2"}),
            "--set time.step_deg=2: [time] key 'step_deg' cannot be given together with 'step_s' "
            "(--set time.step_s=0.01); give one of them");
}

TEST(ConfigOverrides, OriginalConfigIsUnchanged) {
  const auto cfg = parse(hover);
  const auto changed = apply_overrides(cfg, {"solver.cfl_max=1"});
  EXPECT_EQ(cfg.get<double>("solver.cfl_max"), 200.0);
  EXPECT_EQ(changed.get<double>("solver.cfl_max"), 1.0);
}

TEST(ConfigEffective, ToTomlReadsBackToTheSameConfig) {
  const auto cfg = parse(hover, {"solver.cfl_max=123.5"});
  const auto again = rmdo::parse_config(cfg.to_toml(), "effective.toml", rmdo::case_schema());
  EXPECT_EQ(again.canonical_text(), cfg.canonical_text());
  EXPECT_EQ(again.records("output.probe").size(), 1u);
}

TEST(ConfigEffective, CanonicalTextIsSortedAndIncludesDefaults) {
  const auto text = parse(hover).canonical_text();
  EXPECT_NE(text.find("equations.gamma = 1.4\n"), std::string::npos);
  EXPECT_NE(text.find("freestream.reynolds = 2500000.0\n"), std::string::npos);
  EXPECT_LT(text.find("equations.gamma"), text.find("freestream.mach"));
  EXPECT_EQ(text.find("output.dir"), std::string::npos);         // not hashed
  EXPECT_EQ(text.find("solver.iterations"), std::string::npos);  // not hashed
}

TEST(CaseHash, Fnv1aMatchesPublishedVectors) {
  // Test vectors of the FNV reference (Fowler/Noll/Vo): "" and "a".
  EXPECT_EQ(rmdo::fnv1a_64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(rmdo::fnv1a_64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(rmdo::hex64(0xaf63dc4c8601ec8cULL), "af63dc4c8601ec8c");
}

TEST(CaseHash, SameEffectiveConfigSameHash) {
  const auto a = parse(hover);
  // Same physics written differently: defaults spelled out, keys reordered, run length changed.
  const auto b = parse("[freestream]\nreynolds = 2500000\nmach = 0\nalpha_deg = 0.0\n"
                       "[grid]\nfile = \"grids/rotor.ugrid\"\n"
                       "[equations]\ntype = \"rans-sa\"\n[motion]\naxis = [0.0, 0.0, -1.0]\n",
                       {"solver.iterations=5"});
  EXPECT_EQ(rmdo::case_hash(a), rmdo::case_hash(b));
  EXPECT_EQ(rmdo::case_hash(a).size(), 16u);
  const auto c = apply_overrides(a, {"solver.kappa=0.3333"});
  EXPECT_NE(rmdo::case_hash(a), rmdo::case_hash(c));
}

TEST(DidYouMean, DistanceCountsTranspositionsAndIgnoresCase) {
  EXPECT_EQ(rmdo::edit_distance("cfl_mx", "cfl_max"), 1u);
  EXPECT_EQ(rmdo::edit_distance("mahc", "mach"), 1u);
  EXPECT_EQ(rmdo::edit_distance("MACH", "mach"), 0u);
  EXPECT_EQ(rmdo::edit_distance("", "abc"), 3u);
  EXPECT_EQ(rmdo::closest_match("itrations", {"iterations", "cfl_max"}), "iterations");
  EXPECT_EQ(rmdo::closest_match("zzzz", {"iterations", "cfl_max"}), std::nullopt);
}

TEST(ConfigSchemaDeclaration, ContradictoryDeclarationsAreCaught) {
  rmdo::ConfigSchema schema;
  auto s = schema.section("solver");
  EXPECT_THROW(s.real("x", -1.0, "doc").greater_than(0.0), std::logic_error);
  EXPECT_THROW(s.choice("c", "d", {"a", "b"}, "doc"), std::logic_error);
  s.real("y", 1.0, "doc");
  EXPECT_THROW(s.real("y", 1.0, "doc"), std::logic_error);
  EXPECT_THROW(s.real("Bad-Name", 1.0, "doc"), std::logic_error);
  EXPECT_THROW(s.string("p", "a b", "doc").pattern("[a-z]+", "lowercase"), std::logic_error);
}

TEST(ConfigSchemaDeclaration, ModulesAddKeysWithOneLine) {
  auto schema = rmdo::case_schema();
  schema.section("solver").real("relaxation", 0.8, "Under-relaxation of the update").range(0.0, 1.0);
  const auto cfg = rmdo::parse_config("[grid]\nfile = \"g\"\n[freestream]\nmach = 0.2\n[solver]\nrelaxation = 0.5\n",
                                      "case.toml", std::move(schema));
  EXPECT_EQ(cfg.get<double>("solver.relaxation"), 0.5);
}

}  // namespace
