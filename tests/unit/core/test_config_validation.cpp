// Every validation message of the case-file parser, checked word for word: users read these.
#include <gtest/gtest.h>

#include <string>

#include "core/config_parse.hpp"
#include "core/config_sections.hpp"
#include "core/errors.hpp"

namespace {

/// The InputError message for `text` parsed as case.toml against the canonical schema.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    rmdo::parse_config(text, "case.toml", rmdo::case_schema(), overrides);
  } catch (const rmdo::InputError& e) {
    return e.what();
  }
  return "<no error>";
}

const std::string minimal = "[grid]\nfile = \"wing.ugrid\"\n[freestream]\nmach = 0.5\n";

TEST(ConfigValidation, MinimalCaseIsValid) { EXPECT_EQ(error_of(minimal), "<no error>"); }

TEST(ConfigValidation, UnknownKeySuggestsNearestKey) {
  EXPECT_EQ(error_of(minimal + "[solver]\ncfl_mx = 5.0\n"),
            "case.toml:6: [solver] unknown key 'cfl_mx'; did you mean 'cfl_max'?");
}

TEST(ConfigValidation, UnknownKeyWithoutNearMatchListsValidKeys) {
  EXPECT_EQ(error_of(minimal + "[grid]\n"),
            "case.toml:5: TOML syntax error: table (\"grid\") already exists.");
  EXPECT_EQ(error_of("[grid]\nfile = \"a\"\nzzzzzzzz = 1\n[freestream]\nmach = 0.5\n"),
            "case.toml:3: [grid] unknown key 'zzzzzzzz' (valid keys: file, format, scale, two_dimensional, renumber)");
}

TEST(ConfigValidation, KeyInTheWrongSectionNamesItsSection) {
  EXPECT_EQ(error_of(minimal + "[solver]\nalpha_deg = 2.0\n"),
            "case.toml:6: [solver] unknown key 'alpha_deg'; 'alpha_deg' belongs in [freestream]");
}

TEST(ConfigValidation, UnknownSectionSuggestsNearestSection) {
  EXPECT_EQ(error_of(minimal + "[solvr]\ncfl_max = 5.0\n"),
            "case.toml:5: unknown section [solvr]; did you mean [solver]?");
}

TEST(ConfigValidation, KeyOutsideAnySection) {
  EXPECT_EQ(error_of("mach = 0.5\n" + minimal),
            "case.toml:1: key 'mach' is outside any section; it belongs in [freestream]");
}

TEST(ConfigValidation, WrongTypeNamesExpectedAndGivenType) {
  EXPECT_EQ(error_of(minimal + "[solver]\niterations = 3.5\n"),
            "case.toml:6: [solver] key 'iterations' must be an integer, got a floating-point number (3.5)");
  EXPECT_EQ(error_of(minimal + "[output]\nvtk = \"yes\"\n"),
            "case.toml:6: [output] key 'vtk' must be a boolean (true or false), got a string (\"yes\")");
  EXPECT_EQ(error_of("[grid]\nfile = 3\n[freestream]\nmach = 0.5\n"),
            "case.toml:2: [grid] key 'file' must be a string, got an integer (3)");
}

TEST(ConfigValidation, IntegerLiteralIsAcceptedForARealKey) {
  const auto cfg = rmdo::parse_config(minimal + "[solver]\ncfl_max = 100\n", "case.toml", rmdo::case_schema());
  EXPECT_EQ(cfg.get<double>("solver.cfl_max"), 100.0);
}

TEST(ConfigValidation, OutOfRangeValueShowsTheInterval) {
  EXPECT_EQ(error_of("[grid]\nfile = \"a\"\n[freestream]\nmach = -0.5\n"),
            "case.toml:4: [freestream] key 'mach' = -0.5 is outside the allowed range [0, 30]");
  EXPECT_EQ(error_of(minimal + "[solver]\ncfl_start = 0\n"),
            "case.toml:6: [solver] key 'cfl_start' = 0.0 is outside the allowed range (0, 1e8]");
  EXPECT_EQ(error_of(minimal + "[rotor]\nn_blades = 0\n"),
            "case.toml:6: [rotor] key 'n_blades' = 0 is outside the allowed range [1, 64]");
}

TEST(ConfigValidation, NonFiniteRealIsRejected) {
  EXPECT_EQ(error_of(minimal + "[solver]\ncfl_max = inf\n"),
            "case.toml:6: [solver] key 'cfl_max' = inf must be finite");
}

TEST(ConfigValidation, ArrayLengthAndElementsAreChecked) {
  EXPECT_EQ(error_of(minimal + "[motion]\naxis = [0.0, 1.0]\n"),
            "case.toml:6: [motion] key 'axis' must have 3 elements, got 2");
  EXPECT_EQ(error_of(minimal + "[motion]\naxis = [0.0, \"y\", 1.0]\n"),
            "case.toml:6: [motion] key 'axis' must be an array of 3 numbers, but element 2 is a string (\"y\")");
}

TEST(ConfigValidation, MissingRequiredKeyNamesSectionLine) {
  EXPECT_EQ(error_of("[grid]\nformat = \"su2\"\n[freestream]\nmach = 0.5\n"),
            "case.toml:1: [grid] missing required key 'file'");
  EXPECT_EQ(error_of("[freestream]\nmach = 0.5\n"), "case.toml: [grid] missing required key 'file'");
}

