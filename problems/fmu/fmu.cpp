#include "problems/fmu/fmu.hpp"

#include <dlfcn.h>
#include <zip.h>

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <tuple>

#include <unistd.h>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/plugin.hpp"
#include "problems/fmu/supervisor.hpp"

namespace gaintune::fmu {
namespace fs = std::filesystem;

const Variable* ModelDescription::find(const std::string& name) const {
  for (const Variable& v : variables)
    if (v.name == name) return &v;
  return nullptr;
}

namespace {

constexpr std::uint64_t kMaxUnpacked = std::uint64_t{1} << 30;  // 1 GiB in all

/// Unpacks the entries a run needs of the zip at `path` into `dir`; InputError for anything wrong.
void unpack(const std::string& path, const std::string& dir, const std::string& where) {
  int code = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (!z) {
    zip_error_t e;
    zip_error_init_with_code(&e, code);
    const std::string msg = zip_error_strerror(&e);
    zip_error_fini(&e);
    throw InputError(where + ": not a zip archive, or a damaged or truncated one (" + msg + ")");
  }
  struct Closer {
    zip_t* z;
    ~Closer() { zip_discard(z); }
  } closer{z};
  const zip_int64_t n = zip_get_num_entries(z, 0);
  std::uint64_t total = 0;
  std::vector<char> buf(1 << 16);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    if (zip_stat_index(z, static_cast<zip_uint64_t>(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME))
      throw InputError(where + ": cannot read entry " + std::to_string(i) + " (" + zip_strerror(z) + ")");
    const std::string name = st.name;
    const fs::path rel = fs::path(name).lexically_normal();
    if (name.empty() || rel.is_absolute() || (!rel.empty() && *rel.begin() == ".."))
      throw InputError(where + ": entry " + quote_path(name) + " lies outside the archive's folder");
    // What a run needs: the description, this platform's binaries and the resources (not the
    // sources, documentation or other platforms' binaries an FMU may carry).
    const std::string r = rel.generic_string();
    if (r != "modelDescription.xml" && r.rfind("binaries/linux64/", 0) != 0 && r.rfind("resources/", 0) != 0) continue;
    zip_uint8_t opsys = 0;
    zip_uint32_t attributes = 0;
    if (zip_file_get_external_attributes(z, static_cast<zip_uint64_t>(i), 0, &opsys, &attributes) == 0 && opsys == ZIP_OPSYS_UNIX) {
      const unsigned type = (attributes >> 16) & 0170000u;
      if (type == 0120000u) throw InputError(where + ": entry " + quote_path(name) + " is a symbolic link; an FMU holds regular files and folders");
      if (type != 0 && type != 0100000u && type != 0040000u)
        throw InputError(where + ": entry " + quote_path(name) + " is not a regular file or folder (a device or FIFO entry)");
    }
    const fs::path out = fs::path(dir) / rel;
    if (name.back() == '/') {
      fs::create_directories(out);
      continue;
    }
    fs::create_directories(out.parent_path());
    zip_file_t* f = zip_fopen_index(z, static_cast<zip_uint64_t>(i), 0);
    if (!f) throw InputError(where + ": cannot open entry " + quote_path(name) + " (" + zip_strerror(z) + ")");
    std::ofstream os(out, std::ios::binary);
    zip_int64_t got;
    while ((got = zip_fread(f, buf.data(), buf.size())) > 0) {
      total += static_cast<std::uint64_t>(got);
      if (total > kMaxUnpacked) {
        zip_fclose(f);
        throw InputError(where + ": more than 1 GiB unpacked");
      }
      os.write(buf.data(), got);
    }
    const bool bad = got < 0;
    zip_fclose(f);
    if (bad) throw InputError(where + ": entry " + quote_path(name) + " is damaged or truncated");
    if (!os) throw InputError(where + ": cannot write " + quote_path(out.string()) + " while unpacking");
  }
}

std::optional<double> number_attribute(const pugi::xml_node& n, const char* attr, const std::string& where) {
  const pugi::xml_attribute a = n.attribute(attr);
  if (!a) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(a.value(), &end);
  if (end == a.value() || *end != '\0' || !std::isfinite(v))
    throw InputError(where + ": modelDescription.xml: attribute '" + std::string(attr) + "' of <" + n.name() + "> is " + quote_text(a.value()) +
                     ", not a finite number");
  return v;
}

ModelDescription parse_model(const std::string& xml_path, const std::string& where) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(xml_path.c_str());
  if (!r) throw InputError(where + ": modelDescription.xml: " + r.description() + " at byte " + std::to_string(r.offset));
  const pugi::xml_node root = doc.child("fmiModelDescription");
  if (!root) throw InputError(where + ": modelDescription.xml has no <fmiModelDescription> element");
  ModelDescription m;
  m.fmi_version = root.attribute("fmiVersion").value();
  if (m.fmi_version != "2.0")
    throw InputError(where + ": fmiVersion is " + quote_text(m.fmi_version) + "; gaintune reads FMI 2.0 FMUs (fmiVersion=\"2.0\")");
  m.model_name = root.attribute("modelName").value();
  m.guid = root.attribute("guid").value();
  if (m.guid.empty()) throw InputError(where + ": modelDescription.xml: <fmiModelDescription> has no guid");
  const double indicators = number_attribute(root, "numberOfEventIndicators", where).value_or(0.0);
  if (indicators < 0 || indicators != std::floor(indicators) || indicators > 1e9)
    throw InputError(where + ": modelDescription.xml: numberOfEventIndicators is " + format_exact(indicators) + ", not a count (0, 1, 2, ...)");
  m.event_indicators = static_cast<std::size_t>(indicators);
  if (const auto me = root.child("ModelExchange")) m.me_identifier = me.attribute("modelIdentifier").value();
  if (const auto cs = root.child("CoSimulation")) m.cs_identifier = cs.attribute("modelIdentifier").value();
  if (m.me_identifier.empty() && m.cs_identifier.empty())
    throw InputError(where + ": modelDescription.xml has neither <ModelExchange> nor <CoSimulation> (with a modelIdentifier)");
  if (const auto de = root.child("DefaultExperiment")) {
    m.start_time = number_attribute(de, "startTime", where);
    m.stop_time = number_attribute(de, "stopTime", where);
    m.step_size = number_attribute(de, "stepSize", where);
  }
  for (const pugi::xml_node sv : root.child("ModelVariables").children("ScalarVariable")) {
    Variable v;
    v.name = sv.attribute("name").value();
    if (v.name.empty()) throw InputError(where + ": modelDescription.xml: a <ScalarVariable> without a name");
    const auto vr = number_attribute(sv, "valueReference", where);
    if (!vr) throw InputError(where + ": modelDescription.xml: variable " + quote_text(v.name) + " has no valueReference");
    if (*vr < 0 || *vr != std::floor(*vr) || *vr > 4294967295.0)
      throw InputError(where + ": modelDescription.xml: variable " + quote_text(v.name) + ": valueReference " + format_exact(*vr) +
                       " is not an unsigned 32-bit integer");
    v.vr = static_cast<fmi2::ValueReference>(*vr);
    if (const auto a = sv.attribute("causality")) v.causality = a.value();
    if (const auto a = sv.attribute("variability")) v.variability = a.value();
    v.initial = sv.attribute("initial").value();
    if (const auto real = sv.child("Real")) {
      v.real = true;
      v.start = number_attribute(real, "start", where);
      v.min = number_attribute(real, "min", where);
      v.max = number_attribute(real, "max", where);
    }
    m.variables.push_back(std::move(v));
  }
  const auto index_of = [&](const pugi::xml_node& u) {
    const auto i = number_attribute(u, "index", where);
    if (!i || *i < 1 || *i > static_cast<double>(m.variables.size()))
      throw InputError(where + ": modelDescription.xml: <Unknown> with an index outside 1.." + std::to_string(m.variables.size()));
    return static_cast<std::size_t>(*i) - 1;
  };
  const pugi::xml_node ms = root.child("ModelStructure");
  for (const pugi::xml_node u : ms.child("Outputs").children("Unknown")) m.outputs.push_back(index_of(u));
  for (const pugi::xml_node u : ms.child("Derivatives").children("Unknown")) index_of(u), ++m.states;
  if (m.outputs.empty())  // an FMU that does not list them: its variables of causality output
    for (std::size_t i = 0; i < m.variables.size(); ++i)
      if (m.variables[i].causality == "output") m.outputs.push_back(i);
  return m;
}

}  // namespace

