#pragma once
// The two-by-two problem of the family `lti:` (docs/lti.md, "Two-by-two plants"): a plant file
// with two inputs and two outputs under one loop per channel (mimo=diagonal), the same behind a
// static decoupler (decoupled) or a full multivariable PI (full). Internal to the problems library.
#include <memory>

#include "core/problem.hpp"
#include "problems/lti/model.hpp"
#include "problems/lti/spec.hpp"

namespace gaintune::lti {

/// InputError (one line naming the key) for a block or setting the 2 x 2 loop cannot take.
std::unique_ptr<Problem> make_mimo(const LtiSpec& spec, const MimoStateSpace& plant);

}  // namespace gaintune::lti
