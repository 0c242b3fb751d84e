// The `semireg` Python module (docs/python.md): meshes as numpy arrays, the decomposition and
// the conversion with the command line's options (generated from the library's option tables),
// the hierarchy with its levels and edits, the Metro comparison. Long stages run without the
// GIL; library errors become ValueError (bad options or input) or semireg.ProcessingError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/task_arena.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "semireg/domain/core/error.hpp"
#include "semireg/domain/core/progress.hpp"
#include "semireg/domain/core/version.hpp"
#include "semireg/domain/decompose/decompose.hpp"
#include "semireg/domain/decompose/decompose_options.hpp"
#include "semireg/domain/mesh/validate.hpp"
#include "semireg/domain/query/compare.hpp"
#include "semireg/domain/query/mesh_quality.hpp"
#include "semireg/multires/convert.hpp"
#include "semireg/multires/convert_options.hpp"
#include "semireg/multires/edit.hpp"
#include "semireg/multires/hierarchy_io.hpp"

namespace py = pybind11;
using semireg::OptionKind;
using semireg::OptionSpec;
using semireg::OptionValue;
namespace domain = semireg::domain;
namespace multires = semireg::multires;

namespace {

// ---- progress: one sink for the process, the callback of the thread that runs the call ----

struct ProgressTarget {
  py::object callback;   // None: progress is dropped
  py::object exception;  // the first exception the callback raised (re-raised after the call)
};
thread_local ProgressTarget* current_progress = nullptr;

void progress_to_python(const std::string& stage, const std::string& message) {
  ProgressTarget* t = current_progress;  // null on worker threads and outside a call
  if (!t || t->callback.is_none() || !t->exception.is_none()) return;
  py::gil_scoped_acquire gil;
  try {
    t->callback(stage, message);
  } catch (py::error_already_set& e) {
    t->exception = e.value();  // raised by the binding once the stage has returned
  }
}

//! Runs `work` without the GIL, with progress going to `callback` (None: nowhere), on at most
//! `threads` TBB threads (0: all cores).
template <class Work>
auto run_released(const py::object& callback, int threads, Work&& work) {
  ProgressTarget target{callback, py::none()};
  current_progress = &target;
  struct Reset {
    ~Reset() { current_progress = nullptr; }
  } reset;
  auto result = [&] {
    py::gil_scoped_release nogil;
    if (threads <= 0) return work();
    tbb::task_arena arena(threads);  // the stages' parallel loops stay inside it
    return arena.execute(work);
  }();
  if (!target.exception.is_none()) {
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(target.exception.ptr())),
                    target.exception.ptr());
    throw py::error_already_set();
  }
  return result;
}

// ---- arrays ----

//! A mesh from V (n x 3 float64) and F (m x 3 integer); copied once into the library's type.
domain::TriMesh mesh_from_arrays(const py::array& V, const py::array& F, const std::string& what) {
  auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(V);
  auto f = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(F);
  if (!v || v.ndim() != 2 || v.shape(1) != 3)
    throw py::value_error(what + ": V must be an (n, 3) array of numbers");
  if (!f || f.ndim() != 2 || f.shape(1) != 3)
    throw py::value_error(what + ": F must be an (m, 3) array of integers");
  domain::TriMesh m;
  m.positions.resize(static_cast<size_t>(v.shape(0)));
  auto vr = v.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    m.positions[size_t(i)] = domain::Vec3(vr(i, 0), vr(i, 1), vr(i, 2));
  auto fr = f.unchecked<2>();
  const auto n = static_cast<std::int64_t>(m.positions.size());
  m.faces.resize(static_cast<size_t>(f.shape(0)));
  for (py::ssize_t i = 0; i < f.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t x = fr(i, k);
      if (x < 0 || x >= n)
        throw py::value_error(what + ": F[" + std::to_string(i) + ", " + std::to_string(k) +
                              "] = " + std::to_string(x) + " is not a vertex index in [0, " +
                              std::to_string(n) + ")");
      m.faces[size_t(i)][size_t(k)] = static_cast<int>(x);
    }
  return m;
}

//! V (n x 3 float64) and F (m x 3 int32) viewing the mesh's own storage (no copy): the arrays
//! keep the mesh alive.
py::tuple arrays_from_mesh(domain::TriMesh mesh) {
  static_assert(sizeof(domain::Vec3) == 3 * sizeof(double), "positions are packed");
  static_assert(sizeof(domain::Face) == 3 * sizeof(int), "faces are packed");
  auto* owner = new domain::TriMesh(std::move(mesh));
  py::capsule keep(owner, [](void* p) { delete static_cast<domain::TriMesh*>(p); });
  const auto nv = static_cast<py::ssize_t>(owner->positions.size());
  const auto nf = static_cast<py::ssize_t>(owner->faces.size());
  py::array_t<double> V({nv, py::ssize_t(3)},
                        owner->positions.empty() ? nullptr : owner->positions[0].data(), keep);
  py::array_t<int> F({nf, py::ssize_t(3)}, owner->faces.empty() ? nullptr : owner->faces[0].data(),
                     keep);
  return py::make_tuple(V, F);
}

