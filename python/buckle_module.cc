// The Python module `buckle` (pybind11): studies, the one-sample commands (model, design,
// stability, simulate), a batch of parameter rows (evaluate) and results files (read_results).
// The outermost layer, like engine/cli: it calls the engine's public functions and builds the
// same JSON objects as the CLI (evaluation/command_reports.h), handed to Python as dicts, plus
// NumPy arrays. README.md, "Python", describes the API.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <future>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "engine/control/design_failure.h"
#include "engine/evaluation/command_reports.h"
#include "engine/io/results_file.h"
#include "engine/io/sample_outputs.h"
#include "engine/model/invalid_parameter.h"
#include "engine/numerics/numerical_failure.h"
#include "engine/parallel/heap_policy.h"
#include "engine/runner/batch_runner.h"
#include "engine/runner/row_batch.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_file_error.h"
#include "engine/study/study_parser.h"
#include "python/summary_dict.h"

namespace py = pybind11;
using namespace buckle;

namespace {

// ---------------------------------------------------------------- errors

PyObject* g_study_error = nullptr;        // buckle.StudyError(ValueError)
PyObject* g_computation_error = nullptr;  // buckle.ComputationError(ValueError)
PyObject* g_results_error = nullptr;      // buckle.ResultsFileError(OSError)

void raise_study_error(const std::string& message, const std::string& file, int line, int column,
                       const std::string& key, const std::string& value, const std::string& reason) {
  py::object type = py::reinterpret_borrow<py::object>(g_study_error);
  py::object e = type(message);
  e.attr("file") = file;
  e.attr("line") = line;
  e.attr("column") = column;
  e.attr("key") = key;
  e.attr("value") = value;
  e.attr("reason") = reason;
  PyErr_SetObject(g_study_error, e.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const study::StudyFileError& e) {
    raise_study_error(e.what(), e.file(), e.position().line, e.position().column, e.key(), e.value(), e.reason());
  } catch (const InvalidParameter& e) {
    raise_study_error(e.what(), "", 0, 0, e.field(), e.value(), e.reason());
  } catch (const study::RunInputError& e) {
    raise_study_error(e.what(), "", 0, 0, "", "", e.what());
  } catch (const control::DesignFailure& e) {
    PyErr_SetString(g_computation_error, (std::string("controller design: ") + e.what()).c_str());
  } catch (const numerics::NumericalFailure& e) {
    PyErr_SetString(g_computation_error, (std::string("the study's numbers cannot be computed: ") + e.what()).c_str());
  } catch (const io::ResultsFileError& e) {
    PyErr_SetString(g_results_error, e.what());
  }
}

// ---------------------------------------------------------------- JSON and TOML <-> Python

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: throw std::logic_error("to_python: unexpected JSON value");
  }
}

// A Python value as a TOML node (dict -> table, list -> array, bool, int, float, str).
toml::table to_table(const py::dict& d, const std::string& where);

void insert_node(toml::array& a, const py::handle& v, const std::string& where);

