#pragma once
// Python bindings of the dataset files: trigrasp.load_dataset (numpy arrays).

#include <pybind11/pybind11.h>

namespace trigrasp::python {

/// Adds load_dataset to the module.
void AddDatasetBindings(pybind11::module_& m);

}  // namespace trigrasp::python