py::object json_dict(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// ---- options from keywords, generated from the tables ----

OptionValue python_value(OptionKind kind, const py::handle& v, const std::string& what) {
  const bool is_bool = py::isinstance<py::bool_>(v);
  switch (kind) {
    case OptionKind::flag:
      if (is_bool) return v.cast<bool>();
      break;
    case OptionKind::integer:
      if (!is_bool && py::isinstance<py::int_>(v)) return v.cast<long long>();
      break;
    case OptionKind::real:
      if (!is_bool && (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)))
        return v.cast<double>();
      break;
    default:
      if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  }
  static const char* kinds[] = {"True or False", "an integer", "a number", "a name", "a string"};
  throw py::value_error(what + " must be " + kinds[static_cast<int>(kind)] + ", got " +
                        py::repr(v).cast<std::string>());
}

//! Applies the keywords the table knows and removes them from `kwargs`.
template <class Options>
void take_options(const std::vector<OptionSpec<Options>>& specs, Options& o, py::dict& kwargs,
                  const std::string& context) {
  for (const OptionSpec<Options>& s : specs) {
    const py::str key(s.key());
    if (!kwargs.contains(key)) continue;
    const OptionValue v = python_value(s.kind, kwargs[key], context + ": " + s.key());
    semireg::set_option(s, o, v, context);
    PyDict_DelItem(kwargs.ptr(), key.ptr());
  }
}

void reject_unknown(const py::dict& kwargs, const std::string& function) {
  for (const auto& item : kwargs)
    throw py::type_error(function + "() got an unexpected keyword argument '" +
                         item.first.cast<std::string>() + "'");
}

//! The `threads` keyword: TBB threads for this call, >= 0 (0: every core).
int pop_threads(py::dict& kwargs);

py::object pop(py::dict& kwargs, const char* key) {
  if (!kwargs.contains(key)) return py::none();
  py::object v = kwargs[key];
  PyDict_DelItem(kwargs.ptr(), py::str(key).ptr());
  return v;
}

int pop_threads(py::dict& kwargs) {
  const py::object t = pop(kwargs, "threads");
  if (t.is_none()) return 0;
  if (!py::isinstance<py::int_>(t) || py::isinstance<py::bool_>(t) || t.cast<long long>() < 0 ||
      t.cast<long long>() > 1024)
    throw py::value_error("threads must be an integer in [0, 1024] (0: every core), got " +
                          py::repr(t).cast<std::string>());
  return t.cast<int>();
}

template <class Options>
std::string keyword_help(const std::vector<OptionSpec<Options>>& specs, const Options& d) {
  std::string s;
  for (const OptionSpec<Options>& o : specs)
    s += "    " + o.key() + " = " + semireg::format_option_value(o.get(d)) + ": " + o.help + "\n";
  return s;
}

// ---- the functions ----

py::tuple read_mesh(const std::string& path, bool strict) {
  domain::TriMesh m;
  {
    py::gil_scoped_release nogil;
    domain::ReadOptions read;
    read.strict = strict;
    m = domain::load_mesh(path, read);
  }
  return arrays_from_mesh(std::move(m));
}

py::object info(const py::array& V, const py::array& F) {
  domain::TriMesh m = mesh_from_arrays(V, F, "info");
  std::string text;
  {
    py::gil_scoped_release nogil;
    domain::ValidationReport report;
    const domain::TriMesh valid = domain::validate_and_repair(std::move(m), "arrays", {}, &report);
    const domain::MeshQuality quality = domain::measure_mesh_quality(valid);
    text = "{\"validation\": " + report.to_json() + ", \"quality\": " + quality.to_json() + "}";
  }
  py::object j = json_dict(text);
  py::dict out = j["validation"];
  out["quality"] = j["quality"];
  return std::move(out);
}

domain::TriMesh validated(domain::TriMesh m) {
  return domain::validate_and_repair(std::move(m), "arrays");
}

py::tuple decompose(const py::array& V, const py::array& F, py::kwargs kwargs) {
  py::dict kw(kwargs);
  const py::object callback = pop(kw, "progress");
  const int threads = pop_threads(kw);
  domain::DecomposeOptions o;
  take_options(domain::decompose_command_option_specs(), o, kw, "decompose");
  reject_unknown(kw, "decompose");
  o.validate();
  domain::TriMesh input = mesh_from_arrays(V, F, "decompose");
  auto [base, report] = run_released(callback, threads, [&] {
    domain::DecomposeReport rep;
    domain::BaseMesh b = domain::decompose(validated(std::move(input)), o, &rep);
    return std::make_pair(std::move(b.mesh), rep.to_json());
  });
  py::tuple arrays = arrays_from_mesh(std::move(base));
  return py::make_tuple(arrays[0], arrays[1], json_dict(report));
}

