// Module python: the `gesture` Python extension module (pybind11): predict, speak, render, check, Library, errors.
// What the bind_<area>.cc files of the module share: gesture.Error, JSON as Python objects, path arguments, and
// running a long C++ call without the GIL and with Ctrl-C. docs/python.md is the module's user documentation,
// gesture.pyi its type stub.
//
//   py::list out = RunWithoutGil([&] { return predictor->Predict(text, emotion); });  // Ctrl-C stops it cleanly
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/error.h"

namespace gesture::python {

namespace py = pybind11;

// Defines gesture.Error (a Python exception class with id, message, file, line, column and field) in `module`
// and translates every gesture::Error thrown through a binding into it.
void RegisterError(py::module_& module);
// A gesture.Error instance for `error`, not raised (lint reports list their issues as such).
py::object ToPythonError(const Error& error);

// nlohmann JSON as the Python objects json.loads gives: dict, list, str, int, float, bool, None.
py::object JsonToPython(const nlohmann::json& value);

// A str or os.PathLike argument as a path; None as "".
std::string PathArgument(const py::handle& value);
// The same for an optional argument typed `str | os.PathLike | None`.
std::string PathArgument(const std::optional<py::object>& value);

// Runs `work` on a worker thread with the GIL released, so other Python threads run meanwhile. The calling
// thread wakes every 50 ms to let Python handle its signals; when a handler raises (Ctrl-C: KeyboardInterrupt),
// the job is asked to stop as on SIGINT (core/interrupt.h: it unwinds at its next check, removing what it
// staged), and once it has, that exception is raised here. Otherwise what `work` threw is rethrown. `work` must
// not touch Python objects.
void RunInterruptible(const std::function<void()>& work);

template <typename Work>
auto RunWithoutGil(Work&& work) -> decltype(work()) {
  std::optional<decltype(work())> result;
  RunInterruptible([&] { result.emplace(work()); });
  return std::move(*result);
}

// Throws Error "python.params" naming the argument.
[[noreturn]] void ThrowParams(const std::string& field, const std::string& message);

// The bindings of each area (bind_<area>.cc).
void BindPredict(py::module_& module);
void BindSpeech(py::module_& module);
void BindLibrary(py::module_& module);
void BindCheck(py::module_& module);
void BindRender(py::module_& module);  // bind_gl_render.cc; only with GESTURE_HAVE_RENDER

}  // namespace gesture::python
