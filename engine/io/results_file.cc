#include "engine/io/results_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <string_view>

#include "engine/io/chunked_storage.h"
#include "engine/io/hdf5_access.h"
#include "engine/io/layout_versions.h"
#include "engine/io/results_schema.h"
#include "engine/io/study_hash.h"

namespace buckle::io {

using Reason = ResultsFileError::Reason;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// HDF5's data sieve buffer, one per open dataset that is written row by row (default 64 KB: for
// the ~20 per-row datasets ~1.3 MB once they hold 8,000 rows, so a run's memory grew with its
// sample count up to there). 8 KB still gathers 1,000 consecutive rows of a double column.
constexpr size_t kSieveBufferBytes = 8 * 1024;

[[noreturn]] void fail(Reason reason, const std::string& path, const std::string& message) {
  throw ResultsFileError(reason, path, message);
}

std::string hdf5_detail(const H5::Exception& e) {
  const std::string text = h5::last_error_text();
  return text.empty() ? e.getDetailMsg() : text;
}

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

// ---- schema-driven sizes and enums ----

using Dims = std::map<std::string, int64_t>;

Dims dims_of(const FileLayout& layout, const NominalInfo& nominal) {
  return {
      {"n_rows", layout.n_samples_in_file},
      {"n_parameters", static_cast<int64_t>(layout.parameter_names.size())},
      {"n_modes", static_cast<int64_t>(nominal.natural_frequencies_Hz.size())},
      {"n_buckling_loads", static_cast<int64_t>(nominal.buckling_loads_N.size())},
      {"n_design_loads", static_cast<int64_t>(nominal.gain_schedule.design_loads_N.size())},
      {"n_trace_slots", layout.n_trace_slots},
      {"trace_capacity", layout.trace_capacity},
      {"n_quantiles", static_cast<int64_t>(layout.quantile_levels.size())},
      {"n_optimization_capacity", layout.optimization_capacity},
      {"n_optimization_variables", static_cast<int64_t>(layout.optimization_variable_names.size())},
      {"n_outer_points", layout.nested_outer_points},
      {"n_outer_parameters", layout.nested_outer_parameters},
      {"n_copula_parameters", static_cast<int64_t>(layout.copula.columns.size())},
  };
}

const std::vector<std::string>& dataset_enum(const std::string& path) {
  return current_results_schema().find(path).enum_values;
}

const std::vector<std::string>& attribute_enum(const std::string& object, const std::string& name) {
  for (const auto& a : current_results_schema().find(object).attributes)
    if (a.name == name) return a.enum_values;
  throw std::logic_error("results schema: no attribute " + name + " on " + object);
}

// values: the schema's (std::vector<std::string>) or a sample output's (ChoiceValues).
template <class Values>
bool in_enum(const Values& values, const std::string& v) {
  return std::find(values.begin(), values.end(), v) != values.end();
}

template <class Values>
std::string enum_list(const Values& values) {
  std::string s;
  for (const auto& v : values) {  // appends one by one: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
    if (!s.empty()) s += " | ";
    s += '\'';
    s += v;
    s += '\'';
  }
  return s;
}

std::string sample_path(const OutputInfo& o) { return "/samples/" + std::string(o.name); }

// /summary/<spearman> of the summarised output `name`.
std::string spearman_path(const std::string& name) {
  for (const OutputDeclaration& d : sample_output_list())
    if (d.info.name == name) return "/summary/" + std::string(d.info.spearman);
  throw std::logic_error("no sample output " + name);
}
// Beside it: the rows each coefficient is over and its 95 % interval (absent in version 1
// files, whose summary keeps that layout when resumed).
std::string spearman_n_path(const std::string& name) { return spearman_path(name) + "_n"; }
std::string spearman_ci_path(const std::string& name) { return spearman_path(name) + "_ci"; }

// Visitors of the per-sample outputs (sample_outputs.h) for write_row / read_row; M is
// ResultsFile::Impl.
template <class M>
struct ChoiceCheck {
  M& m;
  void number(const OutputInfo&, double) {}
  void integer(const OutputInfo&, int) {}
  void choice(const OutputInfo& o, const std::string& v, ChoiceValues values) {
    if (!in_enum(values, v)) m.refuse(sample_path(o) + " = '" + v + "' is not one of " + enum_list(values));
  }
};

template <class M>
struct OutputWriter {
  M& m;
  int64_t row;
  // An output the file's layout version does not have (added after it) is not written.
  void number(const OutputInfo& o, double v) {
    if (m.has_dataset(sample_path(o))) m.write_double_row(sample_path(o), row, v);
  }
  void integer(const OutputInfo& o, int v) {
    if (!m.has_dataset(sample_path(o))) return;
    const int32_t x = v;
    h5::write_rows(m.dataset(sample_path(o)), row, 1, H5::PredType::NATIVE_INT32, &x);
  }
  void choice(const OutputInfo& o, const std::string& v, ChoiceValues) {
    if (m.has_dataset(sample_path(o))) m.write_string_row(sample_path(o), row, v);
  }
};

// The per-sample outputs of a block of rows, read one dataset at a time (ColumnsReader, in
// list order) and handed to the rows (ColumnsScatter, the same order).
struct OutputColumns {
  std::vector<std::vector<double>> numbers;
  std::vector<std::vector<int32_t>> integers;
  std::vector<std::vector<std::string>> choices;
};

template <class M>
struct ColumnsReader {
  M& m;
  int64_t first, count;
  OutputColumns& c;
  void number(const OutputInfo& o, const double&) {
    c.numbers.emplace_back(static_cast<std::size_t>(count), std::nan(""));
    if (!m.has_dataset(sample_path(o))) return;  // not in the file's layout version: not evaluated
    h5::read_rows(m.dataset(sample_path(o)), first, count, H5::PredType::NATIVE_DOUBLE, c.numbers.back().data());
  }
  void integer(const OutputInfo& o, const int&) {
    c.integers.emplace_back(static_cast<std::size_t>(count), 0);
    if (!m.has_dataset(sample_path(o))) return;
    h5::read_rows(m.dataset(sample_path(o)), first, count, H5::PredType::NATIVE_INT32, c.integers.back().data());
  }
  void choice(const OutputInfo& o, const std::string&, ChoiceValues) {
    if (!m.has_dataset(sample_path(o))) {
      c.choices.emplace_back(static_cast<std::size_t>(count), std::string());
      return;
    }
    c.choices.push_back(m.read_string_rows(sample_path(o), first, count));
  }
};

struct ColumnsScatter {
  const OutputColumns& c;
  std::size_t row;
  std::size_t n = 0, i = 0, s = 0;
  void number(const OutputInfo&, double& v) { v = c.numbers[n++][row]; }
  void integer(const OutputInfo&, int& v) { v = c.integers[i++][row]; }
  void choice(const OutputInfo&, std::string& v, ChoiceValues) { v = c.choices[s++][row]; }
};

// ---- validation of create() inputs (before anything touches the disk) ----

void validate_create_inputs(const std::string& path, const FileLayout& layout, const RootInfo& root,
                            const NominalInfo& nominal) {
  const std::string where = "cannot create results file '" + path + "': ";
  auto refuse = [&](const std::string& why) { fail(Reason::invalid_record, path, where + why); };
  if (layout.n_samples_in_file < 0) refuse("layout.n_samples_in_file is negative");
  if (root.n_samples < layout.n_samples_in_file)
    refuse("root.n_samples = " + std::to_string(root.n_samples) + " is less than the file's " +
           std::to_string(layout.n_samples_in_file) + " rows");
  if (root.shard_count < 1 || root.shard_index < 1 || root.shard_index > root.shard_count)
    refuse("shard " + std::to_string(root.shard_index) + "/" + std::to_string(root.shard_count) +
           " is not K/N with 1 <= K <= N");
  for (const char* name : {"study_kind", "evaluate"}) {
    const std::string& v = std::string(name) == "study_kind" ? root.study_kind : root.evaluate;
    if (!in_enum(attribute_enum("/", name), v))
      refuse(std::string(name) + " = '" + v + "' is not one of " + enum_list(attribute_enum("/", name)));
  }
  if (!root.study_hash.empty() && root.study_hash != study_hash(root.study_text, root.study_overrides))
    refuse("root.study_hash is not the hash of root.study_text and its overrides (leave it empty: create() computes it)");
  for (const std::string& o : root.study_overrides)
    if (o.find_first_of("\n\r") != std::string::npos) refuse("study override '" + o + "' holds a line break");

  const std::size_t p = layout.parameter_names.size();
  if (layout.parameter_units.size() != p)
    refuse("layout.parameter_units has " + std::to_string(layout.parameter_units.size()) + " entries for " +
           std::to_string(p) + " parameter_names");
  std::set<std::string> seen;
  for (std::size_t j = 0; j < p; ++j) {
    const std::string& name = layout.parameter_names[j];
    if (name.empty() || name.size() > kNameLength)
      refuse("parameter name '" + name + "' must have 1 to " + std::to_string(kNameLength) + " bytes");
    if (!seen.insert(name).second) refuse("parameter name '" + name + "' appears twice");
    if (layout.parameter_units[j].size() > kUnitLength)
      refuse("units '" + layout.parameter_units[j] + "' of " + name + " are longer than " +
             std::to_string(kUnitLength) + " bytes");
  }
  if (!layout.parameter_applies_to.empty() && layout.parameter_applies_to.size() != p)
    refuse("layout.parameter_applies_to has " + std::to_string(layout.parameter_applies_to.size()) +
           " entries for " + std::to_string(p) + " parameter_names");
  for (const std::string& a : layout.parameter_applies_to)
    if (!in_enum(dataset_enum("/samples/parameter_applies_to"), a))
      refuse("parameter_applies_to '" + a + "' is not one of " + enum_list(dataset_enum("/samples/parameter_applies_to")));
  if (layout.n_trace_slots < 0 || layout.trace_capacity < 0)
    refuse("layout.n_trace_slots and trace_capacity must be >= 0");
  for (double q : layout.quantile_levels)
    if (!(q >= 0 && q <= 1)) refuse("quantile level " + std::to_string(q) + " is not in [0, 1]");
  if (layout.optimization_capacity < 0) refuse("layout.optimization_capacity is negative");
  if (layout.optimization_capacity == 0 && !layout.optimization_variable_names.empty())
    refuse("optimization_variable_names given but optimization_capacity is 0");
  if (layout.optimization_capacity > 0 && layout.optimization_variable_names.empty())
    refuse("optimization_capacity > 0 needs optimization_variable_names");
  for (const auto& name : layout.optimization_variable_names)
    if (name.empty() || name.size() > kNameLength)
      refuse("optimization variable name '" + name + "' must have 1 to " + std::to_string(kNameLength) +
             " bytes");
  if (layout.sample_index.given()) {
    const SampleIndexRule& r = layout.sample_index;
    if (r.step < 1) refuse("layout.sample_index.step = " + std::to_string(r.step) + " must be >= 1");
    if (layout.n_samples_in_file > 0 && r.at(layout.n_samples_in_file - 1) >= root.n_samples)
      refuse("sample index " + std::to_string(r.at(layout.n_samples_in_file - 1)) +
             " of the last row is outside 0 .. n_samples-1 = " + std::to_string(root.n_samples - 1));
  }
  if (layout.copula.present()) {  // /summary/copula
    const CopulaLayout& c = layout.copula;
    const std::size_t k = c.columns.size();
    std::set<std::size_t> columns(c.columns.begin(), c.columns.end());
    if (k < 2 || columns.size() != k || *columns.rbegin() >= p)
      refuse("layout.copula.columns must be at least 2 distinct positions in 0 .. " + std::to_string(p) +
             " - 1 (parameter_names)");
    if (c.rank_correlation.size() != k * k || c.normal_correlation.size() != k * k)
      refuse("layout.copula: rank_correlation and normal_correlation need " + std::to_string(k * k) + " entries (" +
             std::to_string(k) + " x " + std::to_string(k) + ")");
  }
  if (nominal.damping_ratios.size() != nominal.natural_frequencies_Hz.size())
    refuse("nominal.damping_ratios has " + std::to_string(nominal.damping_ratios.size()) + " entries for " +
           std::to_string(nominal.natural_frequencies_Hz.size()) + " natural frequencies");
  const GainScheduleInfo& g = nominal.gain_schedule;
  const std::size_t n_d = g.design_loads_N.size();
  if (g.basis_load_N.size() != n_d || g.K.size() != n_d || g.care_relative_residual.size() != n_d)
    refuse("nominal.gain_schedule: basis_load_N, K and care_relative_residual need one entry per design load (" +
           std::to_string(n_d) + ")");
}

// ---- creation ----

// Creates one dataset of the schema: chunked with checksums where it can be (chunked_storage.h),
// allocated early, filled.
H5::DataSet create_dataset(H5::H5File& file, const SchemaObject& o, const std::string& path, const Dims& dims,
                           std::size_t exact_string_length) {
  const Dtype d = parse_dtype(o.dtype);
  std::vector<hsize_t> extent;
  for (const auto& e : o.shape) extent.push_back(static_cast<hsize_t>(is_literal_extent(e) ? std::stoll(e) : dims.at(e)));
  const H5::DataSpace space =
      extent.empty() ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(static_cast<int>(extent.size()), extent.data());
  const H5::DataType type = h5::file_type(d, exact_string_length);

  H5::DSetCreatPropList plist;
  h5::set_checksummed_layout(plist, extent, type.getSize());
  plist.setAllocTime(H5D_ALLOC_TIME_EARLY);
  plist.setFillTime(H5D_FILL_TIME_ALLOC);
  switch (d.kind) {
    case DtypeKind::float64: {
      const double fill = o.fill.is_number() ? o.fill.get<double>() : std::nan("");
      plist.setFillValue(H5::PredType::NATIVE_DOUBLE, &fill);
      break;
    }
    case DtypeKind::uint64:
    case DtypeKind::uint8: {
      const uint64_t fill = o.fill.is_number() ? o.fill.get<uint64_t>() : 0;
      plist.setFillValue(H5::PredType::NATIVE_UINT64, &fill);
      break;
    }
    case DtypeKind::int64:
    case DtypeKind::int32: {
      const int64_t fill = o.fill.is_number() ? o.fill.get<int64_t>() : 0;
      plist.setFillValue(H5::PredType::NATIVE_INT64, &fill);
      break;
    }
    case DtypeKind::string: {
      const std::vector<char> fill = h5::pack({o.fill.is_string() ? o.fill.get<std::string>() : ""}, type.getSize());
      plist.setFillValue(type, fill.data());
      break;
    }
  }
  H5::DataSet ds = file.createDataSet(path, type, space, plist);
  if (o.has_units) h5::create_attribute(ds, "units", Dtype{DtypeKind::string, 0}, o.units);
  h5::create_attribute(ds, "description", Dtype{DtypeKind::string, 0}, o.description);
  return ds;
}

json root_attribute_values(const RootInfo& r) {
  return {
      {"schema_name", kSchemaName},   {"schema_version", kCurrentResultsVersion}, {"buckle_version", r.buckle_version},
      {"git_commit", r.git_commit},   {"created_utc", r.created_utc},     {"study_name", r.study_name},
      {"study_kind", r.study_kind},   {"study_file", r.study_file},       {"study_hash", r.study_hash},
      {"seed", r.seed},               {"evaluate", r.evaluate},           {"shard_index", r.shard_index},
      {"shard_count", r.shard_count}, {"n_samples", r.n_samples},
  };
}

bool under(const std::string& path, const std::string& group) {
  return path == group || path.compare(0, group.size() + 1, group + "/") == 0;
}

void write_doubles(const H5::DataSet& ds, const std::vector<double>& v) {
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
}

void write_strings(const H5::DataSet& ds, const std::vector<std::string>& v) {
  if (v.empty()) return;
  const H5::DataType type = ds.getDataType();
  const std::vector<char> buffer = h5::pack(v, type.getSize());
  ds.write(buffer.data(), type);
}

// The object build_layout() is working on (for error messages).
std::string& current_object() {
  static std::string path;
  return path;
}

// /summary/sobol without Sobol quantities, or its group of a quantity not in the list.
bool is_unused_sobol_group(const std::string& path, const std::vector<std::string>& quantities) {
  if (path == "/summary/sobol") return quantities.empty();
  const std::string prefix = "/summary/sobol/";
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  return std::find(quantities.begin(), quantities.end(), path.substr(prefix.size())) == quantities.end();
}

// An optional /summary group of a design this file does not have (/summary/sobol or one of its
// quantities, /summary/nested without an outer grid, /summary/morris outside a morris study,
// /summary/copula without a copula).
bool unused_design_group(const std::string& path, const FileLayout& layout) {
  if (is_unused_sobol_group(path, layout.sobol_quantities)) return true;
  if (path == "/summary/nested") return layout.nested_outer_points == 0;
  if (path == "/summary/morris") return !layout.morris_summary;
  if (path == "/summary/copula") return !layout.copula.present();
  return false;
}

// Builds the complete layout in `file` and writes everything known at creation.
void build_layout(H5::H5File& file, const FileLayout& layout, const RootInfo& root, const NominalInfo& nominal) {
  const ResultsSchema& schema = current_results_schema();
  const Dims dims = dims_of(layout, nominal);
  const json root_values = root_attribute_values(root);
  std::vector<std::string> skipped_groups;  // optional groups left out

  for (const SchemaObject& o : schema.objects) {
    if (std::any_of(skipped_groups.begin(), skipped_groups.end(), [&](const std::string& g) { return under(o.path, g); }))
      continue;
    if (o.optional && o.path == "/optimization" && layout.optimization_capacity == 0) {
      skipped_groups.push_back(o.path);
      continue;
    }
    if (o.optional && unused_design_group(o.path, layout)) {
      skipped_groups.push_back(o.path);
      continue;
    }
    const int64_t repeats = o.repeat.empty() ? 1 : dims.at(o.repeat);
    for (int64_t k = 0; k < repeats; ++k) {
      const std::string path = o.repeat.empty() ? o.path : expand_slot(o.path, slot_name(k, repeats));
      current_object() = path;
      H5::Group group;
      H5::DataSet dataset;
      H5::H5Object* object = nullptr;
      if (o.is_group) {
        group = path == "/" ? file.openGroup("/") : file.createGroup(path);
        if (path != "/") h5::create_attribute(group, "description", Dtype{DtypeKind::string, 0}, o.description);
        object = &group;
      } else {
        const std::size_t exact = path == "/study_text"        ? root.study_text.size()
                                  : path == "/study_overrides" ? overrides_line_text(root.study_overrides).size()
                                                               : 1;
        dataset = create_dataset(file, o, path, dims, exact);
        object = &dataset;
      }
      for (const SchemaAttribute& a : o.attributes) {
        json value = a.fill;
        if (!a.dimension.empty()) value = dims.at(a.dimension);
        if (path == "/") {
          if (!root_values.contains(a.name)) throw std::logic_error("no value for root attribute " + a.name);
          value = root_values.at(a.name);
        }
        h5::create_attribute(*object, a.name, parse_dtype(a.dtype), value);
      }
    }
  }

  // Data known at creation.
  current_object() = "data written at creation";
  {
    const H5::DataSet ds = file.openDataSet("/study_text");
    const H5::DataType type = ds.getDataType();
    const std::vector<char> buffer = h5::pack({root.study_text}, type.getSize());
    ds.write(buffer.data(), type);
  }
  {
    const H5::DataSet ds = file.openDataSet("/study_overrides");
    const H5::DataType type = ds.getDataType();
    const std::vector<char> buffer = h5::pack({overrides_line_text(root.study_overrides)}, type.getSize());
    ds.write(buffer.data(), type);
  }
  auto scalar = [&](const char* path, double v) { file.openDataSet(path).write(&v, H5::PredType::NATIVE_DOUBLE); };
  scalar("/nominal/F_cr_N", nominal.F_cr_N);
  scalar("/nominal/F_cr_reduced_N", nominal.F_cr_reduced_N);
  scalar("/nominal/F_adm_static_N", nominal.F_adm_static_N);
  scalar("/nominal/admissible_deflection_m", nominal.admissible_deflection_m);
  write_doubles(file.openDataSet("/nominal/natural_frequencies_Hz"), nominal.natural_frequencies_Hz);
  write_doubles(file.openDataSet("/nominal/buckling_loads_N"), nominal.buckling_loads_N);
  write_doubles(file.openDataSet("/nominal/damping_ratios"), nominal.damping_ratios);
  const GainScheduleInfo& g = nominal.gain_schedule;
  write_doubles(file.openDataSet("/nominal/gain_schedule/design_loads_N"), g.design_loads_N);
  write_doubles(file.openDataSet("/nominal/gain_schedule/basis_load_N"), g.basis_load_N);
  std::vector<double> K;
  for (const auto& k : g.K) K.insert(K.end(), k.begin(), k.end());
  write_doubles(file.openDataSet("/nominal/gain_schedule/K"), K);
  write_doubles(file.openDataSet("/nominal/gain_schedule/care_relative_residual"), g.care_relative_residual);
  write_strings(file.openDataSet("/samples/parameter_names"), layout.parameter_names);
  write_strings(file.openDataSet("/samples/parameter_units"), layout.parameter_units);
  write_strings(file.openDataSet("/samples/parameter_applies_to"),
                layout.parameter_applies_to.empty() ? std::vector<std::string>(layout.parameter_names.size())
                                                    : layout.parameter_applies_to);
  for (const std::string& name : summarised_outputs())
    write_doubles(file.openDataSet("/summary/" + name + "/quantile_levels"), layout.quantile_levels);
  if (layout.optimization_capacity > 0)
    write_strings(file.openDataSet("/optimization/history/variable_names"), layout.optimization_variable_names);
  if (layout.copula.present()) {
    std::vector<std::string> names;
    std::vector<int64_t> columns;
    for (std::size_t j : layout.copula.columns) {
      names.push_back(layout.parameter_names[j]);
      columns.push_back(static_cast<int64_t>(j));
    }
    write_strings(file.openDataSet("/summary/copula/parameter_names"), names);
    file.openDataSet("/summary/copula/columns").write(columns.data(), H5::PredType::NATIVE_INT64);
    write_doubles(file.openDataSet("/summary/copula/rank_correlation"), layout.copula.rank_correlation);
    write_doubles(file.openDataSet("/summary/copula/normal_correlation"), layout.copula.normal_correlation);
  }
  if (layout.sample_index.given()) {  // in blocks, so that nothing per row is held
    const H5::DataSet ds = file.openDataSet("/samples/index");
    std::vector<int64_t> block;
    for (int64_t first = 0; first < layout.n_samples_in_file; first += kBlockRows) {
      block.resize(static_cast<std::size_t>(std::min<int64_t>(kBlockRows, layout.n_samples_in_file - first)));
      for (std::size_t k = 0; k < block.size(); ++k) block[k] = layout.sample_index.at(first + static_cast<int64_t>(k));
      h5::write_rows(ds, first, block.size(), H5::PredType::NATIVE_INT64, block.data());
    }
  }
}

std::string temporary_name(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return (target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(getpid()) + "-" +
                                  std::to_string(counter++)))
      .string();
}

