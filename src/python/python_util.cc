#include "python/python_util.h"

#include <signal.h>

#include <pybind11/eval.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "core/interrupt.h"

namespace gesture::python {
namespace {

// gesture.Error, kept for the translator (the module is never unloaded, so the reference is never released).
py::handle g_error_type;

// A plain Python class, so that users can raise, catch, pickle (concurrent.futures' process pools send
// exceptions back pickled) and subclass it like any exception.
constexpr const char* kErrorClass = R"PY(
class Error(Exception):
    """An error of the testbed, with the stable id of docs/errors.md and where it was found.

    str(error) reads as the command line prints it: "[gesture.<id>] <file>:<line>: <field>: <message>".

    Attributes:
        id: the stable identifier, e.g. "emotion.unknown" (the CLI's "[gesture.emotion.unknown]").
        message: the message without id and location.
        file: the file the problem is in ("" when none).
        line: its 1-based line (0 when unknown).
        column: its 1-based column (0 when unknown).
        field: the field or argument it is about ("" when none), e.g. "text" or "tracks[0].keys[3].value".
    """

    def __init__(self, what, *, id="", message="", file="", line=0, column=0, field=""):
        super().__init__(what)
        self.id = id
        self.message = message or what
        self.file = file
        self.line = line
        self.column = column
        self.field = field
)PY";

}  // namespace

void RegisterError(py::module_& module) {
  py::exec(kErrorClass, module.attr("__dict__"));
  g_error_type = py::object(module.attr("Error")).release();
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const Error& e) {
      const py::object instance = ToPythonError(e);
      PyErr_SetObject(g_error_type.ptr(), instance.ptr());
    }
  });
}

py::object ToPythonError(const Error& error) {
  using namespace pybind11::literals;
  return g_error_type(error.what(), "id"_a = error.id(), "message"_a = error.message(), "file"_a = error.where().file,
                      "line"_a = error.where().line, "column"_a = error.where().column,
                      "field"_a = error.where().field);
}

py::object JsonToPython(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(value.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
    case nlohmann::json::value_t::string: return py::str(value.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const nlohmann::json& item : value) out.append(JsonToPython(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : value.items()) out[py::str(key)] = JsonToPython(item);
      return out;
    }
    case nlohmann::json::value_t::binary:
    case nlohmann::json::value_t::discarded: break;
  }
  return py::none();
}

std::string PathArgument(const py::handle& value) {
  if (value.is_none()) return "";
  return py::str(py::module_::import("os").attr("fspath")(value)).cast<std::string>();
}

std::string PathArgument(const std::optional<py::object>& value) { return value ? PathArgument(*value) : ""; }

void RunInterruptible(const std::function<void()>& work) {
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  bool python_raised = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!done) {
      finished.wait_for(lock, std::chrono::milliseconds(50));
      if (done || python_raised) continue;  // once the stop is requested, only wait for the unwinding
      lock.unlock();
      {
        // The signal handlers run here; only on the main thread, elsewhere this returns 0 at once.
        py::gil_scoped_acquire gil;
        python_raised = PyErr_CheckSignals() != 0;
      }
      if (python_raised) RequestInterrupt(SIGINT);
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (python_raised) {
    ClearInterrupt();
    throw py::error_already_set();  // the handler's exception, still set in this thread
  }
  if (failure) std::rethrow_exception(failure);
}

void ThrowParams(const std::string& field, const std::string& message) {
  throw Error("python.params", message, {.field = field});
}

}  // namespace gesture::python