struct Archive::Unpacked {
  std::string file, dir;
  ModelDescription model;
  ~Unpacked() {
    std::error_code ec;
    fs::remove_all(dir, ec);
    unregister_unpacked(dir);
  }
};

namespace {

/// The unpacked copies of this process by (canonical path, size, modification time): a file
/// rewritten in between is unpacked again.
using UnpackKey = std::tuple<std::string, std::uintmax_t, long long>;
std::mutex& unpack_mutex() {
  static std::mutex m;
  return m;
}
std::map<UnpackKey, std::shared_ptr<const Archive::Unpacked>>& unpacked_cache() {
  static std::map<UnpackKey, std::shared_ptr<const Archive::Unpacked>> cache;
  return cache;
}

std::shared_ptr<const Archive::Unpacked> unpack_once(const std::string& file, const std::string& where) {
  std::error_code ec;
  const UnpackKey key{file, fs::file_size(file, ec), static_cast<long long>(fs::last_write_time(file, ec).time_since_epoch().count())};
  const std::lock_guard lock(unpack_mutex());
  auto& cache = unpacked_cache();
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  const fs::path tmp = fs::temp_directory_path(ec);
  static std::once_flag stale;
  std::call_once(stale, [&] { remove_stale_unpacked(tmp.string()); });  // a crashed or killed process's copies
  std::string tmpl = (tmp / ("gaintune-fmu-" + std::to_string(::getpid()) + "-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) throw InputError(where + ": cannot create a temporary folder to unpack it (" + std::strerror(errno) + ")");
  auto u = std::make_shared<Archive::Unpacked>();
  u->file = file;
  u->dir = tmpl;
  register_unpacked(u->dir);
  unpack(file, u->dir, where);  // on a throw, u's destructor removes the folder
  const fs::path xml = fs::path(u->dir) / "modelDescription.xml";
  if (!fs::is_regular_file(xml, ec)) throw InputError(where + ": the archive has no modelDescription.xml at its top");
  u->model = parse_model(xml.string(), where);
  cache[key] = u;
  return u;
}

}  // namespace

Archive::Archive(const std::string& path, const std::string& what) : what_(what) {
  std::error_code ec;
  const std::string where = what + ": path: " + quote_path(path);
  if (path.empty()) throw InputError(what + ": path: required: the FMU file (path=FILE.fmu, an FMI 2.0 archive)");
  if (!fs::is_regular_file(path, ec)) throw InputError(where + " is not a regular file (an FMI 2.0 .fmu)");
  unpacked_ = unpack_once(fs::canonical(path, ec).string(), where);
}

Archive::~Archive() = default;

const ModelDescription& Archive::model() const { return unpacked_->model; }
const std::string& Archive::file() const { return unpacked_->file; }

std::string Archive::binary(const std::string& identifier) const {
  const fs::path so = fs::path(unpacked_->dir) / "binaries" / "linux64" / (identifier + ".so");
  std::error_code ec;
  if (!fs::is_regular_file(so, ec))
    throw InputError(what_ + ": path: " + quote_path(file()) + " has no binary for this platform (binaries/linux64/" + identifier + ".so)");
  return so.string();
}

std::string Archive::resources_uri() const { return "file://" + (fs::path(unpacked_->dir) / "resources").string(); }

Library::Library(const Archive& archive, fmi2::Type type, const std::string& what) : type_(type) {
  const ModelDescription& m = archive.model();
  const std::string id = type == fmi2::CoSimulation ? m.cs_identifier : m.me_identifier;
  const std::string so = archive.binary(id);
  const std::string where = what + ": path: " + quote_path(archive.file()) + ": binaries/linux64/" + id + ".so";
  check_shared_object(so, where);
  handle_ = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    std::string msg = ::dlerror();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw InputError(where + ": cannot load: " + msg);
  }
  auto get = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(::dlsym(handle_, name));
    if (!fn) {
      ::dlclose(handle_);
      handle_ = nullptr;
      throw InputError(where + ": no symbol '" + name + "' (required for interface=" + (type_ == fmi2::CoSimulation ? "cs" : "me") + ")");
    }
  };
  get(instantiate, "fmi2Instantiate"), get(free_instance, "fmi2FreeInstance"), get(setup_experiment, "fmi2SetupExperiment");
  get(enter_initialization_mode, "fmi2EnterInitializationMode"), get(exit_initialization_mode, "fmi2ExitInitializationMode");
  get(terminate, "fmi2Terminate"), get(reset, "fmi2Reset"), get(get_real, "fmi2GetReal"), get(set_real, "fmi2SetReal");
  if (type == fmi2::CoSimulation) {
    get(do_step, "fmi2DoStep");
  } else {
    get(enter_event_mode, "fmi2EnterEventMode"), get(enter_continuous_time_mode, "fmi2EnterContinuousTimeMode");
    get(new_discrete_states, "fmi2NewDiscreteStates"), get(set_time, "fmi2SetTime");
    get(set_continuous_states, "fmi2SetContinuousStates"), get(get_derivatives, "fmi2GetDerivatives");
    get(get_continuous_states, "fmi2GetContinuousStates"), get(completed_integrator_step, "fmi2CompletedIntegratorStep");
  }
}