// The lock that keeps --force off a file another process has open: HDF5 takes flock() on
// every file it opens (exclusive for a writer, shared for a reader; unless the environment sets
// HDF5_USE_FILE_LOCKING=FALSE). Holding an exclusive one on the old file while the new one is
// moved into place means nobody had it open. Without a file at `path` nothing is locked.
class ExclusiveLock {
 public:
  explicit ExclusiveLock(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    if (fd_ >= 0 && flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      error_ = errno;
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~ExclusiveLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  ExclusiveLock(const ExclusiveLock&) = delete;
  ExclusiveLock& operator=(const ExclusiveLock&) = delete;
  bool held_by_another() const { return error_ == EWOULDBLOCK; }

 private:
  int fd_ = -1;
  int error_ = 0;
};

// A process killed while it created `target` (before its partial file was moved into place)
// leaves ".NAME.partial-PID-N" beside it. Removed here when PID is no process on this machine
// and nobody holds the file's lock (a process on another host that shares the directory holds
// HDF5's lock on its partial while it writes it).
void remove_stale_partials(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + ".partial-";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // "PID-N"
    const std::size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos ||
        rest.find_first_not_of("0123456789-") != std::string::npos)
      continue;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || pid == getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    const ExclusiveLock lock(it->path().string());
    if (!lock.held_by_another()) fs::remove(it->path(), ec);
  }
}

