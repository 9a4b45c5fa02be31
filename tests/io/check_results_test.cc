// check_results_file() and `buckle check-results`: a good file passes; files broken in one
// way each (a missing dataset, wrong units, a newer schema_version, a wrong dtype, an
// inconsistent dimension, a bad enum in a completed row, a wrong study hash, not HDF5) fail with
// a message that names the HDF5 path. The CLI exits 0 / 2 (cli_common.h kBadInput).

#include "engine/io/check_results.h"

#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <nlohmann/json.hpp>

#include "engine/io/hdf5_access.h"
#include "engine/io/results_schema.h"
#include "engine/io/study_hash.h"
#include "tests/io/results_fixtures.h"
#include "tests/support/paths.h"

namespace buckle::io::test {
namespace {

// 4 rows, rows 0 and 1 completed, one trace.
std::string good_file(const TempDir& dir, const std::string& name = "good.h5") {
  const std::string path = dir.file(name);
  ResultsFile f = ResultsFile::create(path, test_layout(4), shard_root(4), test_nominal(), false);
  f.write_row(0, row_from(0, 0));
  f.write_row(1, row_from(1, 4));  // an error row
  f.write_trace(1, trace_from(1, 4, 5));
  f.write_optimization_entry(0, {{1, 2}, 1, 2, "ok", 3});
  f.close();
  return path;
}

bool has_problem(const CheckReport& r, const std::string& text) {
  return std::find(r.problems.begin(), r.problems.end(), text) != r.problems.end();
}

std::string problems_text(const CheckReport& r) { return ::testing::PrintToString(r.problems); }

buckle::test::CommandResult check_cli(const std::string& path, const std::string& options = "") {
  return buckle::test::run_command(buckle::test::buckle_binary() + " check-results " + options + " '" + path + "'");
}

// Replaces a dataset by one of another type / shape, keeping units and description.
void replace_dataset(const std::string& file, const std::string& path, const H5::DataType& type,
                     const std::vector<hsize_t>& dims) {
  H5::H5File h(file, H5F_ACC_RDWR);
  std::string units, description;
  {
    const H5::DataSet old = h.openDataSet(path);
    if (h5::attribute_exists(old, "units")) units = h5::read_string_attribute(old, "units");
    description = h5::read_string_attribute(old, "description");
  }
  h.unlink(path);
  H5::DataSet d = h.createDataSet(path, type, H5::DataSpace(static_cast<int>(dims.size()), dims.data()));
  if (!units.empty()) h5::create_attribute(d, "units", Dtype{DtypeKind::string, 0}, units);
  h5::create_attribute(d, "description", Dtype{DtypeKind::string, 0}, description);
}

TEST(CheckResults, AcceptsAGoodFile) {
  TempDir dir;
  const std::string path = good_file(dir);
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(r.ok()) << problems_text(r);
  EXPECT_EQ(r.summary,
            "buckle-results v2, study 'io_test' (monte_carlo, evaluate=both), shard 2/3, 2 of 4 rows completed "
            "(1 ok, 1 error), 3 parameters, 1 of 3 trace slots used");
  EXPECT_EQ(r.facts["n_completed"], 2);
  EXPECT_EQ(r.facts["dimensions"]["trace_capacity"], 8);

  const auto cli = check_cli(path);
  EXPECT_EQ(cli.exit_code, 0) << cli.output;
  EXPECT_EQ(cli.output, "ok: " + path + ": " + r.summary + "\n");
}

TEST(CheckResults, ReportsAMissingDataset) {
  TempDir dir;
  const std::string path = good_file(dir);
  H5::H5File(path, H5F_ACC_RDWR).unlink("/samples/F_max_N");
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems, std::vector<std::string>{"/samples/F_max_N: dataset is missing"});
  const auto cli = check_cli(path);
  EXPECT_EQ(cli.exit_code, 2) << cli.output;
  EXPECT_NE(cli.output.find(path + ": /samples/F_max_N: dataset is missing\n"), std::string::npos) << cli.output;
}

TEST(CheckResults, AMissingGroupIsReportedOnce) {
  TempDir dir;
  const std::string path = good_file(dir);
  H5::H5File(path, H5F_ACC_RDWR).unlink("/nominal/gain_schedule");
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems, std::vector<std::string>{"/nominal/gain_schedule: group is missing"});
}

