#pragma once
// What a run's manifest records about the build: components (libraries) register their names
// and versions here at start-up (the optimizers register NLopt's and Ceres's), so the core
// lists them without depending on them.
#include <map>
#include <string>

namespace gaintune {

/// Library name -> version of every registered component.
std::map<std::string, std::string>& build_components();
struct ComponentRegistrar {
  ComponentRegistrar(const std::string& name, const std::string& version) { build_components()[name] = version; }
};

}  // namespace gaintune