// The file a path names now (device, inode), for noticing that it was replaced.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  bool operator==(const FileIdentity& o) const { return device == o.device && inode == o.inode; }
};

bool identity_of(const std::string& path, FileIdentity* id) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  *id = {st.st_dev, st.st_ino};
  return true;
}

// Moves `from` to `to`; without `replace` an existing `to` is never overwritten (atomically
// where the file system supports RENAME_NOREPLACE). Returns errno (0 on success).
int move_into_place(const std::string& from, const std::string& to, bool replace) {
  if (replace) return std::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
  if (renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return 0;
  if (errno != EINVAL && errno != ENOSYS) return errno;
  // File system without RENAME_NOREPLACE: link() also refuses an existing target.
  if (link(from.c_str(), to.c_str()) != 0) return errno;
  unlink(from.c_str());
  return 0;
}

// ---- reading helpers ----

std::vector<double> read_doubles(const H5::DataSet& ds) {
  hsize_t n = 1;
  for (hsize_t e : h5::extents(ds)) n *= e;
  std::vector<double> v(n);
  if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

std::vector<std::string> read_strings(const H5::DataSet& ds) {
  const H5::DataType type = ds.getDataType();
  if (!h5::matches(type, Dtype{DtypeKind::string, 0}))
    throw std::runtime_error(h5::describe(type) + " is not a fixed-length string");
  hsize_t n = 1;
  for (hsize_t e : h5::extents(ds)) n *= e;
  std::vector<char> buffer(n * type.getSize());
  if (n) ds.read(buffer.data(), type);
  return h5::unpack(buffer, type.getSize());
}

double read_scalar(const H5::DataSet& ds) {
  double v = std::nan("");
  ds.read(&v, H5::PredType::NATIVE_DOUBLE);
  return v;
}

int64_t read_scalar_int(const H5::DataSet& ds) {
  int64_t v = 0;
  ds.read(&v, H5::PredType::NATIVE_INT64);
  return v;
}

// Calls f(dataset name, column) for each column of a trace slot (TraceData or const TraceData).
template <class Trace, class F>
void for_each_trace_column(Trace& t, F&& f) {
  f("t_s", t.t_s);
  f("F_x_N", t.F_x_N);
  f("v_c_m", t.v_c_m);
  f("w_c_m", t.w_c_m);
  f("u_N", t.u_N);
  f("strain", t.strain);
}

}  // namespace

std::string truncate_message(const std::string& message, std::size_t max_bytes) {
  if (message.size() <= max_bytes) return message;
  const std::string ellipsis = "...";
  if (max_bytes < ellipsis.size()) return ellipsis.substr(0, max_bytes);
  std::size_t cut = max_bytes - ellipsis.size();
  // Step back over UTF-8 continuation bytes (10xxxxxx) so that no character is split.
  while (cut > 0 && (static_cast<unsigned char>(message[cut]) & 0xC0) == 0x80) --cut;
  return message.substr(0, cut) + ellipsis;
}

// =====================================================================================

struct ResultsFile::Impl {
  std::string path;
  bool writable = false;
  bool open = false;
  H5::H5File file;
  RootInfo root;
  FileLayout layout;
  NominalInfo nominal;
  std::map<std::string, H5::DataSet> datasets;  // opened on first use
  // Nothing per row is kept: /samples/index and /samples/completed are read from the file where
  // needed. pending_rows holds the rows written since the last flush only.
  std::vector<int64_t> pending_rows;
  struct SlotHeader {
    int64_t sample_index = -1;
    std::string kind;
    int64_t length = 0;
  };
  std::map<int, SlotHeader> pending_traces;
  FileIdentity identity;  // of the file opened, to notice its replacement under `path`
  int64_t optimization_length = 0;
  int64_t pending_optimization_length = 0;
  bool directory_synced = false;

  [[noreturn]] void io_error(const std::string& what, const H5::Exception& e) const {
    fail(Reason::io, path, "results file '" + path + "': " + what + ": " + hdf5_detail(e));
  }
  [[noreturn]] void refuse(const std::string& why) const {
    fail(Reason::invalid_record, path, "results file '" + path + "': " + why);
  }
  void require_open() const {
    if (!open) fail(Reason::io, path, "results file '" + path + "' is closed");
    h5::install_error_capture();  // in the calling thread (the batch runner's writer thread)
  }
  void require_writable() const {
    require_open();
    if (!writable) fail(Reason::io, path, "results file '" + path + "' is open read-only");
  }
  // Whether the file has the dataset p (cached): a per-sample output added after the file's
  // layout version (F_max_robust_N in a version 1 file) is absent and reads as not evaluated.
  std::map<std::string, bool> present;
  bool has_dataset(const std::string& p) {
    auto it = present.find(p);
    if (it == present.end()) it = present.emplace(p, h5::exists(file, p)).first;
    return it->second;
  }
  const H5::DataSet& dataset(const std::string& p) {
    auto it = datasets.find(p);
    if (it == datasets.end()) it = datasets.emplace(p, file.openDataSet(p)).first;
    return it->second;
  }
  std::string slot_path(int slot) const { return "/traces/" + slot_name(slot, layout.n_trace_slots); }
  void require_slot(int slot) const {
    if (slot < 0 || slot >= layout.n_trace_slots)
      refuse("trace slot " + std::to_string(slot) + " is outside 0 .. " + std::to_string(layout.n_trace_slots - 1));
  }

  void flush_file(Durability durability) {
    file.flush(H5F_SCOPE_GLOBAL);
    if (durability != Durability::power_loss) return;
    void* handle = nullptr;
    H5Fget_vfd_handle(file.getId(), H5P_DEFAULT, &handle);
    if (!handle || fsync(*static_cast<int*>(handle)) != 0)
      fail(Reason::io, path, "results file '" + path + "': fsync failed: " + std::strerror(errno));
    if (!directory_synced) {  // make the rename of create() durable too
      const std::string dir = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
      const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
      if (fd >= 0) {
        fsync(fd);
        ::close(fd);
      }
      directory_synced = true;
    }
  }

  // state[k] of rows [first, first + count): from /samples/status where committed[k], else
  // left as it is (not_completed).
  void read_states(int64_t first, int64_t count, const std::vector<uint8_t>& committed, std::vector<RowState>& state) {
    const H5::DataSet& status = dataset("/samples/status");
    const H5::DataType type = status.getDataType();
    const std::size_t length = type.getSize();
    std::vector<char> buffer(static_cast<std::size_t>(count) * length);
    h5::read_rows(status, first, count, type, buffer.data());
    for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k)
      if (committed[k]) state[k] = state_of_status(std::string_view(buffer.data() + k * length, length));
  }

  void write_completed(int64_t first, int64_t count, uint8_t value) {
    const std::vector<uint8_t> flags(static_cast<std::size_t>(count), value);
    h5::write_rows(dataset("/samples/completed"), first, count, H5::PredType::NATIVE_UINT8, flags.data());
  }

  void write_double_row(const std::string& p, int64_t row, double v) {
    h5::write_rows(dataset(p), row, 1, H5::PredType::NATIVE_DOUBLE, &v);
  }
  void write_string_row(const std::string& p, int64_t row, const std::string& v) {
    const H5::DataSet& ds = dataset(p);
    const H5::DataType type = ds.getDataType();
    const std::vector<char> buffer = h5::pack({v}, type.getSize());
    h5::write_rows(ds, row, 1, type, buffer.data());
  }
  double read_double_row(const std::string& p, int64_t row) {
    double v = std::nan("");
    h5::read_rows(dataset(p), row, 1, H5::PredType::NATIVE_DOUBLE, &v);
    return v;
  }
  std::string read_string_row(const std::string& p, int64_t row) { return read_string_rows(p, row, 1).at(0); }
  std::vector<std::string> read_string_rows(const std::string& p, int64_t first, int64_t count) {
    const H5::DataSet& ds = dataset(p);
    const H5::DataType type = ds.getDataType();
    std::vector<char> buffer(static_cast<std::size_t>(count) * type.getSize());
    h5::read_rows(ds, first, count, type, buffer.data());
    return h5::unpack(buffer, type.getSize());
  }

  std::vector<uint8_t> read_completed(int64_t first, int64_t count) {
    std::vector<uint8_t> flags(static_cast<std::size_t>(count), 0);
    h5::read_rows(dataset("/samples/completed"), first, count, H5::PredType::NATIVE_UINT8, flags.data());
    return flags;
  }
  int64_t read_index(int64_t row) {
    int64_t v = -1;
    h5::read_rows(dataset("/samples/index"), row, 1, H5::PredType::NATIVE_INT64, &v);
    return v;
  }

  void load();  // reads root, layout, nominal
};