TEST(CheckResults, ReportsWrongAndMissingUnits) {
  TempDir dir;
  const std::string path = good_file(dir);
  {
    H5::H5File h(path, H5F_ACC_RDWR);
    H5::DataSet d = h.openDataSet("/samples/F_max_N");
    d.removeAttr("units");
    h5::create_attribute(d, "units", Dtype{DtypeKind::string, 0}, "kN");
    h.openDataSet("/nominal/admissible_deflection_m").removeAttr("units");
  }
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems.size(), 2u) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/samples/F_max_N: units is 'kN', the schema says 'N'")) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/nominal/admissible_deflection_m: attribute 'units' is missing (the schema says 'm')"))
      << problems_text(r);
  EXPECT_EQ(check_cli(path).exit_code, 2);
}

TEST(CheckResults, RejectsAnotherSchemaVersion) {
  TempDir dir;
  const std::string path = good_file(dir);
  {
    H5::H5File h(path, H5F_ACC_RDWR);
    const int64_t version = 3;
    h.openGroup("/").openAttribute("schema_version").write(H5::PredType::NATIVE_INT64, &version);
  }
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems, std::vector<std::string>{"/: schema_version is 3; this buckle supports schema_version 1 to 2"});
  const auto cli = check_cli(path);
  EXPECT_EQ(cli.exit_code, 2);
  EXPECT_NE(cli.output.find("schema_version is 3"), std::string::npos) << cli.output;
}

TEST(CheckResults, ReportsWrongDtypes) {
  TempDir dir;
  const std::string path = good_file(dir);
  replace_dataset(path, "/samples/wall_time_s", H5::PredType::IEEE_F32LE, {4});
  replace_dataset(path, "/samples/status", H5::StrType(H5::PredType::C_S1, H5T_VARIABLE), {4});
  replace_dataset(path, "/samples/unstable_mode", H5::PredType::STD_I64LE, {4});
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(has_problem(r, "/samples/wall_time_s: dtype is float32, the schema says float64")) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/samples/status: dtype is variable-length string, the schema says string32"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/samples/unstable_mode: dtype is int64, the schema says int32")) << problems_text(r);
  EXPECT_EQ(r.problems.size(), 3u) << problems_text(r);
}

