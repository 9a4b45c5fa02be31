// Tests of engine/study/study_overrides: --set key=value applied to the parsed study before it
// is read, validated like the file, errors naming the override; and a study read from standard
// input (parse_study_file("-")).

#include "engine/study/study_overrides.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

const char* kStudy =
    "# a comment\n"
    "[study]\n"
    "name = \"t\"\n"
    "[model]\n"
    "nodes = 11\n"
    "[model.support_A]\n"
    "k_r_y = 100.0\n"
    "[sweep]\n"
    "method = \"grid\"\n"
    "[[sweep.parameter]]\n"
    "path = \"imperfection.force_N\"\n"
    "values = [1.0, 2.0]\n";

StudyFileError override_error(const std::vector<std::string>& sets) {
  try {
    parse_study_text(kStudy, "t.toml", sets);
  } catch (const StudyFileError& e) {
    return e;
  }
  ADD_FAILURE() << "no StudyFileError";
  return StudyFileError("", {}, "", "", "");
}

TEST(StudyOverrides, ReplaceAndAddKeysLikeTheFile) {
  const StudyDefinition plain = parse_study_text(kStudy, "t.toml");
  const StudyDefinition s = parse_study_text(
      kStudy, "t.toml",
      {"model.support_A.k_r_y=250", "model.support_B.k_r_z=1e11", "controller.kind=lqr", "study.name=trial",
       "load.end_N = 4200.5", "model.nodes=13", "model.nodes=15"});
  EXPECT_EQ(plain.model.support_A.k_r_y, 100.0);
  EXPECT_EQ(s.model.support_A.k_r_y, 250.0);       // replaced (an integer read as a number)
  EXPECT_EQ(s.model.support_B.k_r_z, 1e11);        // a table the file does not have
  EXPECT_EQ(s.controller.kind, control::ControllerKind::lqr);  // a bare word is a string
  EXPECT_EQ(s.study.name, "trial");
  EXPECT_EQ(s.load.end_N, 4200.5);                  // spaces around '=' are TOML
  EXPECT_EQ(s.model.nodes, 15);                     // the later override wins
  EXPECT_EQ(s.sweep.parameters.size(), 1u);         // the rest of the file as it was
  EXPECT_EQ(s.text, kStudy);                        // the text is kept as read ...
  EXPECT_EQ(s.overrides.size(), 7u);                // ... and the overrides beside it
  EXPECT_EQ(s.overrides[0], "model.support_A.k_r_y=250");
  // Where each key comes from: the file's line, or the override.
  EXPECT_EQ(s.positions.at("model.support_A.k_r_y").source, "--set model.support_A.k_r_y=250");
  EXPECT_EQ(s.positions.at("model.nodes").source, "--set model.nodes=15");
  EXPECT_EQ(s.positions.at("study.name").source, "--set study.name=trial");
  EXPECT_EQ(plain.positions.at("model.nodes").line, 5);
  EXPECT_TRUE(plain.positions.at("model.nodes").source.empty());
}

TEST(StudyOverrides, ErrorsNameTheOverride) {
  struct Case {
    std::vector<std::string> sets;
    std::string message;
  } cases[] = {
      {{"model.support_A.k_r_y=-5"},
       "--set model.support_A.k_r_y=-5: model.support_A.k_r_y = -5: must be >= 0, in [0, 1e+12] N m/rad (a "
       "rotational support stiffness)"},
      {{"model.support_A.k_r_yy=5"}, "--set model.support_A.k_r_yy=5: model.support_A.k_r_yy = 5: unknown key (did you mean 'k_r_y'?)"},
      {{"model.nodes=1.5"}, "--set model.nodes=1.5: model.nodes = 1.5: must be an integer"},
      {{"controller.kind=lqrr"},
       "--set controller.kind=lqrr: controller.kind = \"lqrr\": must be one of: none, lqr, integral_lqr, integral_lqg (did you mean 'lqr'?)"},
      {{"model.support_A=3"}, "--set model.support_A=3: model.support_A = 3: must be a table"},
      {{"model.nodes.x=3"}, "--set model.nodes.x=3: model.nodes: is a value in the study, not a table"},
      {{"sweep.parameter.values=[1]"},
       "--set sweep.parameter.values=[1]: sweep.parameter: is an array of tables ([[sweep.parameter]]): --set cannot "
       "reach inside it; edit the file"},
      {{"nodes"}, "--set nodes: must be key=value, e.g. --set model.support_A.k_r_y=200"},
      {{"=3"}, "--set =3: must be key=value, e.g. --set model.support_A.k_r_y=200"},
      {{"model..nodes=3"}, "--set model..nodes=3: must be key=value with a dotted study key (TOML: "},
      {{"model.nodes=9", "model.beam_length_m=-1"}, "--set model.beam_length_m=-1: model.beam_length_m = -1: "},
  };
  for (const Case& c : cases) {
    const StudyFileError e = override_error(c.sets);
    EXPECT_EQ(std::string(e.what()).substr(0, c.message.size()), c.message) << e.what();
    EXPECT_EQ(e.file(), "--set " + c.sets.back()) << e.what();
    EXPECT_EQ(e.position().line, 0) << e.what();
  }
}

// The keys the overrides set, each with its value as TOML text; the last of a key wins.
TEST(StudyOverrides, OverriddenKeysAsTomlText) {
  const std::vector<OverriddenKey> keys =
      overridden_keys({"model.nodes=9", "controller.kind=lqr", "load = {end_N = 4500.5, start_N = 100}",
                       "model.nodes=13", "controller.q.q1_y=1e14"});
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_EQ(keys[0].path, "controller.kind");
  EXPECT_EQ(keys[0].value_text, "\"lqr\"");
  EXPECT_EQ(keys[1].path, "load.end_N");
  EXPECT_EQ(keys[1].value_text, "4500.5");
  EXPECT_EQ(keys[2].path, "load.start_N");
  EXPECT_EQ(keys[2].value_text, "100");
  EXPECT_EQ(keys[3].path, "model.nodes");
  EXPECT_EQ(keys[3].value_text, "13");
  EXPECT_EQ(keys[4].path, "controller.q.q1_y");
  EXPECT_EQ(toml::parse("v = " + keys[4].value_text)["v"].value<double>(), 1e14);
}

// An error in the file itself still points at the file's line, with or without overrides.
TEST(StudyOverrides, FileErrorsStayAtTheirLine) {
  try {
    parse_study_text(std::string(kStudy) + "[load]\nend_N = \"x\"\n", "t.toml", {"model.nodes=9"});
    ADD_FAILURE() << "no error";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(std::string(e.what()), "t.toml:14:9: load.end_N = \"x\": must be a number");
  }
}

TEST(StudyOverrides, StudyFromStandardInput) {
  std::FILE* tmp = std::tmpfile();
  ASSERT_NE(tmp, nullptr);
  std::fputs(kStudy, tmp);
  std::rewind(tmp);
  const int saved = dup(STDIN_FILENO);
  ASSERT_GE(dup2(fileno(tmp), STDIN_FILENO), 0);
  std::cin.clear();
  StudyDefinition s;
  try {
    s = parse_study_file("-", {"model.nodes=9"});
  } catch (...) {
    dup2(saved, STDIN_FILENO);
    throw;
  }
  dup2(saved, STDIN_FILENO);
  close(saved);
  std::fclose(tmp);
  EXPECT_EQ(s.file, kStandardInput);
  EXPECT_EQ(s.text, kStudy);
  EXPECT_EQ(s.model.nodes, 9);
  EXPECT_EQ(s.study.name, "t");
}

}  // namespace
}  // namespace buckle::study
