#pragma once
// The boundary around a plugin's problems (docs/extending.md, "What gaintune does with a
// misbehaving plugin"): its factory and every call into what it built are guarded, so that a
// throw of anything, a null problem or a non-finite value becomes one InputError naming the
// plugin and the problem — never a crash, an abort or a result file holding null. Not installed:
// plugins never see it; the registry applies it when it merges a plugin's entries.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/parse.hpp"
#include "core/problem.hpp"

namespace gaintune {

using ProblemFactory = std::function<std::unique_ptr<Problem>(const std::vector<KeyValue>&)>;

/// `make` with the boundary: "plugin 'FILE': problem 'NAME'" names every failure.
ProblemFactory guard_plugin_factory(ProblemFactory make, const std::string& plugin_file, const std::string& family);

/// InputError unless `name` may name a plugin's problem family: not empty, not "." or "..", not
/// "python" (python:NAME is Python's), no ',' '=' ':' '+' '/' '\\', spaces or control characters.
void check_plugin_problem_name(const std::string& name, const std::string& plugin_file);

/// Runs `body`; any exception it throws becomes an InputError "`where`: `what` failed: ..." (an
/// InputError keeps its text after the prefix; something that is not a std::exception is named
/// as such).
void guard_call(const std::string& where, const char* what, const std::function<void()>& body);

}  // namespace gaintune