TEST(ConfigValidation, BadEnumListsAllowedValuesAndSuggests) {
  EXPECT_EQ(error_of(minimal + "[equations]\ntype = \"des\"\n"),
            "case.toml:6: [equations] key 'type' = 'des' is not one of: euler, laminar, navier-stokes, "
            "rans-sa, rans-sa-neg");
  // A valid type whose requirements are unmet names the missing key instead.
  EXPECT_EQ(error_of(minimal + "[equations]\ntype = \"navier-stokes\"\n"),
            "case.toml:3: [freestream] missing key 'reynolds', required when [equations] type = 'navier-stokes'");
  EXPECT_EQ(error_of(minimal + "[equations]\ntype = \"rans_sa\"\n"),
            "case.toml:6: [equations] key 'type' = 'rans_sa' is not one of: euler, laminar, navier-stokes, "
            "rans-sa, rans-sa-neg; "
            "did you mean 'rans-sa'?");
}

TEST(ConfigValidation, ConditionallyRequiredKey) {
  EXPECT_EQ(error_of(minimal + "[equations]\ntype = \"rans-sa\"\n"),
            "case.toml:3: [freestream] missing key 'reynolds', required when [equations] type = 'rans-sa'");
  EXPECT_EQ(error_of(minimal + "reynolds = 1e6\n[equations]\ntype = \"rans-sa\"\n"), "<no error>");
}

TEST(ConfigValidation, ConflictingKeys) {
  EXPECT_EQ(error_of(minimal + "[time]\nstep_s = 0.001\nstep_deg = 1.0\n"),
            "case.toml:7: [time] key 'step_deg' cannot be given together with 'step_s' (case.toml:6); "
            "give one of them");
}

TEST(ConfigValidation, TomlSyntaxErrorNamesFileAndLine) {
  EXPECT_EQ(error_of("[grid]\nfile \"a\"\n"),
            "case.toml:2: TOML syntax error: missing key-value separator `=`");
  EXPECT_EQ(error_of("[grid]\nfile = \"a\nx = 1\n"),
            "case.toml:2: TOML syntax error: the next token is not a valid string");
}

TEST(ConfigValidation, ProbeBlocksAreValidated) {
  const std::string probes = minimal +
                             "[[output.probe]]\n"           // 5
                             "name = \"p1\"\n"              // 6
                             "quantiy = \"cp\"\n"           // 7
                             "location = [1.0, 0.0, 0.0]\n" // 8
                             "[[output.probe]]\n"           // 9
                             "name = \"p2\"\n"              // 10
                             "quantity = \"cp\"\n"          // 11
                             "location = [1.0, 0.0]\n";     // 12
  EXPECT_EQ(error_of(probes),
            "case.toml:7: [[output.probe]] unknown key 'quantiy'; did you mean 'quantity'?\n"
            "case.toml:12: [[output.probe]] key 'location' must have 3 elements, got 2");
  EXPECT_EQ(error_of(minimal + "[[output.probe]]\nname = \"p1\"\nquantity = \"cp\"\nlocation = [0,0,0]\n"
                               "[[output.probe]]\nname = \"p1\"\nquantity = \"mach\"\nlocation = [1,0,0]\n"),
            "case.toml:10: [[output.probe]] key 'name' = 'p1' is already used by the block at line 5");
  EXPECT_EQ(error_of(minimal + "[[output.probe]]\nname = \"9 lives\"\nquantity = \"cp\"\nlocation = [0,0,0]\n"),
            "case.toml:6: [[output.probe]] key 'name' = '9 lives' must be a letter followed by letters, digits "
            "or '_'");
  EXPECT_EQ(error_of(minimal + "[output.probe]\nname = \"p\"\n"),
            "case.toml:5: [output] key 'probe' must be an array of tables ([[output.probe]]), got a table");
}

TEST(ConfigValidation, AllProblemsOfAFileAreReportedTogetherInLineOrder) {
  const std::string text =
      "[grid]\n"                 // 1
      "fil = \"a.ugrid\"\n"      // 2
      "[freestream]\n"           // 3
      "mach = 40.0\n"            // 4
      "[solver]\n"               // 5
      "iterations = \"many\"\n"; // 6
  EXPECT_EQ(error_of(text, {"solver.cfl_mx=5"}),
            "case.toml:2: [grid] unknown key 'fil'; did you mean 'file'?\n"
            "case.toml:4: [freestream] key 'mach' = 40.0 is outside the allowed range [0, 30]\n"
            "case.toml:6: [solver] key 'iterations' must be an integer, got a string (\"many\")\n"
            "--set solver.cfl_mx=5: [solver] unknown key 'cfl_mx'; did you mean --set solver.cfl_max=5?");
}

TEST(ConfigValidation, MisspeltRequiredKeyIsReportedOnce) {
  EXPECT_EQ(error_of("[grid]\nfile = \"a\"\n[freestream]\nMahc = 0.5\n"),
            "case.toml:4: [freestream] unknown key 'Mahc'; did you mean 'mach'?");
  EXPECT_EQ(error_of("[grid]\nformat = \"su2\"\n[freestream]\nmach = 0.5\n"),
            "case.toml:1: [grid] missing required key 'file'");
}

TEST(ConfigValidation, EmptyFileReportsEveryRequiredKey) {
  EXPECT_EQ(error_of(""),
            "case.toml: [grid] missing required key 'file'\n"
            "case.toml: [freestream] missing required key 'mach'");
}

TEST(ConfigValidation, BinaryGarbageIsASyntaxErrorNotACrash) {
  const std::string garbage("\x01\xff\xfe[[\x00=\x7f", 9);
  const auto msg = error_of(garbage);
  EXPECT_EQ(msg.rfind("case.toml:1: TOML syntax error: ", 0), 0u) << msg;
}

TEST(ConfigValidation, MissingFileIsAnIoError) {
  EXPECT_THROW(rmdo::load_config("/nonexistent/case.toml", rmdo::case_schema()), rmdo::IoError);
}

}  // namespace