py::object compare(const py::array& V1, const py::array& F1, const py::array& V2,
                   const py::array& F2, long samples, int samples_per_face, std::uint64_t seed,
                   bool include_vertices) {
  domain::CompareOptions o;
  o.min_samples = samples;
  o.samples_per_face = samples_per_face;
  o.seed = seed;
  o.include_vertices = include_vertices;
  o.validate();
  domain::TriMesh a = mesh_from_arrays(V1, F1, "compare (reference)");
  domain::TriMesh b = mesh_from_arrays(V2, F2, "compare (test)");
  std::string text;
  {
    py::gil_scoped_release nogil;
    text = domain::compare_meshes(validated(std::move(a)), validated(std::move(b)), o).to_json();
  }
  return json_dict(text);
}

// ---- the hierarchy ----

struct PyHierarchy {
  multires::Hierarchy h;
  py::object report = py::none();  // convert's report (None after load)

  void check_level(int j, int first = 0) const {
    if (j < first || j >= h.num_levels)
      throw py::value_error("level " + std::to_string(j) + " is not in [" + std::to_string(first) +
                            ", " + std::to_string(h.num_levels - 1) + "]");
  }
  // Copies: an edit replaces the levels' storage, so a view could outlive its data.
  Eigen::MatrixX3d control(int j) const {
    check_level(j);
    return h.control[size_t(j)];
  }
  Eigen::MatrixX3d details(int j) const {
    check_level(j);
    return h.details[size_t(j)];
  }
  Eigen::MatrixX3d limit(int j) const {
    check_level(j);
    Eigen::MatrixX3d lim;
    py::gil_scoped_release nogil;
    h.refiner->limit_at(j, h.control[size_t(j)], &lim, nullptr);
    return lim;
  }
  //! Level j's faces, viewing the refiner's (immutable, shared) connectivity: no copy.
  py::array faces(int j) const {
    check_level(j);
    auto* owner = new std::shared_ptr<const multires::LoopRefiner>(h.refiner);
    py::capsule keep(owner, [](void* p) {
      delete static_cast<std::shared_ptr<const multires::LoopRefiner>*>(p);
    });
    const auto& f = (*owner)->faces(j);
    py::array_t<int> a({static_cast<py::ssize_t>(f.size()), py::ssize_t(3)}, f[0].data(), keep);
    a.attr("setflags")(py::arg("write") = false);  // the connectivity is shared
    return std::move(a);
  }
  void edit(int j, const Eigen::MatrixX3d& new_control) {
    check_level(j);
    const auto n = h.control[size_t(j)].rows();
    if (new_control.rows() != n || !new_control.allFinite())
      throw py::value_error("edit: level " + std::to_string(j) + " needs " + std::to_string(n) +
                            " x 3 finite control points, got " +
                            std::to_string(new_control.rows()) + " x 3");
    py::gil_scoped_release nogil;
    h.edit(j, new_control);
  }
  void detail_gain(int j, double g) {
    py::gil_scoped_release nogil;
    multires::scale_details(&h, j, g);
  }
  void save(const std::string& path) const {
    py::gil_scoped_release nogil;
    multires::write_hierarchy(h, path);
  }
};

std::unique_ptr<PyHierarchy> convert(const py::array& V, const py::array& F, py::kwargs kwargs) {
  py::dict kw(kwargs);
  const py::object callback = pop(kw, "progress");
  const py::object source = pop(kw, "source");
  const int threads = pop_threads(kw);
  multires::ConvertOptions o;
  o.measure_finest_control = false;  // as `semireg convert` without --report
  o.measure_quality = false;
  o.level_errors = multires::LevelErrors::finest;
  take_options(multires::convert_option_specs(), o, kw, "convert");
  const domain::DecomposeOptions dec_defaults = multires::hierarchy_decompose_defaults();
  domain::DecomposeOptions dec = dec_defaults;
  take_options(domain::decompose_option_specs(), dec, kw, "decompose");
  reject_unknown(kw, "convert");
  bool changed = false;
  for (const auto& s : domain::decompose_option_specs())
    changed = changed || s.get(dec) != s.get(dec_defaults);
  multires::check_option_combination(o, changed);
  o.decompose = std::make_shared<domain::DecomposeOptions>(dec);
  o.validate();
  const std::string source_path = source.is_none() ? "" : source.cast<std::string>();
  domain::TriMesh input = mesh_from_arrays(V, F, "convert");
  auto out = std::make_unique<PyHierarchy>();
  const std::string report = run_released(callback, threads, [&] {
    multires::ConvertReport rep;
    rep.input_name = source_path.empty() ? "arrays" : source_path;
    multires::ConvertResult r = multires::convert(validated(std::move(input)), o, &rep);
    multires::record_provenance(r.hierarchy, o, rep, source_path);
    out->h = std::move(r.hierarchy);
    return rep.to_json();
  });
  out->report = json_dict(report);
  return out;
}