TEST(CheckResults, ReportsInconsistentDimensions) {
  TempDir dir;
  const std::string path = good_file(dir);
  replace_dataset(path, "/samples/F_cr_N", H5::PredType::IEEE_F64LE, {5});
  replace_dataset(path, "/traces/002/u_N", H5::PredType::IEEE_F64LE, {8, 3});
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(has_problem(r, "/samples/F_cr_N: extent 5 of dimension 'n_rows' differs from 4 (set by /samples/index)"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/traces/002/u_N: extent 3 of axis 1, the schema says 4 (shape [trace_capacity, 4])"))
      << problems_text(r);
  EXPECT_EQ(r.problems.size(), 2u) << problems_text(r);
}

// The Spearman counts and intervals are validated like every other dataset.
TEST(CheckResults, ValidatesTheSpearmanIntervals) {
  TempDir dir;
  const std::string path = good_file(dir);
  replace_dataset(path, "/summary/spearman_F_max_ci", H5::PredType::IEEE_F64LE, {3, 3});
  replace_dataset(path, "/summary/spearman_F_max_eigen_ci", H5::PredType::IEEE_F64LE, {4, 2});
  replace_dataset(path, "/summary/spearman_F_max_n", H5::PredType::IEEE_F64LE, {3});
  {
    H5::H5File h(path, H5F_ACC_RDWR);
    h.openDataSet("/summary/spearman_F_max_eigen_n").removeAttr("description");
  }
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(has_problem(r, "/summary/spearman_F_max_ci: extent 3 of axis 1, the schema says 2 (shape [n_parameters, 2])"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/summary/spearman_F_max_eigen_ci: extent 4 of dimension 'n_parameters' differs from 3 "
                             "(set by /samples/parameter_names)"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/summary/spearman_F_max_n: dtype is float64, the schema says int64")) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/summary/spearman_F_max_eigen_n: attribute 'description' is missing")) << problems_text(r);
  EXPECT_EQ(r.problems.size(), 4u) << problems_text(r);
}

TEST(CheckResults, ChecksEnumsOfCompletedRowsOnly) {
  TempDir dir;
  const std::string path = good_file(dir);
  {
    H5::H5File h(path, H5F_ACC_RDWR);
    const H5::DataSet d = h.openDataSet("/samples/ramp_outcome");
    const H5::DataType type = d.getDataType();
    const std::vector<char> bad = h5::pack({"okay"}, type.getSize());
    h5::write_rows(d, 0, 1, type, bad.data());  // completed row
    h5::write_rows(d, 3, 1, type, bad.data());  // pending row: not checked
  }
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems, std::vector<std::string>{
                            "/samples/ramp_outcome[0]: 'okay' is not one of 'held' | 'deflection_limit_reached' | "
                            "'stroke_limit_reached' | 'failed_nonfinite' | ''"});
}

// The study hash covers the overrides: another /study_overrides is reported.
TEST(CheckResults, TheStudyHashCoversTheOverrides) {
  TempDir dir;
  const std::string path = dir.file("set.h5");
  RootInfo root = shard_root(4);
  root.study_overrides = {"model.nodes=9"};
  ResultsFile::create(path, test_layout(4), root, test_nominal(), false).close();
  EXPECT_TRUE(check_results_file(path).ok()) << problems_text(check_results_file(path));
  {
    H5::H5File h(path, H5F_ACC_RDWR);
    const H5::DataSet d = h.openDataSet("/study_overrides");
    const std::vector<char> other = h5::pack({"model.nodes=8"}, d.getDataType().getSize());
    d.write(other.data(), d.getDataType());
  }
  const CheckReport r = check_results_file(path);
  EXPECT_EQ(r.problems.size(), 1u) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/: study_hash '" + study_hash(root.study_text, root.study_overrides) +
                                 "' is not the hash of /study_text and /study_overrides"))
      << problems_text(r);
}

// A file of layout version 1 (tests/data/results_v1, written by buckle 7749719) is valid.
TEST(CheckResults, AcceptsAVersion1File) {
  const CheckReport r = check_results_file(buckle::test::source_dir() + "/tests/data/results_v1/grid.h5");
  EXPECT_TRUE(r.ok()) << problems_text(r);
  EXPECT_EQ(r.facts.at("schema_version"), 1);
}

TEST(CheckResults, ReportsSemanticProblems) {
  TempDir dir;
  const std::string path = good_file(dir);
  {
    H5::H5File h(path, H5F_ACC_RDWR);
    h5::write_string_attribute(h.openGroup("/"), "study_hash", std::string(64, '0'));
    const H5::DataSet index = h.openDataSet("/samples/index");
    const int64_t duplicate = 0;
    h5::write_rows(index, 1, 1, H5::PredType::NATIVE_INT64, &duplicate);
    const H5::DataSet status = h.openDataSet("/samples/status");
    const std::vector<char> pending = h5::pack({"pending"}, status.getDataType().getSize());
    h5::write_rows(status, 0, 1, status.getDataType(), pending.data());
    h5::write_int64_attribute(h.openGroup("/traces/000"), "length", 9);
  }
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(has_problem(r, "/: study_hash '" + std::string(64, '0') + "' is not the hash of /study_text"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/samples/index[1]: sample index 0 appears in more than one completed row"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/samples/status[0]: completed row has status 'pending'")) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/traces/000: length 9 is outside 0 .. capacity = 8")) << problems_text(r);
}

