// The per-sample outputs are declared once (engine/io/sample_outputs.h) and every io consumer
// walks that list: the schema results.v1.json holds exactly the list's outputs (and their
// /summary objects), a written file has each output with its value, units and description,
// read_row gives them back, check-results misses none, /summary describes each summarised one
// (in memory, from the file's rows and in the file), and the CLI's JSON has each. Every test
// walks the list, so an output added to it fails here wherever a consumer does not follow.
// The MPI wire format and merge: tests/parallel/mpi_wire_test.cc, merge_test.cc.

#include "engine/io/sample_outputs.h"

#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "engine/io/check_results.h"
#include "engine/io/hdf5_access.h"
#include "engine/io/results_schema.h"
#include "engine/io/summary.h"
#include "tests/io/results_fixtures.h"
#include "tests/support/sample_outputs_values.h"

namespace buckle::io::test {
namespace {

using buckle::test::bits_text;
using buckle::test::distinct_outputs;
using buckle::test::output_values;
using ordered = nlohmann::ordered_json;

constexpr int64_t kRows = 4;

// Fields of SampleRow that are not outputs but the row's bookkeeping (written per row too).
const std::set<std::string> kBookkeeping = {"/samples/seed", "/samples/parameters", "/samples/status",
                                            "/samples/message"};

// The schema object an output needs, as results.v1.json spells it.
ordered sample_object(const OutputDeclaration& d) {
  ordered o = {{"path", "/samples/" + std::string(d.info.name)}, {"kind", "dataset"}};
  if (d.info.added_later) o["optional"] = true;
  switch (d.kind) {
    case OutputKind::number:
      o.update({{"dtype", "float64"}, {"shape", {"n_rows"}}, {"fill", "NaN"}, {"units", d.info.unit}});
      if (d.info.finite_if_ok == FiniteIfOk::ramp) o["finite_if_ok"] = {"ramp", "both"};
      if (d.info.finite_if_ok == FiniteIfOk::always) o["finite_if_ok"] = {"ramp", "eigen", "both"};
      break;
    case OutputKind::integer:
      o.update({{"dtype", "int32"}, {"shape", {"n_rows"}}, {"fill", 0}});
      break;
    case OutputKind::choice:
      o.update({{"dtype", "string" + std::to_string(kEnumLength)}, {"shape", {"n_rows"}}, {"fill", ""}});
      o["enum"] = ordered::array();
      for (std::string_view c : d.choices) o["enum"].push_back(c);
      break;
  }
  o.update({{"written", "row"}, {"description", d.info.description}});
  return o;
}

// The /summary objects of a summarised output: its group of statistics, its Spearman
// correlations, the rows each is over and their intervals (whose descriptions are free, but
// name the output).
std::vector<ordered> summary_objects(const OutputDeclaration& d) {
  const std::string name(d.info.name), g = "/summary/" + name;
  auto scalar = [&](const char* child, const char* description) {
    return ordered{{"path", g + "/" + child}, {"kind", "dataset"}, {"dtype", "float64"}, {"shape", ordered::array()},
                   {"fill", "NaN"}, {"units", d.info.unit}, {"written", "summary"}, {"description", description}};
  };
  return {
      {{"path", g},
       {"kind", "group"},
       {"description", "Statistics of /samples/" + name + " over ok rows with a finite value."}},
      {{"path", g + "/count"}, {"kind", "dataset"}, {"dtype", "int64"}, {"shape", ordered::array()}, {"fill", 0},
       {"written", "summary"}, {"description", "number of values the statistics are over"}},
      scalar("mean", "mean (NaN if count = 0)"),
      scalar("std", "sample standard deviation, divisor count - 1 (NaN if count < 2)"),
      scalar("min", "minimum"),
      scalar("max", "maximum"),
      {{"path", g + "/quantile_levels"}, {"kind", "dataset"}, {"dtype", "float64"}, {"shape", {"n_quantiles"}},
       {"units", "1"}, {"written", "create"}, {"description", "probabilities of quantiles, in [0, 1]"}},
      {{"path", g + "/quantiles"}, {"kind", "dataset"}, {"dtype", "float64"}, {"shape", {"n_quantiles"}},
       {"fill", "NaN"}, {"units", d.info.unit}, {"written", "summary"},
       {"description", "quantiles at quantile_levels by linear interpolation between order statistics "
                       "(numpy.quantile method 'linear', Hyndman-Fan type 7)"}},
      {{"path", "/summary/" + std::string(d.info.spearman)}, {"kind", "dataset"}, {"dtype", "float64"},
       {"shape", {"n_parameters"}}, {"fill", "NaN"}, {"units", "1"}, {"written", "summary"},
       {"description", "Spearman rank correlation (average ranks for ties) of each parameter with " + name +
                           " over ok rows where both are finite; NaN if fewer than 2 such rows or a constant column"}},
      {{"path", "/summary/" + std::string(d.info.spearman) + "_n"}, {"kind", "dataset"}, {"dtype", "int64"},
       {"shape", {"n_parameters"}}, {"fill", 0}, {"written", "summary"},
       {"description", "the rows the coefficients of " + name + " are over"}},
      {{"path", "/summary/" + std::string(d.info.spearman) + "_ci"}, {"kind", "dataset"}, {"dtype", "float64"},
       {"shape", {"n_parameters", 2}}, {"fill", "NaN"}, {"units", "1"}, {"written", "summary"},
       {"description", "95 % confidence interval of the coefficients of " + name}},
  };
}

// The last objects of summary_objects() whose descriptions are free (they need only name the
// output): the Spearman coefficients, their counts and their intervals.
constexpr std::size_t kFreeDescriptions = 3;

// The schema's objects by path, as written in the current results.v<N>.json.
std::map<std::string, nlohmann::json> schema_objects() {
  std::map<std::string, nlohmann::json> by_path;
  const nlohmann::json schema = nlohmann::json::parse(results_schema_text(kCurrentResultsVersion));
  for (const nlohmann::json& o : schema.at("objects"))
    by_path[o.at("path").get<std::string>()] = o;
  return by_path;
}

// Expects the schema to hold `expected` exactly; with `output` given (a Spearman dataset) the
// description need only name that output.
void expect_in_schema(const std::map<std::string, nlohmann::json>& schema, const ordered& expected,
                      const std::string& output = "") {
  const std::string path = expected.at("path");
  const auto it = schema.find(path);
  if (it == schema.end()) {
    ADD_FAILURE() << "results_schema/results.v1.json lacks " << path << "; add\n    " << expected.dump() << ",";
    return;
  }
  nlohmann::json want = nlohmann::json::parse(expected.dump()), have = it->second;
  if (!output.empty()) {  // a Spearman dataset: its description names the output
    EXPECT_NE(have.value("description", "").find(output), std::string::npos) << path;
    want.erase("description");
    have.erase("description");
  }
  EXPECT_EQ(have, want) << path << " differs from the list; the list says\n    " << expected.dump();
}

TEST(SampleOutputs, ListAndSchemaAgree) {
  const auto schema = schema_objects();
  std::set<std::string> declared;  // every /samples and /summary path the list accounts for
  ASSERT_FALSE(sample_output_list().empty());
  ASSERT_FALSE(summarised_outputs().empty());
  for (const OutputDeclaration& d : sample_output_list()) {
    const ordered o = sample_object(d);
    expect_in_schema(schema, o);
    declared.insert(o.at("path").get<std::string>());
    if (d.info.summary != Summary::statistics) continue;
    const std::vector<ordered> objects = summary_objects(d);
    for (std::size_t k = 0; k < objects.size(); ++k) {
      expect_in_schema(schema, objects[k], k + kFreeDescriptions >= objects.size() ? std::string(d.info.name) : "");
      declared.insert(objects[k].at("path").get<std::string>());
    }
  }
  // ... and the schema has no per-sample output or summarised quantity the list does not declare.
  for (const auto& [path, o] : schema) {
    const bool row_output =
        path.rfind("/samples/", 0) == 0 && o.value("written", "") == "row" && !kBookkeeping.count(path);
    // An optional group of /summary and what it holds are a design's own part (/summary/sobol,
    // /summary/morris, /summary/nested, /summary/copula), not a summarised output's; /summary/nested
    // is checked below.
    const bool design_group = std::any_of(schema.begin(), schema.end(), [&](const auto& g) {
      return g.second.value("optional", false) && (path == g.first || path.rfind(g.first + "/", 0) == 0);
    });
    const bool summary_object = path.rfind("/summary/", 0) == 0 && path != "/summary/n_completed" &&
                                path != "/summary/n_ok" && path != "/summary/n_error" && !design_group;
    if (row_output || summary_object) {
      EXPECT_TRUE(declared.count(path)) << path << " is in results.v1.json but not in visit_sample_outputs";
    }
  }
  // /summary/nested has the statistics of every summarised output, and only theirs.
  std::set<std::string> nested_groups, expected_groups;
  for (const auto& [path, o] : schema)
    if (path.rfind("/summary/nested/", 0) == 0 && o.value("kind", "") == "group") nested_groups.insert(path);
  for (const std::string& name : summarised_outputs()) {
    expected_groups.insert("/summary/nested/" + name);
    for (const char* d : {"count", "mean", "std", "min", "max", "quantiles"})
      EXPECT_TRUE(schema.count("/summary/nested/" + name + "/" + d)) << "/summary/nested/" << name << "/" << d;
  }
  EXPECT_EQ(nested_groups, expected_groups);
}

// The fill of each dataset is what an unset output holds, so pending rows read as defaults.
TEST(SampleOutputs, DefaultsAreTheFillValues) {
  const SampleOutputs defaults;
  for (const auto& [name, value] : output_values(defaults)) {
    const SchemaObject& o = current_results_schema().find("/samples/" + name);
    if (o.fill.is_string() && o.fill.get<std::string>() == "NaN")
      EXPECT_EQ(value, bits_text(kNotEvaluated)) << name;  // the writer's fill NaN
    else if (o.fill.is_string())
      EXPECT_EQ(value, "'" + o.fill.get<std::string>() + "'") << name;
    else
      EXPECT_EQ(value, std::to_string(o.fill.get<int64_t>())) << name;
  }
}

// kRows rows, row p's outputs distinct_outputs(p), parameter column j = p (j + 1).
std::vector<SampleRow> distinct_rows() {
  std::vector<SampleRow> rows;
  for (int64_t p = 0; p < kRows; ++p) {
    SampleRow r = distinct_outputs<SampleRow>(static_cast<int>(p));
    r.index = p;
    r.status = "ok";
    const double x = static_cast<double>(p);
    r.parameters = {x, 2 * x, 3 * x};
    rows.push_back(r);
  }
  return rows;
}

std::string written_file(const TempDir& dir, const std::vector<SampleRow>& rows) {
  const std::string path = dir.file("outputs.h5");
  ResultsFile f = ResultsFile::create(path, test_layout(kRows), shard_root(kRows), test_nominal(), false);
  for (int64_t p = 0; p < kRows; ++p) f.write_row(p, rows[static_cast<std::size_t>(p)]);
  f.close();
  return path;
}

// Row p of /samples/<name> spelled as output_values() spells it.
std::string stored_value(const H5::DataSet& ds, const OutputDeclaration& d, int64_t p) {
  SampleOutputs one;
  struct Read {
    const H5::DataSet& ds;
    const OutputDeclaration& d;
    hsize_t p;
    void number(const OutputInfo& i, double& v) {
      if (i.name == d.info.name) h5::read_rows(ds, p, 1, H5::PredType::NATIVE_DOUBLE, &v);
    }
    void integer(const OutputInfo& i, int& v) {
      int32_t x = 0;
      if (i.name != d.info.name) return;
      h5::read_rows(ds, p, 1, H5::PredType::NATIVE_INT32, &x);
      v = x;
    }
    void choice(const OutputInfo& i, std::string& v, ChoiceValues) {
      if (i.name != d.info.name) return;
      const H5::DataType type = ds.getDataType();
      std::vector<char> buffer(type.getSize());
      h5::read_rows(ds, p, 1, type, buffer.data());
      v = h5::unpack(buffer, type.getSize()).at(0);
    }
  };
  visit_sample_outputs(one, Read{ds, d, static_cast<hsize_t>(p)});
  for (const auto& [name, value] : output_values(one))
    if (name == d.info.name) return value;
  return "?";
}

std::string value_of(const SampleRow& r, std::string_view name) {
  for (const auto& [n, value] : output_values(r))
    if (n == name) return value;
  return "?";
}

TEST(SampleOutputs, EveryOutputIsWrittenWithItsUnitsAndReadBack) {
  TempDir dir;
  const std::vector<SampleRow> rows = distinct_rows();
  const std::string path = written_file(dir, rows);
  {
    h5::install_error_capture();
    const H5::H5File file(path, H5F_ACC_RDONLY);
    for (const OutputDeclaration& d : sample_output_list()) {
      const std::string where = "/samples/" + std::string(d.info.name);
      ASSERT_TRUE(h5::exists(file, where)) << where;
      const H5::DataSet ds = file.openDataSet(where);
      if (d.kind == OutputKind::number)
        EXPECT_EQ(h5::read_string_attribute(ds, "units"), d.info.unit) << where;
      else
        EXPECT_FALSE(h5::attribute_exists(ds, "units")) << where;
      EXPECT_EQ(h5::read_string_attribute(ds, "description"), d.info.description) << where;
      for (int64_t p = 0; p < kRows; ++p)
        EXPECT_EQ(stored_value(ds, d, p), value_of(rows[static_cast<std::size_t>(p)], d.info.name))
            << where << "[" << p << "]";
    }
  }
  const ResultsFile f = ResultsFile::open_existing(path, false);
  for (int64_t p = 0; p < kRows; ++p)
    EXPECT_EQ(output_values(f.read_row(p)), output_values(rows[static_cast<std::size_t>(p)])) << p;
}

TEST(SampleOutputs, AChoiceOutsideItsValuesIsRefused) {
  TempDir dir;
  ResultsFile f = ResultsFile::create(dir.file("bad.h5"), test_layout(kRows), test_root(), test_nominal(), false);
  for (const OutputDeclaration& d : sample_output_list()) {
    if (d.kind != OutputKind::choice) continue;
    SampleRow r = distinct_rows().front();
    struct Spoil {
      std::string_view name;
      void number(const OutputInfo&, double&) {}
      void integer(const OutputInfo&, int&) {}
      void choice(const OutputInfo& i, std::string& v, ChoiceValues) {
        if (i.name == name) v = "no_such_value";
      }
    };
    visit_sample_outputs(r, Spoil{d.info.name});
    try {
      f.write_row(0, r);
      ADD_FAILURE() << d.info.name << " = 'no_such_value' was written";
    } catch (const ResultsFileError& e) {
      EXPECT_NE(std::string(e.what()).find("/samples/" + std::string(d.info.name) + " = 'no_such_value'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SampleOutputs, CheckResultsMissesNoOutput) {
  TempDir dir;
  const std::string path = written_file(dir, distinct_rows());
  ASSERT_TRUE(check_results_file(path).ok()) << ::testing::PrintToString(check_results_file(path).problems);
  auto problems_without = [&](const std::string& object) {
    const std::string copy = dir.file("copy.h5");
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing);
    H5::H5File(copy, H5F_ACC_RDWR).unlink(object);
    return check_results_file(copy).problems;
  };
  for (const OutputDeclaration& d : sample_output_list()) {
    const std::string where = "/samples/" + std::string(d.info.name);
    // An output added later may be absent (a file written before it existed).
    EXPECT_EQ(problems_without(where),
              d.info.added_later ? std::vector<std::string>{} : std::vector<std::string>{where + ": dataset is missing"});
    if (d.info.summary != Summary::statistics) continue;
    const std::string rho = "/summary/" + std::string(d.info.spearman);
    for (const std::string& s : {"/summary/" + std::string(d.info.name), rho, rho + "_ci", rho + "_n"}) {
      const std::vector<std::string> p = problems_without(s);
      ASSERT_FALSE(p.empty()) << s;
      EXPECT_EQ(p.front().rfind(s + ":", 0), 0u) << p.front();
    }
  }
}

TEST(SampleOutputs, EverySummarisedOutputIsInTheSummary) {
  TempDir dir;
  const std::vector<SampleRow> rows = distinct_rows();
  const std::string path = written_file(dir, rows);
  const std::vector<double> levels = test_layout().quantile_levels;
  const SummaryData in_memory = summarize(rows, 3, levels);
  {
    ResultsFile f = ResultsFile::open_existing(path, true);
    const SummaryData from_file = summarize(CommittedRows(f), levels);  // read_block's columns
    ASSERT_EQ(from_file.quantities.size(), in_memory.quantities.size());
    for (std::size_t q = 0; q < in_memory.quantities.size(); ++q) {
      EXPECT_EQ(from_file.quantities[q].stats.mean, in_memory.quantities[q].stats.mean);
      EXPECT_EQ(from_file.quantities[q].spearman, in_memory.quantities[q].spearman);
    }
    f.write_summary(in_memory);
  }
  std::size_t summarised = 0;
  const H5::H5File file(path, H5F_ACC_RDONLY);
  for (const OutputDeclaration& d : sample_output_list()) {
    if (d.info.summary != Summary::statistics) continue;
    ++summarised;
    const std::string name(d.info.name);
    // Row p holds the output's value of row 0 plus p (distinct_outputs), rising with every parameter.
    const QuantityStats& st = in_memory.at(name).stats;
    EXPECT_EQ(bits_text(st.min), value_of(rows.front(), name)) << name;
    EXPECT_EQ(st.count, kRows) << name;
    EXPECT_EQ(st.max - st.min, kRows - 1.0) << name;
    EXPECT_EQ(st.mean, st.min + 1.5) << name;
    EXPECT_EQ(in_memory.at(name).spearman, std::vector<double>(3, 1.0)) << name;
    int64_t count = 0;
    double mean = 0;
    file.openDataSet("/summary/" + name + "/count").read(&count, H5::PredType::NATIVE_INT64);
    file.openDataSet("/summary/" + name + "/mean").read(&mean, H5::PredType::NATIVE_DOUBLE);
    EXPECT_EQ(count, kRows) << name;
    EXPECT_EQ(mean, st.mean) << name;
    std::vector<double> rho(3);
    file.openDataSet("/summary/" + std::string(d.info.spearman)).read(rho.data(), H5::PredType::NATIVE_DOUBLE);
    EXPECT_EQ(rho, std::vector<double>(3, 1.0)) << d.info.spearman;
    // n = 4 rows each; rho = 1: the interval [1, 1].
    EXPECT_EQ(in_memory.at(name).spearman_n, std::vector<int64_t>(3, kRows)) << name;
    std::vector<int64_t> n(3);
    file.openDataSet("/summary/" + std::string(d.info.spearman) + "_n").read(n.data(), H5::PredType::NATIVE_INT64);
    EXPECT_EQ(n, std::vector<int64_t>(3, kRows)) << d.info.spearman;
    std::vector<double> ci(6);
    file.openDataSet("/summary/" + std::string(d.info.spearman) + "_ci").read(ci.data(), H5::PredType::NATIVE_DOUBLE);
    EXPECT_EQ(ci, std::vector<double>(6, 1.0)) << d.info.spearman;
    std::vector<double> stored_levels(levels.size());
    file.openDataSet("/summary/" + name + "/quantile_levels").read(stored_levels.data(), H5::PredType::NATIVE_DOUBLE);
    EXPECT_EQ(stored_levels, levels) << name;
  }
  EXPECT_EQ(summarised, in_memory.quantities.size());
  const ResultsFile f = ResultsFile::open_existing(path, false);
  const SummaryData back = f.read_summary();
  for (const std::string& name : summarised_outputs()) {
    EXPECT_EQ(back.at(name).stats.mean, in_memory.at(name).stats.mean) << name;
    EXPECT_EQ(back.at(name).spearman, in_memory.at(name).spearman) << name;
    EXPECT_EQ(back.at(name).spearman_n, in_memory.at(name).spearman_n) << name;
    EXPECT_EQ(back.at(name).spearman_ci.size(), in_memory.at(name).spearman_ci.size()) << name;
  }
}

TEST(SampleOutputs, TheJsonHasEveryOutput) {
  const SampleRow r = distinct_outputs<SampleRow>(3);
  const nlohmann::json j = sample_outputs_json(r);
  EXPECT_EQ(j.size(), sample_output_list().size());
  struct Expect {
    const nlohmann::json& j;
    void number(const OutputInfo& i, double v) { EXPECT_EQ(j.at(std::string(i.name)).get<double>(), v) << i.name; }
    void integer(const OutputInfo& i, int v) { EXPECT_EQ(j.at(std::string(i.name)).get<int>(), v) << i.name; }
    void choice(const OutputInfo& i, const std::string& v, ChoiceValues) {
      EXPECT_EQ(j.at(std::string(i.name)).get<std::string>(), v) << i.name;
    }
  };
  visit_sample_outputs(r, Expect{j});
  EXPECT_TRUE(sample_outputs_json(SampleOutputs{}).at("F_max_N").is_null());  // not evaluated
}

}  // namespace
}  // namespace buckle::io::test