template <class Insert>
void with_node(const py::handle& v, const std::string& where, Insert&& insert) {
  if (py::isinstance<py::bool_>(v)) {
    insert(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    insert(v.cast<int64_t>());
  } else if (py::isinstance<py::float_>(v)) {
    insert(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    insert(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    insert(to_table(v.cast<py::dict>(), where));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    for (const py::handle& e : v) insert_node(a, e, where);
    insert(std::move(a));
  } else if (py::hasattr(v, "item")) {  // NumPy scalar
    with_node(v.attr("item")(), where, insert);
  } else {
    throw py::type_error(where + ": a study value must be a dict, list, bool, int, float or str, not " +
                         std::string(py::str(py::type::of(v).attr("__name__"))));
  }
}

void insert_node(toml::array& a, const py::handle& v, const std::string& where) {
  with_node(v, where, [&](auto&& node) { a.push_back(std::forward<decltype(node)>(node)); });
}

toml::table to_table(const py::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    if (!py::isinstance<py::str>(k)) throw py::type_error(where + ": table keys must be strings");
    const std::string key = k.cast<std::string>();
    const std::string path = where.empty() ? key : where + "." + key;
    with_node(v, path, [&](auto&& node) { t.insert_or_assign(key, std::forward<decltype(node)>(node)); });
  }
  return t;
}

// A value of study.set() as the TOML text of --set key=value: a str as given (TOML, or a bare
// word taken as a string), anything else formatted by toml++.
std::string override_text(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  toml::table t;
  with_node(v, key, [&](auto&& node) { t.insert_or_assign("v", std::forward<decltype(node)>(node)); });
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::format_flags::none);
  std::string s = os.str();  // "v = <value>"
  const std::size_t eq = s.find('=');
  s = s.substr(eq + 1);
  while (!s.empty() && (s.front() == ' ')) s.erase(s.begin());
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// ---------------------------------------------------------------- Study

constexpr const char* kDefaultsFile = "(defaults)";

struct Study {
  std::string text;  // "" for the paper's defaults
  std::string file = kDefaultsFile;
  std::vector<std::string> overrides;
  study::StudyDefinition definition = study::default_study();

  // Parses text + overrides as `buckle <command> [STUDY] --set ...` does (cli/study_arguments.cc).
  void parse() {
    if (!text.empty())
      definition = study::parse_study_text(text, file, overrides);
    else if (overrides.empty())
      definition = study::default_study();
    else
      definition = study::parse_study_text("[study]\nname = \"paper_defaults\"\n", kDefaultsFile, overrides);
  }
};

Study study_from_text(const std::string& text, const std::string& name) {
  Study s;
  s.text = text;
  s.file = name;
  if (text.empty()) s.text = "\n";  // an empty file: every key at its default, named by `name`
  s.parse();
  return s;
}

const Study& or_default(const std::optional<Study>& s) {
  static const Study defaults;
  return s ? *s : defaults;
}

// ---------------------------------------------------------------- arrays

py::array_t<double> vector_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> columns4(const std::vector<std::array<double, 4>>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{4}});
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 4; ++k) out[i * 4 + k] = v[i][k];
  return a;
}

py::object string_array(const std::vector<std::string>& v) {
  return py::module_::import("numpy").attr("array")(py::cast(v), py::arg("dtype") = "str");
}

template <class Trace>
py::dict trace_dict(const Trace& t) {
  py::dict d;
  d["t_s"] = vector_array(t.t_s);
  d["F_x_N"] = vector_array(t.F_x_N);
  d["v_c_m"] = vector_array(t.v_c_m);
  d["w_c_m"] = vector_array(t.w_c_m);
  d["u_N"] = columns4(t.u_N);
  d["strain"] = columns4(t.strain);
  return d;
}

// The per-sample outputs of rows as one NumPy array per output, plus status and message.
template <class Row, class Ok, class Message>
py::dict output_arrays(const std::vector<const Row*>& rows, Ok&& status_of, Message&& message_of) {
  const auto& list = io::sample_output_list();
  const std::size_t n = rows.size();
  py::dict d;
  std::size_t k = 0;
  for (const io::OutputDeclaration& decl : list) {
    const std::string name(decl.info.name);
    if (decl.kind == io::OutputKind::number) {
      py::array_t<double> a(static_cast<py::ssize_t>(n));
      double* out = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) {
        struct Get {
          std::size_t want, at = 0;
          double value = NAN;
          void number(const io::OutputInfo&, double v) { if (at++ == want) value = v; }
          void integer(const io::OutputInfo&, int) { ++at; }
          void choice(const io::OutputInfo&, const std::string&, io::ChoiceValues) { ++at; }
        } get{k, 0, NAN};
        io::visit_sample_outputs(*rows[i], get);
        out[i] = get.value;
      }
      d[py::str(name)] = a;
    } else if (decl.kind == io::OutputKind::integer) {
      py::array_t<int32_t> a(static_cast<py::ssize_t>(n));
      int32_t* out = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) {
        struct Get {
          std::size_t want, at = 0;
          int value = 0;
          void number(const io::OutputInfo&, double) { ++at; }
          void integer(const io::OutputInfo&, int v) { if (at++ == want) value = v; }
          void choice(const io::OutputInfo&, const std::string&, io::ChoiceValues) { ++at; }
        } get{k, 0, 0};
        io::visit_sample_outputs(*rows[i], get);
        out[i] = get.value;
      }
      d[py::str(name)] = a;
    } else {
      std::vector<std::string> values(n);
      for (std::size_t i = 0; i < n; ++i) {
        struct Get {
          std::size_t want, at = 0;
          std::string value;
          void number(const io::OutputInfo&, double) { ++at; }
          void integer(const io::OutputInfo&, int) { ++at; }
          void choice(const io::OutputInfo&, const std::string& v, io::ChoiceValues) { if (at++ == want) value = v; }
        } get{k, 0, {}};
        io::visit_sample_outputs(*rows[i], get);
        values[i] = get.value;
      }
      d[py::str(name)] = string_array(values);
    }
    ++k;
  }
  std::vector<std::string> status(n), message(n);
  for (std::size_t i = 0; i < n; ++i) {
    status[i] = status_of(*rows[i]);
    message[i] = message_of(*rows[i]);
  }
  d["status"] = string_array(status);
  d["message"] = string_array(message);
  return d;
}