// A kill while a flush writes a slot's three header attributes (length, kind, sample_index) can
// commit any of them without the others: such a slot is unused, for check-results and for
// read_trace, never damage and never a trace without rows.
TEST(CheckResults, ATraceHeaderAKillLeftHalfWrittenIsAnUnusedSlot) {
  TempDir dir;
  struct Torn {
    const char* what;
    int64_t sample_index;
    const char* kind;
    int64_t length;
  };
  for (const Torn& torn : {Torn{"length only", -1, "", 3}, Torn{"sample_index only", 2, "", 0},
                           Torn{"kind only", -1, "controlled", 0}, Torn{"all but length", 2, "passive", 0},
                           Torn{"all but kind", 2, "", 3}, Torn{"all but sample_index", -1, "controlled", 3}}) {
    SCOPED_TRACE(torn.what);
    const std::string path = good_file(dir, std::string("torn_") + torn.what + ".h5");
    {
      H5::H5File h(path, H5F_ACC_RDWR);
      const H5::Group slot = h.openGroup("/traces/000");
      h5::write_int64_attribute(slot, "sample_index", torn.sample_index);
      h5::write_string_attribute(slot, "kind", torn.kind);
      h5::write_int64_attribute(slot, "length", torn.length);
    }
    const CheckReport r = check_results_file(path);
    EXPECT_TRUE(r.ok()) << problems_text(r);
    EXPECT_TRUE(std::regex_search(r.summary, std::regex(", 1 of [0-9]+ trace slots used$"))) << r.summary;  // 001
    const ResultsFile f = ResultsFile::open_existing(path, false);
    const TraceData t = f.read_trace(0);
    EXPECT_EQ(t.sample_index, -1);
    EXPECT_TRUE(t.kind.empty());
    EXPECT_TRUE(t.t_s.empty());
    EXPECT_EQ(f.read_trace(1).sample_index, 1);  // the committed slot stays
  }
}

TEST(CheckResults, RejectsFilesThatAreNotResultsFiles) {
  TempDir dir;
  const std::string text = dir.file("notes.h5");
  std::ofstream(text) << "hello\n";
  EXPECT_EQ(check_results_file(text).problems, std::vector<std::string>{"/: not an HDF5 file"});
  EXPECT_EQ(check_results_file(dir.file("none.h5")).problems, std::vector<std::string>{"/: file does not exist"});
  const std::string plain = dir.file("plain.h5");
  H5::H5File(plain, H5F_ACC_TRUNC).close();
  EXPECT_EQ(check_results_file(plain).problems,
            std::vector<std::string>{"/: attribute 'schema_name' is missing (not a buckle results file?)"});
  const auto cli = check_cli(text);
  EXPECT_EQ(cli.exit_code, 2);
  EXPECT_EQ(cli.output, text + ": /: not an HDF5 file\n" + text + ": 1 problem (schema results.v1)\n");
}

TEST(CheckResults, JsonOutput) {
  TempDir dir;
  const std::string path = good_file(dir);
  H5::H5File(path, H5F_ACC_RDWR).unlink("/summary/n_ok");
  const auto cli = check_cli(path, "--json");
  EXPECT_EQ(cli.exit_code, 2);
  const nlohmann::json j = nlohmann::json::parse(cli.output);
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["problems"], nlohmann::json::array({"/summary/n_ok: dataset is missing"}));
  EXPECT_EQ(j["facts"]["n_rows"], 4);
}

// The schemas compiled in are the ones in the source tree, and they keep their own rules.
TEST(CheckResults, EmbeddedSchemasAreTheSourceTreeSchemas) {
  for (int64_t version = kOldestResultsVersion; version <= kCurrentResultsVersion; ++version) {
  SCOPED_TRACE("version " + std::to_string(version));
  const std::string source =
      read_bytes(buckle::test::source_dir() + "/results_schema/results.v" + std::to_string(version) + ".json");
  EXPECT_EQ(std::string(results_schema_text(version)), source) << "re-run cmake: the embedded schema is stale";
  const ResultsSchema& s = results_schema(version);
  EXPECT_EQ(s.name, "buckle-results");
  EXPECT_EQ(s.version, version);
  for (const SchemaObject& o : s.objects) {
    EXPECT_FALSE(o.description.empty()) << o.path;
    if (!o.is_group && o.dtype == "float64") {
      EXPECT_TRUE(o.has_units) << o.path << ": float64 without units";
    }
    if (!o.is_group && o.dtype.rfind("string", 0) == 0) {
      EXPECT_FALSE(o.has_units) << o.path;
    }
  }
  }
}

