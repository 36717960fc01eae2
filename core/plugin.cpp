#include "core/plugin.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <tuple>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/plugin_guard.hpp"
#include "core/registry.hpp"

namespace gaintune {

namespace {

/// Plugins already loaded, by (registry, canonical path): loading the same file again (say
/// through GAINTUNE_PLUGIN_PATH and --plugin) is a no-op that returns the same names.
using LoadKey = std::tuple<const OptimizerRegistry*, const ProblemRegistry*, std::string>;
std::map<LoadKey, std::vector<std::string>>& loaded() {
  static std::map<LoadKey, std::vector<std::string>> m;
  return m;
}


#if defined(__x86_64__)
constexpr unsigned kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr unsigned kMachine = EM_AARCH64;
#else
#error "plugin loading checks ELF files of x86-64 or AArch64 only"
#endif

}  // namespace

/// InputError naming `where` unless `file` is a whole ELF shared object for this machine: the
/// header, the program and section header tables and every loadable segment lie inside the
/// file. dlopen maps the segments; one that reaches past the end of a truncated file is a
/// SIGBUS at the first touch, not an error dlopen could report.
void check_shared_object(const std::string& file, const std::string& where) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw InputError(where + ": cannot read the file (" + std::strerror(errno) + ")");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) throw InputError(where + ": not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  auto read_at = [&](std::uint64_t offset, void* buf, std::size_t n) {
    return offset <= size && n <= size - offset && ::pread(fd, buf, n, static_cast<off_t>(offset)) == static_cast<ssize_t>(n);
  };
  const std::string not_so = ": not a shared object for this machine (";
  Elf64_Ehdr eh{};
  if (!read_at(0, &eh, sizeof eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    throw InputError(where + not_so + "no ELF header)");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_machine != kMachine)
    throw InputError(where + not_so + "an ELF file of another class, byte order or machine)");
  if (eh.e_type != ET_DYN) throw InputError(where + not_so + "an ELF file but not a shared object)");
  if (eh.e_phentsize != sizeof(Elf64_Phdr) || eh.e_phnum == 0 ||
      eh.e_phoff > size || static_cast<std::uint64_t>(eh.e_phnum) * sizeof(Elf64_Phdr) > size - eh.e_phoff)
    throw InputError(where + not_so + "its program headers are missing or cut off: a truncated file?)");
  if (eh.e_shoff != 0 && (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shoff > size ||
                          static_cast<std::uint64_t>(eh.e_shnum) * sizeof(Elf64_Shdr) > size - eh.e_shoff))
    throw InputError(where + not_so + "its section headers are cut off: a truncated file?)");
  for (unsigned i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph{};
    if (!read_at(eh.e_phoff + i * sizeof(Elf64_Phdr), &ph, sizeof ph))
      throw InputError(where + not_so + "cannot read its program headers)");
    if (ph.p_type == PT_LOAD && (ph.p_offset > size || ph.p_filesz > size - ph.p_offset))
      throw InputError(where + not_so + "a loadable segment reaches past the end of the file: a truncated file?)");
  }
}


std::vector<std::string> load_plugin(const std::string& path, OptimizerRegistry* optimizers, ProblemRegistry* problems) {
  OptimizerRegistry& target = optimizers ? *optimizers : OptimizerRegistry::global();
  ProblemRegistry& problem_target = problems ? *problems : ProblemRegistry::global();
  const std::string where = "plugin " + quote_path(path);
  std::error_code ec;
  if (path.empty()) throw InputError(where + ": no such file");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(where + ": no such file");
  if (S_ISDIR(st.st_mode)) throw InputError(where + ": is a directory, not a shared object (use --plugin-dir for a directory of plugins)");
  if (S_ISFIFO(st.st_mode)) throw InputError(where + ": is a FIFO, not a shared object");
  if (!S_ISREG(st.st_mode)) throw InputError(where + ": is not a regular file (a device or socket?), not a shared object");
  // dlopen gets the absolute path that was checked: a bare name would make it search the
  // library path (LD_LIBRARY_PATH, the cache) and load some other file.
  const std::string file = std::filesystem::canonical(path, ec).string();
  if (ec) throw InputError(where + ": " + ec.message());
  const LoadKey key{&target, &problem_target, file};
  if (const auto it = loaded().find(key); it != loaded().end()) return it->second;
  check_shared_object(file, where);
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    std::string msg = ::dlerror();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw InputError(where + ": cannot load: " + msg);
  }
  using Entry = const gaintune_plugin_v1* (*)();
  auto entry = reinterpret_cast<Entry>(::dlsym(handle, "gaintune_plugin_entry"));
  if (!entry) {
    ::dlclose(handle);
    throw InputError(where + ": no symbol 'gaintune_plugin_entry' (not a gaintune plugin?)");
  }
  const gaintune_plugin_v1* info = entry();
  if (!info || info->abi_version != GAINTUNE_PLUGIN_ABI_VERSION) {
    const std::string got = info ? std::to_string(info->abi_version) : "none";
    ::dlclose(handle);
    throw InputError(where + ": plugin ABI version " + got + ", this gaintune supports " +
                     std::to_string(GAINTUNE_PLUGIN_ABI_VERSION) + " (rebuild the plugin against this gaintune)");
  }
  std::vector<std::string> added;
  {
    OptimizerRegistry staging;
    ProblemRegistry problem_staging;
    try {
      try {
        if (info->register_optimizers) info->register_optimizers(&staging);
        if (info->register_problems) info->register_problems(&problem_staging);
      } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
      } catch (const std::exception& e) {
        throw InputError(where + ": its registration failed: " + e.what());
      } catch (...) {
        throw InputError(where + ": its registration threw something that is not a std::exception");
      }
      for (const auto* e : staging.entries()) added.push_back(e->name);
      for (const auto* e : problem_staging.entries()) added.push_back(e->name);
      // Both checked before either is merged: a refused plugin adds nothing.
      for (const auto* e : staging.entries())
        if (const auto* mine = target.find(e->name))
          throw InputError(where + ": optimizer '" + e->name + "' is already registered (by " + mine->origin + ")");
      for (const auto* e : problem_staging.entries()) check_plugin_problem_name(e->name, file);
      for (const auto* e : problem_staging.entries())
        if (const auto* mine = problem_target.find(e->name))
          throw InputError(where + ": problem '" + e->name + "' is already registered (by " + mine->origin + ")");
      target.merge(staging, file);
      problem_target.merge(problem_staging, file);
    } catch (const InputError&) {
      // The staging registries hold functions from the library: destroy them before unloading.
      staging = OptimizerRegistry{};
      problem_staging = ProblemRegistry{};
      ::dlclose(handle);
      throw;
    }
  }
  // The handle stays open: the registered factories live in the library.
  loaded()[key] = added;
  return added;
}

std::vector<std::string> load_plugin_dir(const std::string& dir, OptimizerRegistry* optimizers, ProblemRegistry* problems) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError("plugin directory " + quote_path(dir) + ": not a directory");
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<std::string> added;
  for (const auto& f : files) {
    const auto names = load_plugin(f, optimizers, problems);
    added.insert(added.end(), names.begin(), names.end());
  }
  return added;
}

std::vector<std::string> plugin_dirs_from_env() {
  const char* env = std::getenv("GAINTUNE_PLUGIN_PATH");
  std::vector<std::string> dirs;
  if (!env) return dirs;
  for (const auto& d : split(env, ':'))
    if (!d.empty()) dirs.push_back(d);
  return dirs;
}

}  // namespace gaintune