Library::~Library() {
  if (handle_) ::dlclose(handle_);
}

void Instance::log(fmi2::ComponentEnvironment env, fmi2::String instance, fmi2::Status status, fmi2::String category, fmi2::String message, ...) {
  (void)instance, (void)category;
  if (!env || !message || status == fmi2::OK) return;
  char text[512];
  va_list args;
  va_start(args, message);
  std::vsnprintf(text, sizeof text, message, args);
  va_end(args);
  static_cast<Instance*>(env)->message_ = text;
}

Instance::Instance(const Library& lib, const Archive& archive, const std::string& what) : lib_(lib) {
  callbacks_ = fmi2::CallbackFunctions{&Instance::log, std::calloc, std::free, nullptr, this};
  const std::string resources = archive.resources_uri();
  c_ = lib.instantiate("gaintune", lib.type(), archive.model().guid.c_str(), resources.c_str(), &callbacks_, fmi2::False, fmi2::False);
  if (!c_)
    throw InputError(what + ": path: " + quote_path(archive.file()) + ": fmi2Instantiate failed" +
                     (message_.empty() ? std::string(" (no message)") : ": " + message_));
}

Instance::~Instance() {
  if (c_) lib_.free_instance(c_);
}

std::string Instance::take_message() {
  std::string m;
  m.swap(message_);
  return m;
}

std::unique_ptr<Instance> InstancePool::acquire() {
  {
    const std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      auto i = std::move(idle_.back());
      idle_.pop_back();
      return i;
    }
  }
  return std::make_unique<Instance>(lib_, archive_, what_);
}

void InstancePool::release(std::unique_ptr<Instance> instance) {
  if (!instance) return;
  const std::lock_guard lock(mutex_);
  idle_.push_back(std::move(instance));
}

}  // namespace gaintune::fmu