int thread_count(const std::optional<int>& threads) {
  if (!threads) return omp_get_num_procs();
  if (*threads < 1) throw py::value_error("threads must be >= 1, not " + std::to_string(*threads));
  return *threads;
}

// ---------------------------------------------------------------- commands

py::dict py_model(const std::optional<Study>& s) {
  const Study& st = or_default(s);
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    j = study::model_json(study::model_report(st.definition));
  }
  return to_python(j).cast<py::dict>();
}

py::dict py_design(const std::optional<Study>& s) {
  const Study& st = or_default(s);
  nlohmann::json j;
  std::shared_ptr<control::GainSchedule> schedule;
  {
    py::gil_scoped_release release;
    study::with_study_positions(st.definition, [&] {
      const study::EvaluationInput in = study::evaluation_input(st.definition);
      schedule = study::design_schedule(st.definition, in);
      j = study::design_json(in, *schedule, false);
    });
  }
  py::dict d = to_python(j).cast<py::dict>();
  const auto& points = schedule->points();
  const auto n = static_cast<py::ssize_t>(points.size());
  const py::ssize_t rows = points.front().design.K.rows(), cols = points.front().design.K.cols();
  const py::ssize_t poles = points.front().design.care.closed_loop_poles.size();
  py::array_t<double> K({n, rows, cols}), loads(n);
  py::array_t<std::complex<double>> P({n, poles});
  for (py::ssize_t p = 0; p < n; ++p) {
    const control::SchedulePoint& point = points[static_cast<std::size_t>(p)];
    loads.mutable_at(p) = point.load_N;
    for (py::ssize_t i = 0; i < rows; ++i)
      for (py::ssize_t k = 0; k < cols; ++k) K.mutable_at(p, i, k) = point.design.K(i, k);
    const auto sorted = study::sorted_poles(point);
    for (py::ssize_t k = 0; k < poles; ++k) P.mutable_at(p, k) = sorted[static_cast<std::size_t>(k)];
  }
  d["design_loads_N"] = loads;
  d["gains"] = K;
  d["poles"] = P;
  return d;
}

py::dict py_stability(const std::optional<Study>& s, const std::optional<int>& threads, bool margins) {
  const Study& st = or_default(s);
  study::StabilityRequest request;
  request.threads = thread_count(threads);
  request.margins = margins;
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    j = study::stability_json(study::stability_report(st.definition, request));
  }
  return to_python(j).cast<py::dict>();
}

py::dict py_simulate(const std::optional<Study>& s, bool traces) {
  const Study& st = or_default(s);
  study::SampleOutcome r;
  {
    py::gil_scoped_release release;
    r = study::simulate_nominal(study::simulation_study(st.definition, traces), traces);
  }
  py::dict d = to_python(study::simulate_json(r)).cast<py::dict>();
  if (traces) {
    py::dict t;
    for (const study::Trace& trace : r.traces) t[py::str(trace.kind)] = trace_dict(trace);
    d["traces"] = t;
  }
  return d;
}