std::unique_ptr<PyHierarchy> load(const std::string& path) {
  auto out = std::make_unique<PyHierarchy>();
  py::gil_scoped_release nogil;
  out->h = multires::read_hierarchy(path);
  return out;
}

py::dict provenance(const PyHierarchy& p) {
  py::dict d;
  d["input_file"] = p.h.provenance.input_file;
  d["input_hash"] = p.h.provenance.input_hash;
  d["version"] = p.h.provenance.version;
  d["options"] =
      p.h.provenance.options_json.empty() ? py::none() : json_dict(p.h.provenance.options_json);
  return d;
}

void bind_hierarchy(py::module_& m) {
  py::class_<PyHierarchy>(m, "Hierarchy",
                          "A Loop multiresolution hierarchy: levels 0 (base) .. levels-1")
      .def_property_readonly("levels", [](const PyHierarchy& p) { return p.h.num_levels; })
      .def_readonly("report", &PyHierarchy::report, "convert's report (dict), None after load")
      .def_property_readonly("provenance", &provenance)
      .def("control", &PyHierarchy::control, py::arg("j"), "control points p^j (n_j x 3 float64)")
      .def("faces", &PyHierarchy::faces, py::arg("j"), "faces of level j (m_j x 3 int32)")
      .def("limit", &PyHierarchy::limit, py::arg("j"),
           "limit positions of level j's vertices (n_j x 3 float64)")
      .def("details", &PyHierarchy::details, py::arg("j"),
           "details of level j in (t, b, n) frames (n_j x 3; level 0: 0 x 3)")
      .def("edit", &PyHierarchy::edit, py::arg("j"), py::arg("new_control"),
           "replace level j's control points; finer levels keep their details")
      .def("detail_gain", &PyHierarchy::detail_gain, py::arg("j"), py::arg("g"),
           "multiply level j's details by g (j = -1: every level)")
      .def("save", &PyHierarchy::save, py::arg("path"), "write the .smr file");
}

std::string convert_doc() {
  return "convert(V, F, progress=None, source=None, threads=0, **options) -> Hierarchy\n\n"
         "Options (the command line's, same defaults):\n" +
         keyword_help(multires::convert_option_specs(), multires::ConvertOptions{}) +
         keyword_help(domain::decompose_option_specs(), multires::hierarchy_decompose_defaults()) +
         "source: the input file's path, recorded (with its hash) in the .smr as the command line "
         "records it\nprogress: callable(stage, message)\nthreads: TBB threads for this call (0: "
         "every core)\n";
}

}  // namespace

PYBIND11_MODULE(semireg, m) {
  m.doc() = "semireg: Loop multiresolution hierarchies from triangle meshes (docs/python.md)";
  m.attr("__version__") = semireg::version();
  static py::exception<semireg::ProcessingError> processing(m, "ProcessingError",
                                                            PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const semireg::InvalidOptions& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semireg::InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const semireg::ProcessingError& e) {
      processing(e.what());
    } catch (const semireg::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  semireg::set_progress_sink(progress_to_python);
  semireg::set_progress_enabled(true);

  m.def("read_mesh", &read_mesh, py::arg("path"), py::arg("strict") = false,
        "read and validate a mesh file -> (V n x 3 float64, F m x 3 int32)");
  m.def("info", &info, py::arg("V"), py::arg("F"), "validation and quality report (dict)");
  m.def("decompose", &decompose, py::arg("V"), py::arg("F"),
        ("decompose(V, F, progress=None, threads=0, **options) -> (base V, base F, report dict)\n\n"
         "Options (the command line's, same defaults):\n" +
         keyword_help(domain::decompose_command_option_specs(), domain::DecomposeOptions{}))
            .c_str());
  m.def("convert", &convert, py::arg("V"), py::arg("F"), convert_doc().c_str());
  m.def("load", &load, py::arg("path"), "read a .smr file -> Hierarchy");
  const domain::CompareOptions c;
  m.def("compare", &compare, py::arg("V1"), py::arg("F1"), py::arg("V2"), py::arg("F2"),
        py::arg("samples") = c.min_samples, py::arg("samples_per_face") = c.samples_per_face,
        py::arg("seed") = c.seed, py::arg("include_vertices") = c.include_vertices,
        "Metro distance of (V2, F2) to the reference (V1, F1) -> dict");
  bind_hierarchy(m);
}
