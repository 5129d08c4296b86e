#include "support.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "ftq/scenario_io.h"

namespace ftq::py_support {

py::object ToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(ToPython(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = ToPython(v);
      return d;
    }
    default: return py::none();
  }
}

Record MakeRecord(const nlohmann::json& fields) {
  Record r;
  r.fields = ToPython(fields).cast<py::dict>();
  return r;
}

namespace {

py::object Wrap(const py::object& v) {
  if (py::isinstance<py::dict>(v)) {
    Record r;
    r.fields = v.cast<py::dict>();
    return py::cast(std::move(r));
  }
  return v;
}

std::optional<py::object> Lookup(const Record& r, const std::string& key) {
  // extras never share a name with a field (the bindings choose them so)
  const py::str k(key);
  if (r.extras.contains(k)) return py::object(r.extras[k]);
  if (r.fields.contains(k)) return Wrap(py::reinterpret_borrow<py::object>(r.fields[k]));
  return std::nullopt;
}

py::list Keys(const Record& r) {
  py::list keys;
  for (const auto& kv : r.fields) keys.append(kv.first);
  for (const auto& kv : r.extras) keys.append(kv.first);
  return keys;
}

}  // namespace

void RegisterRecord(py::module_& m) {
  py::class_<Record>(m, "Record", R"doc(
A result: the fields of the command's report.json (or summary.json) as attributes and items.

``r.status``, ``r["status"]`` and ``r.to_dict()["status"]`` are the same value; a field that is a
JSON object comes back as a Record too (``r.metrics.rms_position``). Extras that have no JSON form
(numpy arrays such as ``trajectory`` or ``samples``, Scenario objects) are attributes as well but
are not part of ``to_dict()``, which is exactly the JSON the command writes.
)doc")
      .def("__getattr__",
           [](const Record& r, const std::string& key) {
             if (auto v = Lookup(r, key)) return *v;
             throw py::attribute_error("no field '" + key + "'");
           })
      .def("__getitem__",
           [](const Record& r, const std::string& key) {
             if (auto v = Lookup(r, key)) return *v;
             throw py::key_error(key);
           })
      .def("__contains__", [](const Record& r, const std::string& key) { return Lookup(r, key).has_value(); })
      .def("__dir__", &Keys)
      .def("keys", &Keys, "Names of the fields, then of the extras.")
      .def("to_dict", [](const Record& r) { return r.fields; },
           "The JSON fields as plain dicts and lists (what the command writes), without the extras.")
      .def("__repr__", [](const Record& r) {
        std::string s = "Record(";
        bool first = true;
        for (const auto& k : Keys(r)) {
          s += (first ? "" : ", ") + k.cast<std::string>();
          first = false;
        }
        return s + ")";
      });
}

