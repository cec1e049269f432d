#pragma once
// The extension module cmpcc._cmpcc: each file binds one part of the C++ layers (module.cpp
// the core types, run_bindings.cpp flights, plans and studies). The Python package
// (python/cmpcc) wraps these in its public API.

#include <pybind11/pybind11.h>

namespace cmpcc::python {

void bindCore(pybind11::module_& module);
void bindRun(pybind11::module_& module);

/// Raises the pending Python exception (KeyboardInterrupt after a Ctrl-C) as
/// pybind11::error_already_set when a signal handler asks for it; call with the GIL held.
void throwIfInterrupted();

}  // namespace cmpcc::python