void ResultsFile::Impl::load() {
  const H5::Group rootgroup = file.openGroup("/");
  if (!h5::attribute_exists(rootgroup, "schema_name"))
    fail(Reason::not_results_file, path, "'" + path + "' is not a buckle results file (no root attribute schema_name)");
  const std::string name = h5::read_string_attribute(rootgroup, "schema_name");
  if (name != kSchemaName)
    fail(Reason::not_results_file, path,
         "'" + path + "' is not a buckle results file (schema_name is '" + name + "', not '" + kSchemaName + "')");
  const int64_t version = h5::attribute_exists(rootgroup, "schema_version")
                              ? h5::read_int64_attribute(rootgroup, "schema_version")
                              : -1;
  if (!readable_results_version(version))
    fail(Reason::unsupported_version, path,
         "'" + path + "' has results schema_version " + std::to_string(version) + "; this buckle reads versions " +
             std::to_string(kOldestResultsVersion) + " to " + std::to_string(kCurrentResultsVersion));
  root.schema_version = version;

  auto s = [&](const char* a) { return h5::read_string_attribute(rootgroup, a); };
  auto i = [&](const char* a) { return h5::read_int64_attribute(rootgroup, a); };
  root.buckle_version = s("buckle_version");
  root.git_commit = s("git_commit");
  root.created_utc = s("created_utc");
  root.study_name = s("study_name");
  root.study_kind = s("study_kind");
  root.study_file = s("study_file");
  root.study_hash = s("study_hash");
  root.seed = i("seed");
  root.evaluate = s("evaluate");
  root.shard_index = i("shard_index");
  root.shard_count = i("shard_count");
  root.n_samples = i("n_samples");
  root.study_text = read_strings(dataset("/study_text")).at(0);
  if (version >= 2) root.study_overrides = overrides_from_line_text(read_strings(dataset("/study_overrides")).at(0));

  nominal.F_cr_N = read_scalar(dataset("/nominal/F_cr_N"));
  nominal.F_cr_reduced_N = read_scalar(dataset("/nominal/F_cr_reduced_N"));
  nominal.F_adm_static_N = read_scalar(dataset("/nominal/F_adm_static_N"));
  nominal.admissible_deflection_m = read_scalar(dataset("/nominal/admissible_deflection_m"));
  nominal.natural_frequencies_Hz = read_doubles(dataset("/nominal/natural_frequencies_Hz"));
  nominal.buckling_loads_N = read_doubles(dataset("/nominal/buckling_loads_N"));
  nominal.damping_ratios = read_doubles(dataset("/nominal/damping_ratios"));
  GainScheduleInfo& g = nominal.gain_schedule;
  g.design_loads_N = read_doubles(dataset("/nominal/gain_schedule/design_loads_N"));
  g.basis_load_N = read_doubles(dataset("/nominal/gain_schedule/basis_load_N"));
  const std::vector<double> K = read_doubles(dataset("/nominal/gain_schedule/K"));
  g.K.assign(K.size() / 48, {});
  for (std::size_t d = 0; d < g.K.size(); ++d) std::copy_n(K.begin() + 48 * d, 48, g.K[d].begin());
  g.care_relative_residual = read_doubles(dataset("/nominal/gain_schedule/care_relative_residual"));

  const H5::DataSet& index = dataset("/samples/index");
  layout.n_samples_in_file = static_cast<int64_t>(h5::extents(index).at(0));
  layout.parameter_names = read_strings(dataset("/samples/parameter_names"));
  layout.parameter_units = read_strings(dataset("/samples/parameter_units"));
  layout.parameter_applies_to = version >= 2 ? read_strings(dataset("/samples/parameter_applies_to"))
                                             : std::vector<std::string>(layout.parameter_names.size());
  const H5::Group traces = file.openGroup("/traces");
  layout.n_trace_slots = static_cast<int>(h5::read_int64_attribute(traces, "n_slots"));
  layout.trace_capacity = h5::read_int64_attribute(traces, "capacity");
  layout.quantile_levels = read_doubles(dataset("/summary/" + summarised_outputs().front() + "/quantile_levels"));
  for (const char* name : {"F_max_N", "F_max_eigen_N", "F_adm_passive_N"})
    if (h5::exists(file, std::string("/summary/sobol/") + name)) layout.sobol_quantities.push_back(name);
  if (h5::exists(file, "/summary/nested")) {
    const std::vector<hsize_t> outer = h5::extents(dataset("/summary/nested/outer_values"));
    layout.nested_outer_points = static_cast<int64_t>(outer.at(0));
    layout.nested_outer_parameters = static_cast<int64_t>(outer.at(1));
  }
  layout.morris_summary = h5::exists(file, "/summary/morris");
  if (h5::exists(file, "/summary/copula")) {
    const H5::DataSet& columns = dataset("/summary/copula/columns");
    std::vector<int64_t> c(static_cast<std::size_t>(h5::extents(columns).at(0)));
    if (!c.empty()) columns.read(c.data(), H5::PredType::NATIVE_INT64);
    for (int64_t j : c) {
      if (j < 0 || j >= static_cast<int64_t>(layout.parameter_names.size()))
        fail(Reason::damaged, path, "'" + path + "': /summary/copula/columns holds " + std::to_string(j) +
                                        ", not a column of /samples/parameter_names");
      layout.copula.columns.push_back(static_cast<std::size_t>(j));
    }
    layout.copula.rank_correlation = read_doubles(dataset("/summary/copula/rank_correlation"));
    layout.copula.normal_correlation = read_doubles(dataset("/summary/copula/normal_correlation"));
  }
  if (h5::exists(file, "/optimization")) {
    const H5::DataSet& objective = dataset("/optimization/history/objective");
    layout.optimization_capacity = static_cast<int>(h5::extents(objective).at(0));
    layout.optimization_variable_names = read_strings(dataset("/optimization/history/variable_names"));
    optimization_length = h5::read_int64_attribute(file.openGroup("/optimization/history"), "length");
    pending_optimization_length = optimization_length;
  }
}

// =====================================================================================

ResultsFile::ResultsFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ResultsFile::ResultsFile(ResultsFile&&) noexcept = default;
ResultsFile& ResultsFile::operator=(ResultsFile&& other) noexcept {
  if (this != &other) {
    ResultsFile old(std::move(impl_));  // flushed and closed by its destructor
    impl_ = std::move(other.impl_);
  }
  return *this;
}

ResultsFile::~ResultsFile() {
  if (!impl_ || !impl_->open) return;
  h5::install_error_capture();
  const h5::QuietHdf5Destructors quiet;
  try {
    if (impl_->writable) flush();
  } catch (...) {
  }
  try {
    impl_->datasets.clear();
    impl_->file.close();
  } catch (...) {
    h5::note_failed_close();
  }
}

