#pragma once
// Problems defined in Python (docs/python.md, "Problems in Python"): an object with bounds and
// fitness(x), optionally objectives and constraints (pygmo's get_nobj / get_nic), metrics(x)
// (so require= and objectives= work on them), batch forms, reference points; and
// register_problem, which makes such a class a registry family "python:NAME" with parameters.
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "core/problem.hpp"

namespace gaintune::python {

/// The problem an object defines; `registered` is its registry family ("python:NAME"), or ""
/// for an object passed directly (named "python:" + its name). InputError (ValueError) for
/// anything missing or malformed, naming the attribute.
std::unique_ptr<Problem> make_python_problem(pybind11::object obj, const std::string& registered = "");

/// gaintune.register_problem(name, factory, summary, params): "python:NAME[:key=value,...]"
/// builds factory(**params) (defaults: the keyword defaults of the factory's signature, given
/// by the caller as `params`); the family takes require=, objectives= and reference= on the
/// problem's metrics.
void register_problem(const std::string& name, pybind11::object factory, const std::string& summary, pybind11::dict params);

}  // namespace gaintune::python
