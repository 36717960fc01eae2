#pragma once
// An FMI 2.0 FMU as gaintune loads it (docs/fmu.md): the archive unpacked with libzip into a
// private folder, modelDescription.xml read with pugixml, the binary for this platform loaded by
// its exact path under the plugin rules (an ELF check, no search path), and instances of it.
// Every bad input is an InputError naming the file and what is wrong.
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "problems/fmu/fmi2.hpp"

namespace gaintune::fmu {

struct Variable {
  std::string name;
  fmi2::ValueReference vr = 0;
  std::string causality = "local", variability = "continuous", initial;
  bool real = false;  // a <Real> variable (others are listed but cannot be tuned or compared)
  std::optional<double> start, min, max;
};

struct ModelDescription {
  std::string fmi_version, model_name, guid;
  std::string me_identifier, cs_identifier;  // modelIdentifier of <ModelExchange>, <CoSimulation>; empty if absent
  std::size_t event_indicators = 0, states = 0;
  std::optional<double> start_time, stop_time, step_size;  // <DefaultExperiment>
  std::vector<Variable> variables;
  std::vector<std::size_t> outputs;  // indices into variables, in order
  /// The variable called `name`, or nullptr.
  const Variable* find(const std::string& name) const;
};

/// The FMU at `path` unpacked into a private temporary folder (gaintune-fmu-PID-XXXXXX).
class Archive {
 public:
  /// InputError "WHAT: FILE: ..." for a file that is not a zip archive or is truncated, an entry
  /// outside the archive's folder, no modelDescription.xml, an XML error, an fmiVersion other
  /// than 2.0, no guid, no ModelExchange or CoSimulation element, a variable without a name or
  /// valueReference, a value that is not a number.
  Archive(const std::string& path, const std::string& what);
  ~Archive();
  Archive(const Archive&) = delete;
  Archive& operator=(const Archive&) = delete;
  const ModelDescription& model() const;
  const std::string& file() const;
  /// binaries/linux64/ID.so: InputError when the archive has none.
  std::string binary(const std::string& identifier) const;
  /// file:// URI of the resources folder (what fmi2Instantiate is given).
  std::string resources_uri() const;

  struct Unpacked;

 private:
  std::string what_;
  /// One unpacked copy per FMU file (path, size, modification time) and process, shared by every
  /// problem built from it and removed when the process ends (docs/fmu.md, "Limits").
  std::shared_ptr<const Unpacked> unpacked_;
};

/// The binary's functions for one interface. InputError for a missing symbol.
class Library {
 public:
  Library(const Archive& archive, fmi2::Type type, const std::string& what);
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  fmi2::Type type() const { return type_; }

  fmi2::InstantiateFn instantiate = nullptr;
  fmi2::FreeInstanceFn free_instance = nullptr;
  fmi2::SetupExperimentFn setup_experiment = nullptr;
  fmi2::ComponentFn enter_initialization_mode = nullptr, exit_initialization_mode = nullptr, terminate = nullptr, reset = nullptr;
  fmi2::GetRealFn get_real = nullptr;
  fmi2::SetRealFn set_real = nullptr;
  fmi2::DoStepFn do_step = nullptr;  // co-simulation
  fmi2::ComponentFn enter_event_mode = nullptr, enter_continuous_time_mode = nullptr;  // model exchange
  fmi2::NewDiscreteStatesFn new_discrete_states = nullptr;
  fmi2::SetTimeFn set_time = nullptr;
  fmi2::SetContinuousStatesFn set_continuous_states = nullptr;
  fmi2::GetStatesFn get_derivatives = nullptr, get_continuous_states = nullptr;
  fmi2::CompletedIntegratorStepFn completed_integrator_step = nullptr;

 private:
  void* handle_ = nullptr;
  fmi2::Type type_;
};

/// One instance (fmi2Instantiate ... fmi2FreeInstance); its logger keeps the last message.
class Instance {
 public:
  /// InputError when fmi2Instantiate returns NULL (with the FMU's logged message).
  Instance(const Library& lib, const Archive& archive, const std::string& what);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  fmi2::Component component() const { return c_; }
  const Library& library() const { return lib_; }
  /// The FMU's last logged message ("" if none), and clears it.
  std::string take_message();
  bool used = false;  // simulated since instantiation: reset before the next run

 private:
  static void log(fmi2::ComponentEnvironment env, fmi2::String instance, fmi2::Status status, fmi2::String category, fmi2::String message, ...);
  const Library& lib_;
  fmi2::CallbackFunctions callbacks_{};
  fmi2::Component c_ = nullptr;
  std::string message_;
};

/// Idle instances for the evaluations of a problem: an evaluation takes one (creating it when
/// none is idle: at most one per thread at a time) and gives it back.
class InstancePool {
 public:
  InstancePool(const Library& lib, const Archive& archive, std::string what) : lib_(lib), archive_(archive), what_(std::move(what)) {}
  std::unique_ptr<Instance> acquire();
  void release(std::unique_ptr<Instance> instance);

 private:
  const Library& lib_;
  const Archive& archive_;
  std::string what_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Instance>> idle_;
};

}  // namespace gaintune::fmu