ResultsFile ResultsFile::create(const std::string& path, const FileLayout& layout, const RootInfo& root_in,
                                const NominalInfo& nominal, bool force) {
  h5::install_error_capture();
  validate_create_inputs(path, layout, root_in, nominal);
  RootInfo root = root_in;
  root.study_hash = study_hash(root.study_text, root.study_overrides);
  root.schema_version = kCurrentResultsVersion;
  if (root.created_utc.empty()) root.created_utc = utc_now_iso8601();

  std::error_code ec;
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(dir, ec))
    fail(Reason::cannot_create, path,
         "cannot create results file '" + path + "': directory '" + dir.string() + "' does not exist");
  if (fs::is_directory(target, ec))
    fail(Reason::cannot_create, path, "cannot create results file '" + path + "': it is a directory");
  if (fs::exists(fs::symlink_status(target, ec)) && !force)
    fail(Reason::exists, path, "results file '" + path + "' already exists; use --force to overwrite it");
  const ExclusiveLock old_file(path);  // held until the new file is in place
  if (old_file.held_by_another())
    fail(Reason::in_use, path,
         "results file '" + path +
             "' is open in another process (a buckle run writing it, or a reader); --force does not replace a "
             "file in use");

  remove_stale_partials(target);
  const std::string temp = temporary_name(target);
  const int fd = ::open(temp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
  if (fd < 0)
    fail(Reason::cannot_create, path,
         "cannot create results file '" + path + "': " + std::strerror(errno) + " (in directory '" + dir.string() +
             "')");
  ::close(fd);

  // The C handle holds the last reference, so that a close that fails (disk full) fails in
  // H5Fclose below, quietly, and not in ~H5File, which would print to stderr.
  H5::FileCreatPropList creation;
  h5::set_chunk_index(creation);
  H5::FileAccPropList placement;
  h5::set_chunk_placement(placement);
  const hid_t fid = H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, creation.getId(), placement.getId());
  if (fid < 0) {
    const std::string detail = h5::last_error_text();
    std::remove(temp.c_str());
    fail(Reason::cannot_create, path, "cannot create results file '" + path + "': " + detail);
  }
  bool closing = false;  // H5Fclose is tried once: after a failure the id is not closable
  try {
    {
      const h5::QuietHdf5Destructors quiet;
      H5::H5File file(fid);  // a second reference to fid
      build_layout(file, layout, root, nominal);
    }
    closing = true;
    if (!h5::close_file(fid)) throw H5::FileIException("H5Fclose", "closing the new file failed: " + h5::last_error_text());
  } catch (const H5::Exception& e) {
    const std::string detail = hdf5_detail(e);
    if (!closing) h5::close_file(fid);
    std::remove(temp.c_str());
    fail(Reason::cannot_create, path,
         "cannot create results file '" + path + "': " + current_object() + ": " + detail);
  } catch (...) {
    if (!closing) h5::close_file(fid);
    std::remove(temp.c_str());
    throw;
  }
  if (const int err = move_into_place(temp, path, force); err != 0) {
    std::remove(temp.c_str());
    if (err == EEXIST)
      fail(Reason::exists, path, "results file '" + path + "' already exists; use --force to overwrite it");
    fail(Reason::cannot_create, path, "cannot create results file '" + path + "': rename: " + std::strerror(err));
  }
  return open_existing(path, true);
}