py::dict py_evaluate(const Study& s, const py::object& samples, const std::optional<int>& threads) {
  const study::StudyDefinition& def = s.definition;
  const std::vector<study::SweepParameter> sweep_columns = def.sweep.columns();  // nested: outer, then inner
  const std::size_t P = sweep_columns.size();
  if (P == 0)
    throw py::value_error("evaluate: the study has no sweep parameters ([[sweep.parameter]]); its columns are "
                          "study.sweep_parameters");
  py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(samples);
  if (!a) throw py::value_error("evaluate: samples must be a float array [n, " + std::to_string(P) + "]");
  std::size_t n = 0;
  if (a.ndim() == 1 && static_cast<std::size_t>(a.shape(0)) == P) {
    n = 1;
  } else if (a.ndim() == 2 && static_cast<std::size_t>(a.shape(1)) == P) {
    n = static_cast<std::size_t>(a.shape(0));
  } else {
    std::string shape = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    shape += a.ndim() == 1 ? ",)" : ")";
    std::string columns;
    for (const auto& p : sweep_columns) columns += (columns.empty() ? "" : ", ") + p.path;
    throw py::value_error("evaluate: samples has shape " + shape + "; it needs [n, " + std::to_string(P) +
                          "] (or one row of " + std::to_string(P) + "), columns " + columns);
  }
  std::vector<double> rows(a.data(), a.data() + n * P);
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (!std::isfinite(rows[i])) {
      const std::string& key = sweep_columns[i % P].path;
      std::ostringstream v;
      v << rows[i];
      raise_study_error("samples row " + std::to_string(i / P) + ": " + key + " = " + v.str() +
                            ": must be a finite number",
                        "", 0, 0, key, v.str(), "must be a finite number");
      throw py::error_already_set();
    }
  const int nthreads = thread_count(threads);
  std::atomic<bool> stop{false};
  study::RowBatch batch;
  {
    py::gil_scoped_release release;
    // The batch runs on a thread of its own (with the engine's OpenMP team below it); this
    // thread looks for Ctrl-C (Python's signal handlers run only on the main thread, through
    // PyErr_CheckSignals) while it waits.
    std::future<study::RowBatch> result = std::async(std::launch::async, [&] {
      return study::evaluate_rows(def, rows, P, nthreads, stop);
    });
    bool interrupted = false;
    while (result.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        stop = true;
        interrupted = true;
        break;
      }
    }
    if (interrupted) {
      // Rows in progress finish; the Python error (KeyboardInterrupt) stays set.
      result.wait();
      py::gil_scoped_acquire acquire;
      throw py::error_already_set();
    }
    batch = result.get();
  }
  std::vector<const study::SampleOutcome*> ptrs;
  for (const auto& o : batch.outcomes) ptrs.push_back(&o);
  return output_arrays(
      ptrs, [](const study::SampleOutcome& o) { return std::string(o.ok ? "ok" : "error"); },
      [](const study::SampleOutcome& o) { return o.message; });
}

py::dict py_read_results(const std::string& path) {
  std::vector<io::SampleRow> all;
  std::vector<uint8_t> completed;
  io::RootInfo root;
  io::FileLayout layout;
  io::SummaryData summary;
  {
    py::gil_scoped_release release;
    const io::ResultsFile f = io::ResultsFile::open_existing(path, false);
    root = f.root();
    layout = f.layout();
    completed = f.completed();
    all = f.read_rows(0, layout.n_samples_in_file);
    summary = f.read_summary();
  }
  py::dict r;
  r["schema_version"] = root.schema_version;
  r["buckle_version"] = root.buckle_version;
  r["git_commit"] = root.git_commit;
  r["created_utc"] = root.created_utc;
  r["study_name"] = root.study_name;
  r["study_kind"] = root.study_kind;
  r["study_file"] = root.study_file;
  r["study_text"] = root.study_text;
  r["study_overrides"] = py::cast(root.study_overrides);
  r["study_hash"] = root.study_hash;
  r["seed"] = root.seed;
  r["evaluate"] = root.evaluate;
  r["shard_index"] = root.shard_index;
  r["shard_count"] = root.shard_count;
  r["n_samples"] = root.n_samples;

  std::vector<const io::SampleRow*> rows;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (completed[i]) rows.push_back(&all[i]);
  py::dict samples = output_arrays(
      rows, [](const io::SampleRow& o) { return o.status; }, [](const io::SampleRow& o) { return o.message; });
  const std::size_t P = layout.parameter_names.size();
  py::array_t<double> params({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(P)});
  py::array_t<int64_t> index(static_cast<py::ssize_t>(rows.size()));
  py::array_t<uint64_t> seed(static_cast<py::ssize_t>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < P; ++k) params.mutable_at(i, k) = rows[i]->parameters.at(k);
    index.mutable_at(i) = rows[i]->index;
    seed.mutable_at(i) = rows[i]->seed;
  }
  samples["parameters"] = params;
  samples["parameter_names"] = py::cast(layout.parameter_names);
  samples["parameter_units"] = py::cast(layout.parameter_units);
  samples["parameter_applies_to"] = py::cast(layout.parameter_applies_to);
  samples["index"] = index;
  samples["seed"] = seed;

  py::dict out;
  out["root"] = r;
  out["samples"] = samples;
  out["summary"] = python::summary_dict(summary);
  return out;
}

}  // namespace