// /summary/copula, where present: its structure by the schema, its meaning by the checker
// (the names its columns say, correlation matrices, R = 2 sin(pi rho_S / 6), a row count that
// is not negative; like the rest of /summary it may lag the completed rows).
std::string copula_file(const TempDir& dir) {
  const std::string path = dir.file("copula.h5");
  FileLayout layout = test_layout(4);
  layout.copula.columns = {2, 0};
  const double R = 2 * std::sin(std::numbers::pi * -0.4 / 6);
  layout.copula.rank_correlation = {1, -0.4, -0.4, 1};
  layout.copula.normal_correlation = {1, R, R, 1};
  ResultsFile f = ResultsFile::create(path, layout, shard_root(4), test_nominal(), false);
  f.write_row(0, row_from(0, 0));
  f.write_row(1, row_from(1, 4));
  f.flush();
  SummaryData s = f.read_summary();
  s.copula->realised_rank_correlation = {1, -1, -1, 1};
  s.copula->n = 2;
  f.write_summary(s);
  f.close();
  return path;
}

template <class T>
void overwrite(const std::string& file, const std::string& path, const std::vector<T>& values, const H5::PredType& type) {
  H5::H5File h(file, H5F_ACC_RDWR);
  h.openDataSet(path).write(values.data(), type);
}

TEST(CheckResults, ValidatesTheCopula) {
  TempDir dir;
  const std::string path = copula_file(dir);
  CheckReport r = check_results_file(path);
  EXPECT_TRUE(r.ok()) << problems_text(r);
  EXPECT_EQ(r.facts["dimensions"]["n_copula_parameters"], 2);
  // The normal matrix no longer that of the requested one, a negative realised_n,
  // a column that names another parameter.
  overwrite<double>(path, "/summary/copula/normal_correlation", {1, -0.4, -0.4, 1}, H5::PredType::NATIVE_DOUBLE);
  overwrite<int64_t>(path, "/summary/copula/realised_n", {-3}, H5::PredType::NATIVE_INT64);
  overwrite<int64_t>(path, "/summary/copula/columns", {1, 0}, H5::PredType::NATIVE_INT64);
  r = check_results_file(path);
  EXPECT_TRUE(has_problem(r, "/summary/copula/normal_correlation[0][1]: is -0.400000, not 2 sin(pi rho_S / 6) = "
                             "-0.415823 of rank_correlation"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/summary/copula/realised_n: is -3, a negative row count")) << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/summary/copula/parameter_names[0]: is 'simulation.ramp_rate_N_per_s', but column 1 of "
                             "/samples is 'controller.q.q1'"))
      << problems_text(r);
  EXPECT_EQ(r.problems.size(), 4u) << problems_text(r);  // [0][1] and [1][0]
}

TEST(CheckResults, ValidatesTheCopulasMatrices) {
  TempDir dir;
  const std::string path = copula_file(dir);
  // A requested matrix that is not symmetric; a realised one with the wrong shape.
  overwrite<double>(path, "/summary/copula/rank_correlation", {1, -0.4, 0.4, 1}, H5::PredType::NATIVE_DOUBLE);
  replace_dataset(path, "/summary/copula/realised_rank_correlation", H5::PredType::IEEE_F64LE, {2, 3});
  const CheckReport r = check_results_file(path);
  EXPECT_TRUE(has_problem(r, "/summary/copula/rank_correlation[0][1]: is -0.400000: a rank correlation matrix is "
                             "symmetric, with unit diagonal and entries in [-1, 1]"))
      << problems_text(r);
  EXPECT_TRUE(has_problem(r, "/summary/copula/realised_rank_correlation: extent 3 of dimension 'n_copula_parameters' "
                             "differs from 2 (set by /summary/copula/parameter_names)"))
      << problems_text(r);
}

}  // namespace
}  // namespace buckle::io::test