std::vector<std::string> SplitHeader(const std::string& header) {
  std::vector<std::string> out;
  std::stringstream ss(header);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

namespace {

bool ParseDouble(const char* s, double& x) {
  if (*s == '\0') return false;
  char* end = nullptr;
  x = std::strtod(s, &end);
  return *end == '\0';
}

bool ParseWhole(const char* s, long long& x) {
  if (*s == '\0') return false;
  char* end = nullptr;
  x = std::strtoll(s, &end, 10);
  return *end == '\0';
}

/// Is the cell, as CellText writes it, a whole number (and which)? Only integral numbers are
/// printed to find out (to_chars may choose "1e+05").
bool WholeCell(const CsvCell& c, long long& v) {
  switch (c.kind) {
    case CsvCell::Kind::kEmpty: return false;
    case CsvCell::Kind::kWhole: v = c.whole; return true;
    case CsvCell::Kind::kText: return ParseWhole(c.text, v);
    case CsvCell::Kind::kNumber: {
      if (!(c.number == std::trunc(c.number))) return false;  // a fraction, or NaN
      return ParseWhole(FormatRoundTrip(c.number).c_str(), v);  // rare: flags are whole cells
    }
  }
  return false;
}

/// The cell as a float64 column holds it: NaN when empty; the number CellText's text reads back to
/// (FormatRoundTrip round-trips, except that it writes ±0 as "0").
double NumberCell(const CsvCell& c) {
  switch (c.kind) {
    case CsvCell::Kind::kEmpty: return std::numeric_limits<double>::quiet_NaN();
    case CsvCell::Kind::kWhole: return static_cast<double>(c.whole);
    case CsvCell::Kind::kNumber: return c.number == 0.0 ? 0.0 : c.number;
    case CsvCell::Kind::kText: {
      double x = std::numeric_limits<double>::quiet_NaN();
      ParseDouble(c.text, x);
      return x;
    }
  }
  return 0.0;
}

/// What the first pass learns of one column.
struct ColumnKind {
  bool whole = true;     ///< every cell a whole number
  bool numeric = true;   ///< every cell empty or a number
  bool texts = false, numbers = false;
  size_t width = 0;      ///< longest text
};

}  // namespace

py::dict TableColumns(const std::vector<std::string>& header, const RowSource& rows) {
  const size_t cols = header.size();
  std::vector<ColumnKind> kind(cols);
  py::ssize_t n = 0;
  rows([&](const std::vector<CsvCell>& row) {
    for (size_t c = 0; c < cols; ++c) {
      const CsvCell& cell = row[c];
      ColumnKind& k = kind[c];
      long long whole;
      double x;
      if (k.whole && !WholeCell(cell, whole)) k.whole = false;
      if (cell.kind == CsvCell::Kind::kText) {
        k.width = std::max(k.width, std::strlen(cell.text));
        k.texts = k.texts || *cell.text != '\0';
        if (k.numeric && *cell.text != '\0' && !ParseDouble(cell.text, x)) k.numeric = false;
      } else if (cell.kind != CsvCell::Kind::kEmpty) {
        k.numbers = true;
      }
    }
    ++n;
  });
  for (size_t c = 0; c < cols; ++c) {
    if (kind[c].texts && kind[c].numbers) throw std::logic_error("column " + header[c] + " mixes texts and numbers");
    if (n == 0) kind[c].whole = false;  // no rows: float64, as a reader of the CSV makes it
  }

  std::vector<py::array> arrays;
  for (size_t c = 0; c < cols; ++c) {
    const ColumnKind& k = kind[c];
    if (k.whole) {
      arrays.push_back(py::array_t<long long>(n));
    } else if (k.numeric) {
      arrays.push_back(py::array_t<double>(n));
    } else {  // fixed-width unicode, as numpy.array(list of str) makes it
      py::array a(py::dtype::from_args(py::str("<U" + std::to_string(k.width))), std::vector<py::ssize_t>{n});
      std::memset(a.mutable_data(), 0, static_cast<size_t>(a.nbytes()));
      arrays.push_back(std::move(a));
    }
  }
  py::ssize_t r = 0;
  rows([&](const std::vector<CsvCell>& row) {
    for (size_t c = 0; c < cols; ++c) {
      const ColumnKind& k = kind[c];
      if (k.whole) {
        long long v = 0;
        WholeCell(row[c], v);
        static_cast<long long*>(arrays[c].mutable_data())[r] = v;
      } else if (k.numeric) {
        static_cast<double*>(arrays[c].mutable_data())[r] = NumberCell(row[c]);
      } else {
        auto* out = static_cast<char32_t*>(arrays[c].mutable_data()) + static_cast<size_t>(r) * k.width;
        for (const char* t = row[c].text; *t != '\0'; ++t) *out++ = static_cast<unsigned char>(*t);
      }
    }
    ++r;
  });
  py::dict out;
  for (size_t c = 0; c < cols; ++c) out[py::str(header[c])] = arrays[c];
  return out;
}

py::object TrajectoryArray(const Recording& rec) {
  static const std::vector<std::string> names = SplitHeader(kRecordHeader);
  const auto rows = static_cast<py::ssize_t>(rec.rows.size());
  py::array_t<double> a({rows, static_cast<py::ssize_t>(kRecordColumns)});
  if (rows > 0) std::memcpy(a.mutable_data(), rec.rows.data(), sizeof(RecordRow) * rec.rows.size());
  py::list fields;
  for (const std::string& n : names) fields.append(py::make_tuple(n, "<f8"));
  py::object np = py::module_::import("numpy");
  return a.attr("view")(np.attr("dtype")(fields)).attr("reshape")(rows);
}

void Cancellation::CaptureError() {
  if (type_ == nullptr) {
    PyErr_Fetch(&type_, &value_, &traceback_);
  } else {
    PyErr_Clear();
  }
  flag.store(true);
}

void Cancellation::RethrowError() {
  if (type_ == nullptr) return;
  PyErr_Restore(type_, value_, traceback_);
  type_ = value_ = traceback_ = nullptr;
  throw py::error_already_set();
}

Cancellation::~Cancellation() {
  if (type_ != nullptr) {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }
}

namespace {

/// A Python value as YAML text for an override: bool → true/false, numbers → shortest round
/// trip (Python's repr), sequences → [a, b, c], str → as is.
std::string YamlText(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "item") && py::hasattr(v, "dtype") && py::len(v.attr("shape")) == 0) {
    return YamlText(v.attr("item")());  // a numpy scalar
  }
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) return py::repr(v).cast<std::string>();
  if (py::isinstance<py::sequence>(v) || py::hasattr(v, "tolist")) {
    py::object seq = py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v);
    std::string s = "[";
    bool first = true;
    for (const auto& e : seq) {
      s += (first ? "" : ", ") + YamlText(e);
      first = false;
    }
    return s + "]";
  }
  return py::str(v).cast<std::string>();
}

}  // namespace

std::vector<std::string> Assignments(const py::handle& spec) {
  std::vector<std::string> out;
  if (spec.is_none()) return out;
  if (py::isinstance<py::str>(spec)) return {spec.cast<std::string>()};
  if (py::isinstance<py::dict>(spec)) {
    for (const auto& [k, v] : spec.cast<py::dict>()) {
      out.push_back(py::str(k).cast<std::string>() + "=" + YamlText(v));
    }
    return out;
  }
  for (const auto& e : spec) {
    if (!py::isinstance<py::str>(e)) {
      throw py::type_error("an override is a 'key.path=value' string, got " +
                           py::repr(e).cast<std::string>());
    }
    out.push_back(e.cast<std::string>());
  }
  return out;
}

std::string ScenarioPath(const py::object& scenario) {
  if (scenario.is_none() || py::isinstance<Scenario>(scenario)) return "";
  return py::str(py::module_::import("os").attr("fspath")(scenario)).cast<std::string>();
}

std::string ReplayScenarioFile(const py::object& scenario) {
  if (py::isinstance<Scenario>(scenario)) return scenario.cast<const Scenario&>().name + ".yaml";
  return ScenarioPath(scenario);
}

Scenario ResolveScenario(const py::object& scenario, const std::vector<std::string>& set,
                         const ScenarioLoader& load, const ScenarioCheck& check) {
  if (py::isinstance<Scenario>(scenario)) {
    const Scenario& s = scenario.cast<const Scenario&>();
    return OverrideScenario(s, set, "(scenario " + s.name + ")", check);
  }
  return load(ScenarioPath(scenario), set, check);
}

}  // namespace ftq::py_support