PYBIND11_MODULE(buckle, m) {
  m.doc() =
      "buckle: active buckling control studies (Schaeffner & Platz 2016) from Python.\n"
      "Example: import buckle; buckle.model()['F_cr_N']";
  parallel::keep_freed_heap_for_reuse();  // as the CLI (heap_policy.h): the same numbers, faster

  g_study_error = PyErr_NewExceptionWithDoc(
      "buckle.StudyError",
      "Bad study input: attributes file, line, column (0: not from a file line), key, value, reason.",
      PyExc_ValueError, nullptr);
  g_computation_error = PyErr_NewExceptionWithDoc(
      "buckle.ComputationError", "The study's numbers cannot be computed (a solver or the controller design failed).",
      PyExc_ValueError, nullptr);
  g_results_error = PyErr_NewExceptionWithDoc(
      "buckle.ResultsFileError", "A results file cannot be read (not buckle's, damaged, another version).",
      PyExc_OSError, nullptr);
  m.attr("StudyError") = py::handle(g_study_error);
  m.attr("ComputationError") = py::handle(g_computation_error);
  m.attr("ResultsFileError") = py::handle(g_results_error);
  py::register_exception_translator(&translate);

  py::class_<Study>(m, "Study",
                    "A study: the paper's defaults (Study()), a file, TOML text or a dict, plus --set overrides.")
      .def(py::init<>())
      .def_static(
          "from_file",
          [](const std::string& path) {
            Study s;
            s.definition = study::parse_study_file(path);
            s.text = s.definition.text;
            s.file = s.definition.file;
            return s;
          },
          py::arg("path"))
      .def_static("from_toml", &study_from_text, py::arg("text"), py::arg("name") = "<string>")
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            std::ostringstream os;
            os << toml::toml_formatter(to_table(d, ""));
            return study_from_text(os.str() + "\n", "<dict>");
          },
          py::arg("d"))
      .def(
          "set",
          [](Study& s, const std::string& key, const py::object& value) -> Study& {
            s.overrides.push_back(key + "=" + override_text(value, key));
            try {
              s.parse();
            } catch (...) {
              s.overrides.pop_back();
              s.parse();
              throw;
            }
            return s;
          },
          py::arg("key"), py::arg("value"), py::return_value_policy::reference,
          "Override a key (like --set key=value), validated like the file; returns the study.")
      .def_property_readonly("text", [](const Study& s) { return s.text; })
      .def_property_readonly("overrides", [](const Study& s) { return s.overrides; })
      .def_property_readonly("file", [](const Study& s) { return s.file; })
      .def_property_readonly("name", [](const Study& s) { return s.definition.study.name; })
      .def_property_readonly("sweep_parameters",
                             [](const Study& s) {
                               std::vector<std::string> paths;
                               for (const auto& p : s.definition.sweep.columns()) paths.push_back(p.path);
                               return paths;
                             })
      .def("__repr__", [](const Study& s) {
        return "buckle.Study(file=" + std::string(py::repr(py::str(s.file))) +
               ", overrides=" + std::string(py::repr(py::cast(s.overrides))) + ")";
      });

  m.def("model", &py_model, py::arg("study") = py::none(), "buckle model --json as a dict");
  m.def("design", &py_design, py::arg("study") = py::none(),
        "buckle design --json as a dict, plus design_loads_N, gains [n, 4, 12] and poles [n, 12] as arrays");
  m.def("stability", &py_stability, py::arg("study") = py::none(), py::arg("threads") = py::none(),
        py::arg("margins") = true, "buckle stability --json as a dict (margins=False: --no-margins)");
  m.def("simulate", &py_simulate, py::arg("study") = py::none(), py::arg("traces") = true,
        "buckle simulate --json as a dict, plus traces {controlled, passive} of arrays");
  m.def("evaluate", &py_evaluate, py::arg("study"), py::arg("samples"), py::arg("threads") = py::none(),
        "Evaluate rows of the study's sweep parameters (columns: study.sweep_parameters) as buckle run does; "
        "returns one array per per-sample output plus status and message");
  m.def("read_results", &py_read_results, py::arg("path"),
        "A results file: {root, samples (completed rows), summary}");
}