ResultsFile ResultsFile::open_existing(const std::string& path, bool writable) {
  h5::install_error_capture();
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(Reason::cannot_open, path, "results file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) fail(Reason::cannot_open, path, "results file '" + path + "' is a directory");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    fail(Reason::cannot_open, path, "'" + path + "' is not an HDF5 file");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->writable = writable;
  try {
    H5::FileAccPropList access;
    access.setSieveBufSize(kSieveBufferBytes);
    h5::set_chunk_cache(access);
    impl->file.openFile(path, writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, access);
  } catch (const H5::Exception& e) {
    std::string detail = hdf5_detail(e);
    detail += h5::open_failure_hint(detail);
    fail(Reason::cannot_open, path,
         "cannot open results file '" + path + "' for " + (writable ? "writing" : "reading") + ": " + detail);
  }
  impl->open = true;
  identity_of(path, &impl->identity);
  try {
    impl->load();
  } catch (const H5::Exception& e) {
    fail(Reason::damaged, path,
         "results file '" + path + "': cannot read the layout (run buckle check-results): " + hdf5_detail(e));
  } catch (const ResultsFileError&) {
    throw;
  } catch (const std::exception& e) {
    fail(Reason::damaged, path,
         "results file '" + path + "': cannot read the layout (run buckle check-results): " + e.what());
  }
  return ResultsFile(std::move(impl));
}

const std::string& ResultsFile::path() const { return impl_->path; }
bool ResultsFile::writable() const { return impl_->writable; }
const RootInfo& ResultsFile::root() const { return impl_->root; }
const FileLayout& ResultsFile::layout() const { return impl_->layout; }
const NominalInfo& ResultsFile::nominal() const { return impl_->nominal; }
std::vector<uint8_t> ResultsFile::completed() const { return completed(0, impl_->layout.n_samples_in_file); }

std::vector<uint8_t> ResultsFile::completed(int64_t first, int64_t count) const {
  Impl& m = *impl_;
  m.require_open();
  if (first < 0 || count < 0 || first + count > m.layout.n_samples_in_file)
    m.refuse("rows " + std::to_string(first) + " + " + std::to_string(count) + " are outside 0 .. " +
             std::to_string(m.layout.n_samples_in_file));
  try {
    return m.read_completed(first, count);
  } catch (const H5::Exception& e) {
    m.io_error("reading /samples/completed", e);
  }
}

void ResultsFile::read_block(int64_t first, int64_t count, int parameter, RowBlock& b) const {
  Impl& m = *impl_;
  const std::vector<uint8_t> committed = completed(first, count);
  if (parameter != RowSource::kNoParameter &&
      (parameter < 0 || static_cast<std::size_t>(parameter) >= m.layout.parameter_names.size()))
    m.refuse("parameter column " + std::to_string(parameter) + " does not exist");
  const auto n = static_cast<std::size_t>(count);
  b.state.assign(n, RowState::not_completed);
  b.values.resize(summarised_outputs().size());
  for (std::vector<double>& column : b.values) column.assign(n, kNotEvaluated);
  b.parameter.assign(parameter == RowSource::kNoParameter ? 0 : n, kNotEvaluated);
  if (std::none_of(committed.begin(), committed.end(), [](uint8_t c) { return c != 0; })) return;  // nothing to read
  try {
    m.read_states(first, count, committed, b.state);
    for (std::size_t q = 0; q < b.values.size(); ++q)
      h5::read_rows(m.dataset("/samples/" + summarised_outputs()[q]), first, count, H5::PredType::NATIVE_DOUBLE,
                    b.values[q].data());
    if (parameter != RowSource::kNoParameter)
      h5::read_column(m.dataset("/samples/parameters"), first, count, static_cast<hsize_t>(parameter),
                      H5::PredType::NATIVE_DOUBLE, b.parameter.data());
  } catch (const H5::Exception& e) {
    m.io_error("reading rows " + std::to_string(first) + " + " + std::to_string(count) + " of /samples", e);
  }
}
void ResultsFile::read_design_block(int64_t first, int64_t count, const std::vector<std::string>& outputs,
                                    DesignBlock& b) const {
  Impl& m = *impl_;
  const std::vector<uint8_t> committed = completed(first, count);
  const auto n = static_cast<std::size_t>(count);
  b.state.assign(n, RowState::not_completed);
  b.index.assign(n, -1);
  b.values.assign(outputs.size(), std::vector<double>(n, kNotEvaluated));
  if (std::none_of(committed.begin(), committed.end(), [](uint8_t c) { return c != 0; })) return;
  try {
    m.read_states(first, count, committed, b.state);
    h5::read_rows(m.dataset("/samples/index"), first, count, H5::PredType::NATIVE_INT64, b.index.data());
    for (std::size_t q = 0; q < outputs.size(); ++q)
      h5::read_rows(m.dataset("/samples/" + outputs[q]), first, count, H5::PredType::NATIVE_DOUBLE, b.values[q].data());
  } catch (const H5::Exception& e) {
    m.io_error("reading rows " + std::to_string(first) + " + " + std::to_string(count) + " of /samples", e);
  }
}

std::vector<int64_t> ResultsFile::sample_indices() const {
  Impl& m = *impl_;
  std::vector<int64_t> v(static_cast<std::size_t>(m.layout.n_samples_in_file), -1);
  try {
    if (!v.empty()) m.dataset("/samples/index").read(v.data(), H5::PredType::NATIVE_INT64);
  } catch (const H5::Exception& e) {
    m.io_error("reading /samples/index", e);
  }
  return v;
}

void ResultsFile::write_row(int64_t position, const SampleRow& row) {
  Impl& m = *impl_;
  m.require_writable();
  if (position < 0 || position >= m.layout.n_samples_in_file)
    m.refuse("row " + std::to_string(position) + " is outside 0 .. " + std::to_string(m.layout.n_samples_in_file - 1));
  if (row.parameters.size() != m.layout.parameter_names.size())
    m.refuse("row " + std::to_string(position) + " has " + std::to_string(row.parameters.size()) +
             " parameters, the file " + std::to_string(m.layout.parameter_names.size()));
  if (row.index < 0 || row.index >= m.root.n_samples)
    m.refuse("row " + std::to_string(position) + ": sample index " + std::to_string(row.index) +
             " is outside 0 .. n_samples-1 = " + std::to_string(m.root.n_samples - 1));
  int64_t stored = -1;
  try {
    stored = m.read_index(position);
  } catch (const H5::Exception& e) {
    m.io_error("reading /samples/index of row " + std::to_string(position), e);
  }
  if (stored >= 0 && stored != row.index)
    m.refuse("row " + std::to_string(position) + " belongs to sample " + std::to_string(stored) + ", not " +
             std::to_string(row.index));
  if (!in_enum(dataset_enum("/samples/status"), row.status))
    m.refuse("/samples/status = '" + row.status + "' is not one of " + enum_list(dataset_enum("/samples/status")));
  visit_sample_outputs(row, ChoiceCheck<Impl>{m});
  if (row.status == "pending")
    m.refuse("row " + std::to_string(position) + ": a written row has status 'ok' or 'error', not 'pending'");
  try {
    if (m.read_completed(position, 1)[0]) {  // un-commit before overwriting
      m.write_completed(position, 1, 0);
      m.flush_file(Durability::process_crash);
    }
    h5::write_rows(m.dataset("/samples/index"), position, 1, H5::PredType::NATIVE_INT64, &row.index);
    h5::write_rows(m.dataset("/samples/seed"), position, 1, H5::PredType::NATIVE_UINT64, &row.seed);
    h5::write_rows(m.dataset("/samples/parameters"), position, 1, H5::PredType::NATIVE_DOUBLE, row.parameters.data());
    m.write_string_row("/samples/status", position, row.status);
    m.write_string_row("/samples/message", position, truncate_message(row.message));
    if (m.root.schema_version == kCurrentResultsVersion) {
      visit_sample_outputs(row, OutputWriter<Impl>{m, position});
    } else {  // an older layout: its own names (layout_versions.h)
      SampleOutputs stored = row;
      stored.ramp_outcome = ramp_outcome_for_file(m.root.schema_version, row.ramp_outcome);
      visit_sample_outputs(stored, OutputWriter<Impl>{m, position});
    }
  } catch (const H5::Exception& e) {
    m.io_error("cannot write row " + std::to_string(position), e);
  }
  m.pending_rows.push_back(position);
}

SampleRow ResultsFile::read_row(int64_t position) const {
  Impl& m = *impl_;
  m.require_open();
  if (position < 0 || position >= m.layout.n_samples_in_file)
    m.refuse("row " + std::to_string(position) + " is outside 0 .. " + std::to_string(m.layout.n_samples_in_file - 1));
  return read_rows(position, 1).at(0);
}

std::vector<SampleRow> ResultsFile::read_rows(int64_t first, int64_t count) const {
  Impl& m = *impl_;
  m.require_open();
  if (first < 0 || count < 0 || first + count > m.layout.n_samples_in_file)
    m.refuse("rows " + std::to_string(first) + " + " + std::to_string(count) + " are outside 0 .. " +
             std::to_string(m.layout.n_samples_in_file));
  const auto n = static_cast<std::size_t>(count);
  const std::size_t p = m.layout.parameter_names.size();
  std::vector<SampleRow> rows(n);
  if (n == 0) return rows;
  const std::string what = count == 1 ? "cannot read row " + std::to_string(first)
                                      : "cannot read rows " + std::to_string(first) + " + " + std::to_string(count);
  try {
    std::vector<int64_t> index(n, -1);
    std::vector<uint64_t> seed(n, 0);
    std::vector<double> parameters(n * p, 0.0);
    h5::read_rows(m.dataset("/samples/index"), first, count, H5::PredType::NATIVE_INT64, index.data());
    h5::read_rows(m.dataset("/samples/seed"), first, count, H5::PredType::NATIVE_UINT64, seed.data());
    h5::read_rows(m.dataset("/samples/parameters"), first, count, H5::PredType::NATIVE_DOUBLE, parameters.data());
    const std::vector<std::string> status = m.read_string_rows("/samples/status", first, count);
    const std::vector<std::string> message = m.read_string_rows("/samples/message", first, count);
    OutputColumns columns;
    const SampleOutputs list;
    visit_sample_outputs(list, ColumnsReader<Impl>{m, first, count, columns});
    for (std::size_t k = 0; k < n; ++k) {
      SampleRow& r = rows[k];
      r.index = index[k];
      r.seed = seed[k];
      r.parameters.assign(parameters.begin() + static_cast<std::ptrdiff_t>(k * p),
                          parameters.begin() + static_cast<std::ptrdiff_t>((k + 1) * p));
      r.status = status[k];
      r.message = message[k];
      visit_sample_outputs(r, ColumnsScatter{columns, k});
      r.ramp_outcome = ramp_outcome_from_file(m.root.schema_version, r.ramp_outcome);
    }
  } catch (const H5::Exception& e) {
    m.io_error(what, e);
  }
  return rows;
}

void ResultsFile::write_trace(int slot, const TraceData& t) {
  Impl& m = *impl_;
  m.require_writable();
  m.require_slot(slot);
  const auto& kinds = attribute_enum("/traces/{slot}", "kind");
  if (t.kind.empty() || !in_enum(kinds, t.kind))
    m.refuse("trace kind '" + t.kind + "' is not 'controlled' or 'passive'");
  if (t.sample_index < 0 || t.sample_index >= m.root.n_samples)
    m.refuse("trace sample index " + std::to_string(t.sample_index) + " is outside 0 .. n_samples-1");
  const std::size_t n = t.t_s.size();
  bool same_length = true;
  for_each_trace_column(t, [&](const char*, const auto& column) { same_length = same_length && column.size() == n; });
  if (!same_length) m.refuse("trace columns t_s, F_x_N, v_c_m, w_c_m, u_N, strain must have the same length");
  const int64_t length = std::min<int64_t>(static_cast<int64_t>(n), m.layout.trace_capacity);
  const std::string base = m.slot_path(slot);
  try {
    const H5::Group group = m.file.openGroup(base);
    if (h5::read_int64_attribute(group, "sample_index") != -1 || h5::read_int64_attribute(group, "length") != 0) {
      // Mark the slot unused before overwriting its data, so a torn rewrite is never read as data.
      h5::write_int64_attribute(group, "sample_index", -1);
      h5::write_string_attribute(group, "kind", "");
      h5::write_int64_attribute(group, "length", 0);
      m.flush_file(Durability::process_crash);
    }
    for_each_trace_column(t, [&](const char* name, const auto& column) {
      h5::write_rows(m.file.openDataSet(base + "/" + name), 0, length, H5::PredType::NATIVE_DOUBLE, column.data());
    });
  } catch (const H5::Exception& e) {
    m.io_error("cannot write trace slot " + base, e);
  }
  m.pending_traces[slot] = {t.sample_index, t.kind, length};
}

TraceData ResultsFile::read_trace(int slot) const {
  Impl& m = *impl_;
  m.require_open();
  m.require_slot(slot);
  const std::string base = m.slot_path(slot);
  TraceData t;
  try {
    const H5::Group group = m.file.openGroup(base);
    t.sample_index = h5::read_int64_attribute(group, "sample_index");
    t.kind = h5::read_string_attribute(group, "kind");
    const int64_t length = std::clamp<int64_t>(h5::read_int64_attribute(group, "length"), 0, m.layout.trace_capacity);
    if (t.sample_index < 0 || t.kind.empty() || length == 0) return TraceData{};  // unused, or a torn header
    for_each_trace_column(t, [&](const char* name, auto& column) {
      column.resize(static_cast<std::size_t>(length));
      h5::read_rows(m.file.openDataSet(base + "/" + name), 0, length, H5::PredType::NATIVE_DOUBLE, column.data());
    });
  } catch (const H5::Exception& e) {
    m.io_error("cannot read trace slot " + base, e);
  }
  return t;
}

namespace {

// /summary/nested: one entry per outer point (nested_summary.h).
template <class Impl>
void write_nested_summary(Impl& m, const NestedSummary& n) {
  const auto points = static_cast<std::size_t>(m.layout.nested_outer_points);
  const auto p = static_cast<std::size_t>(m.layout.nested_outer_parameters);
  const std::size_t q = m.layout.quantile_levels.size();
  if (n.points() != points || n.n_outer_parameters != p || n.outer_values.size() != points * p ||
      n.quantities.size() != summarised_outputs().size())
    m.refuse("summary: /summary/nested needs " + std::to_string(points) + " outer points of " + std::to_string(p) +
             " values and every summarised output");
  write_doubles(m.dataset("/summary/nested/outer_values"), n.outer_values);
  m.dataset("/summary/nested/n_error").write(n.n_error.data(), H5::PredType::NATIVE_INT64);
  for (std::size_t k = 0; k < n.quantities.size(); ++k) {
    const NestedQuantity& nq = n.quantities[k];
    if (nq.name != summarised_outputs()[k] || nq.points.size() != points)
      m.refuse("summary: /summary/nested quantity " + std::to_string(k) + " is '" + nq.name + "' with " +
               std::to_string(nq.points.size()) + " points");
    std::vector<int64_t> count;
    std::vector<double> mean, sd, min, max, quantiles;
    for (const QuantityStats& st : nq.points) {
      if (st.quantiles.size() != q) m.refuse("summary: /summary/nested quantile levels differ from the file's");
      count.push_back(st.count);
      mean.push_back(st.mean);
      sd.push_back(st.std);
      min.push_back(st.min);
      max.push_back(st.max);
      quantiles.insert(quantiles.end(), st.quantiles.begin(), st.quantiles.end());
    }
    const std::string g = "/summary/nested/" + nq.name;
    m.dataset(g + "/count").write(count.data(), H5::PredType::NATIVE_INT64);
    write_doubles(m.dataset(g + "/mean"), mean);
    write_doubles(m.dataset(g + "/std"), sd);
    write_doubles(m.dataset(g + "/min"), min);
    write_doubles(m.dataset(g + "/max"), max);
    write_doubles(m.dataset(g + "/quantiles"), quantiles);
  }
}

// /summary/nested read back; the quantile levels are the file's.
template <class Impl>
NestedSummary read_nested_summary(Impl& m) {
  NestedSummary n;
  const auto points = static_cast<std::size_t>(m.layout.nested_outer_points);
  const std::size_t q = m.layout.quantile_levels.size();
  n.n_outer_parameters = static_cast<std::size_t>(m.layout.nested_outer_parameters);
  n.outer_values = read_doubles(m.dataset("/summary/nested/outer_values"));
  n.n_error.assign(points, 0);
  if (points > 0) m.dataset("/summary/nested/n_error").read(n.n_error.data(), H5::PredType::NATIVE_INT64);
  for (const std::string& name : summarised_outputs()) {
    const std::string g = "/summary/nested/" + name;
    std::vector<int64_t> count(points, 0);
    if (points > 0) m.dataset(g + "/count").read(count.data(), H5::PredType::NATIVE_INT64);
    const std::vector<double> mean = read_doubles(m.dataset(g + "/mean")), sd = read_doubles(m.dataset(g + "/std")),
                              min = read_doubles(m.dataset(g + "/min")), max = read_doubles(m.dataset(g + "/max")),
                              quantiles = read_doubles(m.dataset(g + "/quantiles"));
    NestedQuantity nq{name, {}};
    for (std::size_t o = 0; o < points; ++o) {
      QuantityStats st;
      st.count = count[o];
      st.mean = mean.at(o);
      st.std = sd.at(o);
      st.min = min.at(o);
      st.max = max.at(o);
      st.quantile_levels = m.layout.quantile_levels;
      st.quantiles.assign(quantiles.begin() + static_cast<std::ptrdiff_t>(o * q),
                          quantiles.begin() + static_cast<std::ptrdiff_t>((o + 1) * q));
      nq.points.push_back(std::move(st));
    }
    n.quantities.push_back(std::move(nq));
  }
  return n;
}

}  // namespace

void ResultsFile::write_summary(const SummaryData& s) {
  Impl& m = *impl_;
  m.require_writable();
  const std::size_t p = m.layout.parameter_names.size(), q = m.layout.quantile_levels.size();
  if (s.quantities.size() != summarised_outputs().size())
    m.refuse("summary: " + std::to_string(s.quantities.size()) + " quantities, the summarised outputs are " +
             std::to_string(summarised_outputs().size()));
  for (std::size_t k = 0; k < s.quantities.size(); ++k) {
    const SummarisedQuantity& sq = s.quantities[k];
    if (sq.name != summarised_outputs()[k])
      m.refuse("summary: quantity " + std::to_string(k) + " is '" + sq.name + "', not '" + summarised_outputs()[k] +
               "'");
    if (sq.spearman.size() != p)
      m.refuse("summary: " + spearman_path(sq.name) + " needs " + std::to_string(p) + " entries (one per parameter)");
    if (sq.spearman_n.size() != p)
      m.refuse("summary: " + spearman_n_path(sq.name) + " needs " + std::to_string(p) + " entries (one per parameter)");
    if (sq.spearman_ci.size() != p)
      m.refuse("summary: " + spearman_ci_path(sq.name) + " needs " + std::to_string(p) + " entries (one per parameter)");
    if (sq.stats.quantiles.size() != q || sq.stats.quantile_levels != m.layout.quantile_levels)
      m.refuse("summary: quantile levels differ from the file's (layout.quantile_levels)");
  }
  if (s.sobol)
    for (const SobolQuantity& sq : s.sobol->quantities)
      if (sq.first_order.size() != p || sq.total.size() != p || sq.first_order_ci.size() != p ||
          sq.total_ci.size() != p)
        m.refuse("summary: /summary/sobol/" + sq.name + " needs " + std::to_string(p) + " entries (one per parameter)");
  if (s.morris.has_value() != m.layout.morris_summary)
    m.refuse(std::string("summary: ") + (m.layout.morris_summary ? "the file's /summary/morris needs Morris measures"
                                                                  : "Morris measures, but the file has no /summary/morris"));
  if (s.morris) {
    if (s.morris->quantities.size() != morris_quantities().size())
      m.refuse("summary: /summary/morris needs " + std::to_string(morris_quantities().size()) + " quantities");
    for (std::size_t k = 0; k < s.morris->quantities.size(); ++k) {
      const MorrisQuantity& mq = s.morris->quantities[k];
      if (mq.name != morris_quantities()[k])
        m.refuse("summary: Morris quantity " + std::to_string(k) + " is '" + mq.name + "', not '" +
                 morris_quantities()[k] + "'");
      if (mq.mu.size() != p || mq.mu_star.size() != p || mq.sigma.size() != p || mq.count.size() != p ||
          mq.mu_star_ci.size() != p)
        m.refuse("summary: /summary/morris/" + mq.name + " needs " + std::to_string(p) + " entries (one per parameter)");
    }
  }
  if (s.copula && s.copula->layout != m.layout.copula)
    m.refuse(m.layout.copula.present() ? "summary: the copula differs from the file's /summary/copula"
                                       : "summary: has a copula, the file no /summary/copula");
  if (s.copula && s.copula->realised_rank_correlation.size() != m.layout.copula.columns.size() * m.layout.copula.columns.size())
    m.refuse("summary: copula realised_rank_correlation needs k x k entries");
  try {
    auto put_int = [&](const std::string& p_, int64_t v) { m.dataset(p_).write(&v, H5::PredType::NATIVE_INT64); };
    auto put = [&](const std::string& p_, double v) { m.dataset(p_).write(&v, H5::PredType::NATIVE_DOUBLE); };
    for (const SummarisedQuantity& sq : s.quantities) {
      const std::string g = "/summary/" + sq.name;
      const QuantityStats* st = &sq.stats;
      put_int(g + "/count", st->count);
      put(g + "/mean", st->mean);
      put(g + "/std", st->std);
      put(g + "/min", st->min);
      put(g + "/max", st->max);
      write_doubles(m.dataset(g + "/quantiles"), st->quantiles);
      write_doubles(m.dataset(spearman_path(sq.name)), sq.spearman);
      // A file that predates them (resumed or merged into in its own layout) stays without.
      if (h5::exists(m.file, spearman_n_path(sq.name))) {
        if (!sq.spearman_n.empty())
          m.dataset(spearman_n_path(sq.name)).write(sq.spearman_n.data(), H5::PredType::NATIVE_INT64);
        std::vector<double> ci;
        for (const SpearmanInterval& i : sq.spearman_ci) ci.insert(ci.end(), {i.low, i.high});
        write_doubles(m.dataset(spearman_ci_path(sq.name)), ci);
      }
    }
    if (s.morris) {
      put_int("/summary/morris/levels", s.morris->levels);
      put_int("/summary/morris/trajectories", s.morris->trajectories);
      put_int("/summary/morris/bootstrap", s.morris->bootstrap);
      for (const MorrisQuantity& mq : s.morris->quantities) {
        const std::string g = "/summary/morris/" + mq.name;
        write_doubles(m.dataset(g + "/mu"), mq.mu);
        write_doubles(m.dataset(g + "/mu_star"), mq.mu_star);
        write_doubles(m.dataset(g + "/sigma"), mq.sigma);
        if (!mq.count.empty()) m.dataset(g + "/count").write(mq.count.data(), H5::PredType::NATIVE_INT64);
        std::vector<double> ci;
        for (const std::array<double, 2>& i : mq.mu_star_ci) ci.insert(ci.end(), {i[0], i[1]});
        write_doubles(m.dataset(g + "/mu_star_ci"), ci);
      }
    }
    put_int("/summary/n_completed", s.n_completed);
    put_int("/summary/n_ok", s.n_ok);
    put_int("/summary/n_error", s.n_error);
    if (s.sobol) {
      put_int("/summary/sobol/base_size", s.sobol->base_size);
      put_int("/summary/sobol/bootstrap", s.sobol->bootstrap);
      for (const SobolQuantity& sq : s.sobol->quantities) {
        const std::string g = "/summary/sobol/" + sq.name;
        if (!h5::exists(m.file, g)) continue;  // not an output of this file's study
        auto pairs = [](const std::vector<std::array<double, 2>>& v) {
          std::vector<double> flat;
          for (const auto& a : v) flat.insert(flat.end(), {a[0], a[1]});
          return flat;
        };
        write_doubles(m.dataset(g + "/first_order"), sq.first_order);
        write_doubles(m.dataset(g + "/total"), sq.total);
        write_doubles(m.dataset(g + "/first_order_ci"), pairs(sq.first_order_ci));
        write_doubles(m.dataset(g + "/total_ci"), pairs(sq.total_ci));
        put_int(g + "/groups_used", sq.groups_used);
        put_int(g + "/groups_dropped", sq.groups_dropped);
      }
    }
    if (s.nested && m.layout.nested_outer_points > 0) write_nested_summary(m, *s.nested);
    if (s.copula) {
      write_doubles(m.dataset("/summary/copula/realised_rank_correlation"), s.copula->realised_rank_correlation);
      put_int("/summary/copula/realised_n", s.copula->n);
    }
  } catch (const H5::Exception& e) {
    m.io_error("cannot write /summary", e);
  }
}

SummaryData ResultsFile::read_summary() const {
  Impl& m = *impl_;
  m.require_open();
  SummaryData s;
  try {
    s.n_completed = read_scalar_int(m.dataset("/summary/n_completed"));
    s.n_ok = read_scalar_int(m.dataset("/summary/n_ok"));
    s.n_error = read_scalar_int(m.dataset("/summary/n_error"));
    for (SummarisedQuantity& sq : s.quantities) {
      const std::string g = "/summary/" + sq.name;
      QuantityStats* st = &sq.stats;
      st->count = read_scalar_int(m.dataset(g + "/count"));
      st->mean = read_scalar(m.dataset(g + "/mean"));
      st->std = read_scalar(m.dataset(g + "/std"));
      st->min = read_scalar(m.dataset(g + "/min"));
      st->max = read_scalar(m.dataset(g + "/max"));
      st->quantile_levels = read_doubles(m.dataset(g + "/quantile_levels"));
      st->quantiles = read_doubles(m.dataset(g + "/quantiles"));
      sq.spearman = read_doubles(m.dataset(spearman_path(sq.name)));
      if (h5::exists(m.file, spearman_n_path(sq.name))) {
        const H5::DataSet& n = m.dataset(spearman_n_path(sq.name));
        sq.spearman_n.assign(static_cast<std::size_t>(n.getSpace().getSimpleExtentNpoints()), 0);
        if (!sq.spearman_n.empty()) n.read(sq.spearman_n.data(), H5::PredType::NATIVE_INT64);
        const std::vector<double> ci = read_doubles(m.dataset(spearman_ci_path(sq.name)));
        for (std::size_t k = 0; k + 1 < ci.size(); k += 2) sq.spearman_ci.push_back({ci[k], ci[k + 1]});
      }
    }
    if (!m.layout.sobol_quantities.empty()) {
      SobolData d;
      d.base_size = read_scalar_int(m.dataset("/summary/sobol/base_size"));
      d.bootstrap = read_scalar_int(m.dataset("/summary/sobol/bootstrap"));
      auto pairs = [](const std::vector<double>& flat) {
        std::vector<std::array<double, 2>> v;
        for (std::size_t k = 0; k + 1 < flat.size(); k += 2) v.push_back({flat[k], flat[k + 1]});
        return v;
      };
      for (const std::string& name : m.layout.sobol_quantities) {
        const std::string g = "/summary/sobol/" + name;
        SobolQuantity sq;
        sq.name = name;
        sq.first_order = read_doubles(m.dataset(g + "/first_order"));
        sq.total = read_doubles(m.dataset(g + "/total"));
        sq.first_order_ci = pairs(read_doubles(m.dataset(g + "/first_order_ci")));
        sq.total_ci = pairs(read_doubles(m.dataset(g + "/total_ci")));
        sq.groups_used = read_scalar_int(m.dataset(g + "/groups_used"));
        sq.groups_dropped = read_scalar_int(m.dataset(g + "/groups_dropped"));
        d.quantities.push_back(std::move(sq));
      }
      s.sobol = std::move(d);
    }
    if (m.layout.nested_outer_points > 0) s.nested = read_nested_summary(m);
    if (m.layout.morris_summary) {
      MorrisSummary& ms = s.morris.emplace();
      ms.levels = read_scalar_int(m.dataset("/summary/morris/levels"));
      ms.trajectories = read_scalar_int(m.dataset("/summary/morris/trajectories"));
      ms.bootstrap = read_scalar_int(m.dataset("/summary/morris/bootstrap"));
      for (const std::string& name : morris_quantities()) {
        const std::string g = "/summary/morris/" + name;
        MorrisQuantity& mq = ms.quantities.emplace_back();
        mq.name = name;
        mq.mu = read_doubles(m.dataset(g + "/mu"));
        mq.mu_star = read_doubles(m.dataset(g + "/mu_star"));
        mq.sigma = read_doubles(m.dataset(g + "/sigma"));
        mq.count.assign(mq.mu.size(), 0);
        if (!mq.count.empty()) m.dataset(g + "/count").read(mq.count.data(), H5::PredType::NATIVE_INT64);
        const std::vector<double> ci = read_doubles(m.dataset(g + "/mu_star_ci"));
        for (std::size_t k = 0; k + 1 < ci.size(); k += 2) mq.mu_star_ci.push_back({ci[k], ci[k + 1]});
      }
    }
    if (m.layout.copula.present()) {
      CopulaSummary c;
      c.layout = m.layout.copula;
      c.realised_rank_correlation = read_doubles(m.dataset("/summary/copula/realised_rank_correlation"));
      c.n = read_scalar_int(m.dataset("/summary/copula/realised_n"));
      s.copula = c;
    }
  } catch (const H5::Exception& e) {
    m.io_error("cannot read /summary", e);
  }
  return s;
}

void ResultsFile::write_optimization_entry(int64_t k, const OptimizationEntry& e) {
  Impl& m = *impl_;
  m.require_writable();
  if (m.layout.optimization_capacity == 0) m.refuse("the file has no /optimization group (optimization_capacity 0)");
  if (k < 0 || k >= m.layout.optimization_capacity)
    m.refuse("optimization entry " + std::to_string(k) + " is outside 0 .. " +
             std::to_string(m.layout.optimization_capacity - 1));
  if (k < m.optimization_length) m.refuse("optimization entry " + std::to_string(k) + " is already committed");
  if (e.variables.size() != m.layout.optimization_variable_names.size())
    m.refuse("optimization entry has " + std::to_string(e.variables.size()) + " variables, the file " +
             std::to_string(m.layout.optimization_variable_names.size()));
  if (!in_enum(dataset_enum("/optimization/history/status"), e.status))
    m.refuse("optimization status '" + e.status + "' is not one of " +
             enum_list(dataset_enum("/optimization/history/status")));
  try {
    h5::write_rows(m.dataset("/optimization/history/variables"), k, 1, H5::PredType::NATIVE_DOUBLE, e.variables.data());
    m.write_double_row("/optimization/history/objective", k, e.objective);
    m.write_double_row("/optimization/history/F_max_N", k, e.F_max_N);
    m.write_string_row("/optimization/history/status", k, e.status);
    m.write_double_row("/optimization/history/time_s", k, e.time_s);
  } catch (const H5::Exception& ex) {
    m.io_error("cannot write optimization entry " + std::to_string(k), ex);
  }
  m.pending_optimization_length = std::max(m.pending_optimization_length, k + 1);
}

OptimizationEntry ResultsFile::read_optimization_entry(int64_t k) const {
  Impl& m = *impl_;
  m.require_open();
  if (k < 0 || k >= m.layout.optimization_capacity)
    m.refuse("optimization entry " + std::to_string(k) + " is outside the history's capacity " +
             std::to_string(m.layout.optimization_capacity));
  OptimizationEntry e;
  try {
    e.variables.assign(m.layout.optimization_variable_names.size(), 0.0);
    h5::read_rows(m.dataset("/optimization/history/variables"), k, 1, H5::PredType::NATIVE_DOUBLE, e.variables.data());
    e.objective = m.read_double_row("/optimization/history/objective", k);
    e.F_max_N = m.read_double_row("/optimization/history/F_max_N", k);
    e.status = m.read_string_row("/optimization/history/status", k);
    e.time_s = m.read_double_row("/optimization/history/time_s", k);
  } catch (const H5::Exception& ex) {
    m.io_error("cannot read optimization entry " + std::to_string(k), ex);
  }
  return e;
}

int64_t ResultsFile::optimization_length() const { return impl_->optimization_length; }

void ResultsFile::write_optimization_result(const std::string& result) {
  Impl& m = *impl_;
  m.require_writable();
  if (m.layout.optimization_capacity == 0) m.refuse("the file has no /optimization group (optimization_capacity 0)");
  if (!in_enum(dataset_enum("/optimization/result"), result))
    m.refuse("optimization result '" + result + "' is not one of " + enum_list(dataset_enum("/optimization/result")));
  try {
    const H5::DataSet& ds = m.dataset("/optimization/result");
    const H5::DataType type = ds.getDataType();
    const std::vector<char> buffer = h5::pack({result}, type.getSize());
    ds.write(buffer.data(), type);
  } catch (const H5::Exception& e) {
    m.io_error("cannot write /optimization/result", e);
  }
}

std::string ResultsFile::read_optimization_result() const {
  Impl& m = *impl_;
  m.require_open();
  if (m.layout.optimization_capacity == 0) m.refuse("the file has no /optimization group");
  try {
    const H5::DataSet& ds = m.dataset("/optimization/result");
    const H5::DataType type = ds.getDataType();
    std::vector<char> buffer(type.getSize());
    ds.read(buffer.data(), type);
    return h5::unpack(buffer, type.getSize()).at(0);
  } catch (const H5::Exception& e) {
    m.io_error("cannot read /optimization/result", e);
  }
  return "";
}

void ResultsFile::write_optimization_best(const OptimizationBest& b) {
  Impl& m = *impl_;
  m.require_writable();
  if (m.layout.optimization_capacity == 0) m.refuse("the file has no /optimization group (optimization_capacity 0)");
  if (b.variables.size() != m.layout.optimization_variable_names.size())
    m.refuse("optimization best has " + std::to_string(b.variables.size()) + " variables, the file " +
             std::to_string(m.layout.optimization_variable_names.size()));
  try {
    write_doubles(m.dataset("/optimization/best/variables"), b.variables);
    m.dataset("/optimization/best/F_max_N").write(&b.F_max_N, H5::PredType::NATIVE_DOUBLE);
    m.dataset("/optimization/best/F_max_confirmed_N").write(&b.F_max_confirmed_N, H5::PredType::NATIVE_DOUBLE);
    m.dataset("/optimization/best/objective").write(&b.objective, H5::PredType::NATIVE_DOUBLE);
  } catch (const H5::Exception& e) {
    m.io_error("cannot write /optimization/best", e);
  }
}

OptimizationBest ResultsFile::read_optimization_best() const {
  Impl& m = *impl_;
  m.require_open();
  if (m.layout.optimization_capacity == 0) m.refuse("the file has no /optimization group");
  OptimizationBest b;
  try {
    b.variables = read_doubles(m.dataset("/optimization/best/variables"));
    b.F_max_N = read_scalar(m.dataset("/optimization/best/F_max_N"));
    b.F_max_confirmed_N = read_scalar(m.dataset("/optimization/best/F_max_confirmed_N"));
    b.objective = read_scalar(m.dataset("/optimization/best/objective"));
  } catch (const H5::Exception& e) {
    m.io_error("cannot read /optimization/best", e);
  }
  return b;
}

void ResultsFile::flush(Durability durability) {
  Impl& m = *impl_;
  m.require_open();
  if (!m.writable) return;
  if (FileIdentity now; !identity_of(m.path, &now) || !(now == m.identity))
    fail(Reason::io, m.path,
         "results file '" + m.path +
             "' was replaced, moved or removed by another process while this run wrote it; the run stops "
             "(its rows so far are in the file it opened, which is no longer at this path)");
  try {
    m.flush_file(durability);  // 1. the data
    std::sort(m.pending_rows.begin(), m.pending_rows.end());
    m.pending_rows.erase(std::unique(m.pending_rows.begin(), m.pending_rows.end()), m.pending_rows.end());
    for (std::size_t a = 0; a < m.pending_rows.size();) {  // 2. the flags, in runs of adjacent rows
      std::size_t b = a + 1;
      while (b < m.pending_rows.size() && m.pending_rows[b] == m.pending_rows[b - 1] + 1) ++b;
      m.write_completed(m.pending_rows[a], static_cast<int64_t>(b - a), 1);
      a = b;
    }
    for (const auto& [slot, header] : m.pending_traces) {
      const H5::Group group = m.file.openGroup(m.slot_path(slot));
      h5::write_int64_attribute(group, "length", header.length);
      h5::write_string_attribute(group, "kind", header.kind);
      h5::write_int64_attribute(group, "sample_index", header.sample_index);
    }
    if (m.pending_optimization_length != m.optimization_length)
      h5::write_int64_attribute(m.file.openGroup("/optimization/history"), "length", m.pending_optimization_length);
    m.flush_file(durability);  // 3. the flags
  } catch (const H5::Exception& e) {
    m.io_error("flush failed", e);
  }
  m.pending_rows.clear();
  m.pending_traces.clear();
  m.optimization_length = m.pending_optimization_length;
}

void ResultsFile::close() {
  Impl& m = *impl_;
  if (!m.open) return;
  h5::install_error_capture();
  if (m.writable) flush();
  const h5::QuietHdf5Destructors quiet;
  try {
    m.datasets.clear();
    m.file.close();
  } catch (const H5::Exception& e) {
    h5::note_failed_close();
    m.open = false;
    m.io_error("close failed", e);
  }
  m.open = false;
}

}  // namespace buckle::io
