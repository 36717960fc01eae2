#pragma once
// The FMI 2.0 C interface as gaintune calls it (docs/fmu.md), declared here from the standard's
// specification ("Functional Mock-up Interface for Model Exchange and Co-Simulation", version
// 2.0, sections 2.1.2-2.1.9, 3.2 and 4.2): the platform types, the status and callback types,
// and the function types a binary exports under their fmi2 names (no prefix). Only what the
// problem calls is declared.
#include <cstddef>

namespace gaintune::fmu::fmi2 {

extern "C" {

using Component = void*;
using ComponentEnvironment = void*;
using ValueReference = unsigned int;
using Real = double;
using Integer = int;
using Boolean = int;  // fmi2True = 1, fmi2False = 0
using Char = char;
using String = const Char*;

inline constexpr Boolean True = 1;
inline constexpr Boolean False = 0;

enum Status : int { OK = 0, Warning = 1, Discard = 2, Error = 3, Fatal = 4, Pending = 5 };
enum Type : int { ModelExchange = 0, CoSimulation = 1 };

using CallbackLogger = void (*)(ComponentEnvironment, String instance_name, Status, String category, String message, ...);
using CallbackAllocateMemory = void* (*)(std::size_t nobj, std::size_t size);
using CallbackFreeMemory = void (*)(void* obj);
using StepFinished = void (*)(ComponentEnvironment, Status);

struct CallbackFunctions {
  CallbackLogger logger;
  CallbackAllocateMemory allocate_memory;
  CallbackFreeMemory free_memory;
  StepFinished step_finished;
  ComponentEnvironment component_environment;
};

struct EventInfo {
  Boolean new_discrete_states_needed;
  Boolean terminate_simulation;
  Boolean nominals_of_continuous_states_changed;
  Boolean values_of_continuous_states_changed;
  Boolean next_event_time_defined;
  Real next_event_time;
};

// Common functions (section 2.1).
using GetVersionFn = const char* (*)();
using InstantiateFn = Component (*)(String instance_name, Type, String guid, String resource_location, const CallbackFunctions*,
                                    Boolean visible, Boolean logging_on);
using FreeInstanceFn = void (*)(Component);
using SetupExperimentFn = Status (*)(Component, Boolean tolerance_defined, Real tolerance, Real start_time, Boolean stop_time_defined,
                                     Real stop_time);
using ComponentFn = Status (*)(Component);  // EnterInitializationMode, ExitInitializationMode, Terminate, Reset
using GetRealFn = Status (*)(Component, const ValueReference vr[], std::size_t nvr, Real value[]);
using SetRealFn = Status (*)(Component, const ValueReference vr[], std::size_t nvr, const Real value[]);

// Model exchange (section 3.2).
using NewDiscreteStatesFn = Status (*)(Component, EventInfo*);
using SetTimeFn = Status (*)(Component, Real time);
using SetContinuousStatesFn = Status (*)(Component, const Real x[], std::size_t nx);
using GetStatesFn = Status (*)(Component, Real x[], std::size_t nx);  // GetDerivatives, GetContinuousStates
using CompletedIntegratorStepFn = Status (*)(Component, Boolean no_set_fmu_state_prior, Boolean* enter_event_mode,
                                             Boolean* terminate_simulation);

// Co-simulation (section 4.2).
using DoStepFn = Status (*)(Component, Real current_communication_point, Real communication_step_size, Boolean no_set_fmu_state_prior);

}  // extern "C"

}  // namespace gaintune::fmu::fmi2
