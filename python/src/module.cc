// The Python module `ftquad`: the command line's vocabulary (scenarios, simulate, bound, verify,
// montecarlo, tune) as functions that release the GIL and run on TBB's threads.
// Reference: docs/python-reference.md.
#include "bindings.h"
#include "ftq/yaml_fields.h"
#include "support.h"

PYBIND11_MODULE(ftquad, m) {
  namespace py = pybind11;
  m.doc() = R"doc(
ftquad: simulate, tune and verify the fixed-time adaptive neural backstepping quadrotor controller.

The functions mirror the ``ftquad`` command: ``Scenario`` (files, the built-in paper scenario,
``--set`` overrides, YAML), ``simulate``, ``simulate_batch``, ``bound``, ``verify``,
``montecarlo``, ``tune``. Results are Records with the fields of the command's JSON and numpy
arrays where the command writes CSV. Bad input raises ``ConfigError`` (a ``ValueError``) with the
message the command prints. Long calls release the GIL, run on TBB's threads and stop on Ctrl-C.
)doc";
  py::register_exception<ftq::ConfigError>(m, "ConfigError", PyExc_ValueError);
  m.attr("ConfigError").attr("__doc__") =
      "A rejected input (scenario, tuning, study or verify-option file, or an override): the "
      "message is the command's ('FILE:LINE: key = value: reason', '--set key: ...').";
  ftq::py_support::RegisterRecord(m);
  ftq::py_support::RegisterSimulate(m);
  ftq::py_support::RegisterStudies(m);
}
