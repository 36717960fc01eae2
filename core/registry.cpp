#include "core/registry.hpp"

#include <cctype>
#include <cstdio>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/goals.hpp"
#include "core/plugin_guard.hpp"

namespace gaintune {
namespace {

// Both registries are name-sorted maps; these give lookups and listings for either.
template <class Map>
const typename Map::mapped_type* find_in(const Map& map, const std::string& name) {
  const auto it = map.find(name);
  return it == map.end() ? nullptr : &it->second;
}

template <class Map>
std::vector<const typename Map::mapped_type*> values_of(const Map& map) {
  std::vector<const typename Map::mapped_type*> out;
  for (const auto& [name, e] : map) out.push_back(&e);
  return out;
}

}  // namespace

OptimizerRegistry& OptimizerRegistry::global() {
  static OptimizerRegistry registry;
  return registry;
}

void OptimizerRegistry::add(OptimizerEntry entry) {
  if (entry.name.empty() || !entry.make) throw InputError("optimizer registry: an entry needs a name and a factory");
  const auto it = entries_.find(entry.name);
  if (it != entries_.end()) {
    if (it->second.origin == entry.origin && entry.origin == "builtin") throw InputError("optimizer " + quote_text(entry.name) + " is registered twice");
    throw InputError("optimizer '" + entry.name + "' is already registered (by " + it->second.origin +
                     "); registered again by " + entry.origin);
  }
  const std::string name = entry.name;
  entries_.emplace(name, std::move(entry));
}

void OptimizerRegistry::add_composite(CompositeEntry entry) { composites_.push_back(std::move(entry)); }

const OptimizerEntry* OptimizerRegistry::find(const std::string& name) const { return find_in(entries_, name); }

std::vector<const OptimizerEntry*> OptimizerRegistry::entries() const { return values_of(entries_); }

std::unique_ptr<Optimizer> OptimizerRegistry::make(const std::string& name, const std::vector<KeyValue>& options) const {
  check_unique_keys(options, "optimizer " + name);
  std::vector<KeyValue> rest;
  std::string start;
  for (const auto& kv : options) {
    if (kv.key != "start") {
      rest.push_back(kv);
      continue;
    }
    if (kv.value.empty())
      throw InputError("optimizer " + name + ": option 'start': empty (allowed: a reference point of the problem, or its values joined by '+')");
    start = kv.value;
  }
  auto optimizer = make_without_start(name, rest);
  if (!start.empty()) optimizer->set_start(start);
  return optimizer;
}

std::unique_ptr<Optimizer> OptimizerRegistry::make_without_start(const std::string& name, const std::vector<KeyValue>& options) const {
  for (const auto& c : composites_) {
    if (name.size() > c.suffix.size() && name.ends_with(c.suffix)) {
      const std::string base_name = name.substr(0, name.size() - c.suffix.size());
      std::vector<KeyValue> base_opts, own_opts;
      for (const auto& kv : options) {
        const bool own_bare = std::any_of(c.options.begin(), c.options.end(), [&](const auto& s) { return s.name == kv.key; });
        if (kv.key.starts_with(c.option_prefix)) own_opts.push_back({kv.key.substr(c.option_prefix.size()), kv.value});
        else if (own_bare) own_opts.push_back(kv);
        else base_opts.push_back(kv);
      }
      try {
        return c.wrap(make(base_name, base_opts), own_opts);
      } catch (const InputError& e) {
        // The wrapper's option tables name it by its suffix ("optimizer +sweep", "optimizer
        // ceres"): name it as written, "cmaes+sweep".
        std::string msg = e.what();
        for (const std::string& own : {"optimizer " + c.suffix + ":", "optimizer " + c.option_prefix.substr(0, c.option_prefix.size() - 1) + ":"})
          if (msg.starts_with(own)) {
            msg = "optimizer " + name + ":" + msg.substr(own.size());
            break;
          }
        throw InputError(msg);
      }
    }
  }
  const OptimizerEntry* e = find(name);
  if (!e) {
    std::vector<std::string> names;
    for (const auto& [n, entry] : entries_)
      if (!n.starts_with("nlopt:")) names.push_back(n);
    if (std::any_of(entries_.begin(), entries_.end(), [](const auto& p) { return p.first.starts_with("nlopt:"); }))
      names.push_back("nlopt:<ALGORITHM>");
    for (const auto& c : composites_) names.push_back("<name>" + c.suffix);
    throw InputError("optimizer: unknown " + quote_text(name) + " (allowed: " + join(names) + "; see 'gaintune optimizers')");
  }
  return e->make(options);
}

std::pair<std::string, std::vector<KeyValue>> OptimizerRegistry::split_spec(const std::string& spec) {
  const auto colon = spec.rfind(':');
  if (colon != std::string::npos && (colon + 1 == spec.size() || spec.find('=', colon) != std::string::npos))
    return {spec.substr(0, colon), parse_key_value_list(spec.substr(colon + 1), "optimizer " + spec.substr(0, colon))};
  return {spec, {}};
}

std::unique_ptr<Optimizer> OptimizerRegistry::make_spec(const std::string& spec) const {
  const auto [name, options] = split_spec(spec);
  return make(name, options);
}

std::string OptimizerRegistry::origin_of(const std::string& spec) const {
  std::string name = split_spec(spec).first;
  for (const auto& c : composites_)  // "base+suffix": the base's origin
    if (name.size() > c.suffix.size() && name.ends_with(c.suffix)) name.resize(name.size() - c.suffix.size());
  const auto* e = find(name);
  return e ? e->origin : std::string();
}

void OptimizerRegistry::merge(OptimizerRegistry& other, const std::string& origin) {
  for (const auto& [name, e] : other.entries_) {
    if (const auto* mine = find(name))
      throw InputError("plugin '" + origin + "': optimizer '" + name + "' is already registered (by " + mine->origin + ")");
  }
  for (auto& [name, e] : other.entries_) {
    e.origin = origin;
    const std::string where = "plugin " + quote_path(origin) + ": optimizer " + quote_text(name);
    e.make = [make = std::move(e.make), where](const std::vector<KeyValue>& options) -> std::unique_ptr<Optimizer> {
      std::unique_ptr<Optimizer> o;
      guard_call(where, "its factory", [&] { o = make(options); });
      if (!o) throw InputError(where + ": its factory returned no optimizer (a null pointer)");
      return o;
    };
    entries_.emplace(name, std::move(e));
  }
  other.entries_.clear();
  for (auto& c : other.composites_) composites_.push_back(std::move(c));
  other.composites_.clear();
}

ProblemRegistry& ProblemRegistry::global() {
  static ProblemRegistry registry;
  return registry;
}

namespace {
const std::vector<std::string> kGoalKeys = {"require", "objectives", "reference"};
bool is_goal_key(const std::string& key) { return std::find(kGoalKeys.begin(), kGoalKeys.end(), key) != kGoalKeys.end(); }
}  // namespace

void ProblemRegistry::add(ProblemEntry entry) {
  if (!entry.make) throw InputError("problem registry: the entry " + quote_text(entry.name) + " has no factory");
  if (const auto it = entries_.find(entry.name); it != entries_.end()) {
    // A plugin's staging registry: both entries are the same plugin's (the loader names it).
    if (it->second.origin == entry.origin && entry.origin == "builtin") throw InputError("problem " + quote_text(entry.name) + " is registered twice");
    throw InputError("problem '" + entry.name + "' is already registered (by " + it->second.origin + "); registered again by " +
                     entry.origin);
  }
  if (entry.metric_goals) {
    entry.params.push_back({"require", OptionType::text, "", 0, 0, {},
                            "hard requirements on metrics, METRIC<BOUND (at most) or METRIC>BOUND (at least) joined by +; a value equal to its bound meets it (docs/multiobjective.md)"});
    entry.params.push_back({"objectives", OptionType::text, "", 0, 0, {},
                            "two or more metrics to minimise as a front, joined by + (docs/multiobjective.md)"});
    entry.params.push_back({"reference", OptionType::text, "", 0, 0, {},
                            "hypervolume reference point, one value per objective joined by + (default: 1.1 x the worst at the reference points)"});
  }
  const std::string name = entry.name;
  entries_.emplace(name, std::move(entry));
}

const ProblemEntry* ProblemRegistry::find(const std::string& name) const { return find_in(entries_, name); }


void ProblemRegistry::merge(ProblemRegistry& other, const std::string& origin) {
  for (const auto& [name, e] : other.entries_) {
    check_plugin_problem_name(name, origin);
    if (const auto* mine = find(name))
      throw InputError("plugin '" + origin + "': problem '" + name + "' is already registered (by " + mine->origin + ")");
  }
  for (auto& [name, e] : other.entries_) {
    e.origin = origin;
    e.make = guard_plugin_factory(std::move(e.make), origin, name);
    const std::string where = "plugin " + quote_path(origin) + ": problem " + quote_text(name);
    if (auto f = std::move(e.applies_to))
      e.applies_to = [f, where](const std::string& param, const std::map<std::string, std::string>& values) {
        std::string out;
        guard_call(where, "applies_to", [&] { out = f(param, values); });
        return out;
      };
    if (auto f = std::move(e.memory_estimate))
      e.memory_estimate = [f, where](const std::map<std::string, std::string>& values) {
        double out = 0.0;
        guard_call(where, "memory_estimate", [&] { out = f(values); });
        return out;
      };
    entries_.emplace(name, std::move(e));
  }
  other.entries_.clear();
}

ProblemSpecParts split_problem_spec(const std::string& spec) {
  const std::size_t skip = spec.starts_with(kPythonProblemPrefix) ? std::string(kPythonProblemPrefix).size() : 0;
  const auto colon = spec.find(':', skip);
  if (colon == std::string::npos) return {spec, "", false};
  return {spec.substr(0, colon), spec.substr(colon + 1), true};
}

std::string ProblemRegistry::origin_of(const std::string& spec) const {
  const auto* e = find(split_problem_spec(spec).family);
  return e ? e->origin : std::string();
}

std::vector<const ProblemEntry*> ProblemRegistry::entries() const { return values_of(entries_); }

namespace {

struct ParsedSpec {
  const ProblemEntry* entry;
  std::string name;
  std::vector<KeyValue> params;
};

/// A value in the canonical form of its type.
std::string canonical_value(const OptionSpec& s, const std::string& v, const std::string& where) {
  switch (s.type) {
    case OptionType::real:  // "inf" where the range is unbounded above, as OptionTable accepts it
      return std::isinf(s.upper) && v == "inf" ? v : format_exact(parse_double(v, where));
    case OptionType::integer: {
      const double d = parse_double(v, where);
      if (d != std::floor(d)) throw InputError(where + ": " + quote_text(v) + " is not an integer");
      if (std::abs(d) > 9e15) throw InputError(where + ": " + quote_text(v) + " out of range (allowed: " + s.allowed() + ")");
      return std::to_string(static_cast<long long>(d));
    }
    case OptionType::boolean: return parse_bool(v, where) ? "true" : "false";
    case OptionType::choice:
    case OptionType::text: return v;
    case OptionType::path: return v.empty() ? v : std::filesystem::absolute(v).lexically_normal().string();
  }
  return v;
}

/// Every parameter's text: the given value, else the default.
std::map<std::string, std::string> resolved_values(const ProblemEntry& e, const std::vector<KeyValue>& params) {
  std::map<std::string, std::string> values;
  for (const auto& p : e.params) values[p.name] = p.default_value;
  for (const auto& kv : params) values[kv.key] = kv.value;
  return values;
}

ParsedSpec parse_problem_spec(const std::map<std::string, ProblemEntry>& entries, const std::string& spec) {
  const auto parts = split_problem_spec(spec);
  const std::string& name = parts.family;
  const auto it = entries.find(name);
  if (it == entries.end() && name.find_first_of(",=") != std::string::npos) {
    const std::string family = name.substr(0, name.find_first_of(",="));
    throw InputError("problem " + quote_text(name) + ": the parameters follow a ':' after the name (" + family + ":key=value,..." +
                     (name.starts_with(kPythonProblemPrefix) ? "; a Python problem's after a second ':', python:NAME:key=value" : "") + ")");
  }
  if (it == entries.end() && name.starts_with(kPythonProblemPrefix))
    throw InputError("problem " + quote_text(name) + " is defined in Python: register it with gaintune.register_problem and run it from Python "
                     "(gaintune.tune, gaintune.run_suite; docs/python.md), not from the command line");
  if (it == entries.end()) {
    std::vector<std::string> names;
    for (const auto& [n, entry] : entries) names.push_back(n);
    throw InputError("problem: unknown " + quote_text(name) + " (allowed: " + join(names) + "; see 'gaintune problems')");
  }
  const ProblemEntry* e = &it->second;
  const auto params = !parts.has_params ? std::vector<KeyValue>{} : parse_key_value_list(parts.params, "problem " + name);
  check_unique_keys(params, "problem " + name);
  for (const auto& kv : params) {
    if (std::none_of(e->params.begin(), e->params.end(), [&](const auto& p) { return p.name == kv.key; })) {
      std::vector<std::string> names;
      for (const auto& p : e->params) names.push_back(p.name);
      throw InputError("problem " + name + ": unknown parameter " + quote_text(kv.key) + " (allowed: " + (names.empty() ? std::string("none") : join(names)) + ")");
    }
  }
  if (e->applies_to) {
    // A parameter the variant ignores is refused unless it holds its default: canonical specs
    // of earlier versions listed every parameter, and the run directories they wrote must still
    // be reported and rerun.
    const auto values = resolved_values(*e, params);
    for (const auto& kv : params) {
      const std::string where = e->applies_to(kv.key, values);
      if (where.empty()) continue;
      const auto spec = std::find_if(e->params.begin(), e->params.end(), [&](const auto& p) { return p.name == kv.key; });
      const std::string what = "problem " + name + ": option '" + kv.key + "'";
      if (canonical_value(*spec, kv.value, what) != canonical_value(*spec, spec->default_value, what))
        throw InputError("problem " + name + ": parameter " + quote_text(kv.key) + " does not apply here (it applies to " +
                         where + "); leave it out");
    }
  }
  return {e, name, params};
}

/// The requirements and objectives a spec gives (problems with metric_goals).
MetricGoals goals_of(const ParsedSpec& parsed) {
  const auto values = resolved_values(*parsed.entry, parsed.params);
  return parse_metric_goals(values.at("require"), values.at("objectives"), values.at("reference"), "problem " + parsed.name);
}

/// "NAME:every=parameter,..." of a parsed spec (see ProblemRegistry::canonical).
std::string canonical_of(const ParsedSpec& parsed) {
  std::string out = parsed.name;
  bool first = true;
  const auto values = resolved_values(*parsed.entry, parsed.params);
  for (const auto& p : parsed.entry->params) {
    if (parsed.entry->applies_to && !parsed.entry->applies_to(p.name, values).empty()) continue;
    if (parsed.entry->metric_goals && is_goal_key(p.name)) continue;  // appended below, when given
    std::string value = p.default_value;
    for (const auto& kv : parsed.params)
      if (kv.key == p.name) value = kv.value;
    if (p.type == OptionType::path && value.empty()) continue;  // no file: left out
    out += (first ? ":" : ",") + p.name + "=" + canonical_value(p, value, "problem " + parsed.name + ": option '" + p.name + "'");
    first = false;
  }
  if (parsed.entry->metric_goals)
    for (const auto& [key, text] : canonical_goal_keys(goals_of(parsed))) {
      out += (first ? ":" : ",") + key + "=" + text;
      first = false;
    }
  return out;
}

}  // namespace

std::unique_ptr<Problem> ProblemRegistry::make(const std::string& spec, double max_memory_bytes) const {
  const auto parsed = parse_problem_spec(entries_, spec);
  if (parsed.entry->memory_estimate) {
    const double bytes = parsed.entry->memory_estimate(resolved_values(*parsed.entry, parsed.params));
    if (bytes > max_memory_bytes) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "needs about %.0f MiB (estimate), over the limit of %.0f MiB", bytes / 1048576.0,
                    max_memory_bytes / 1048576.0);
      throw InputError("problem " + parsed.name + ": " + buf + " (lower its size, e.g. scenarios or horizon, or raise --max-memory)");
    }
  }
  std::unique_ptr<Problem> problem;
  if (parsed.entry->metric_goals) {
    std::vector<KeyValue> own;
    for (const auto& kv : parsed.params)
      if (!is_goal_key(kv.key)) own.push_back(kv);
    const MetricGoals goals = goals_of(parsed);  // checked before the problem is built
    problem = with_metric_goals(parsed.entry->make(own), goals);
  } else {
    problem = parsed.entry->make(parsed.params);
  }
  problem->set_spec(canonical_of(parsed));
  return problem;
}

std::string ProblemRegistry::canonical(const std::string& spec) const { return canonical_of(parse_problem_spec(entries_, spec)); }

std::vector<std::string> ProblemRegistry::input_files(const std::string& spec) const {
  const auto parsed = parse_problem_spec(entries_, spec);
  std::vector<std::string> files;
  for (const auto& p : parsed.entry->params) {
    if (p.type != OptionType::path) continue;
    for (const auto& kv : parsed.params)
      if (kv.key == p.name && !kv.value.empty()) files.push_back(canonical_value(p, kv.value, "problem " + parsed.name));
  }
  return files;
}

std::string ProblemRegistry::with_paths_from(const std::string& spec, const std::string& base_dir) const {
  const auto parsed = parse_problem_spec(entries_, spec);
  std::string out = parsed.name;
  bool first = true;
  for (const auto& kv : parsed.params) {
    std::string value = kv.value;
    const auto it = std::find_if(parsed.entry->params.begin(), parsed.entry->params.end(), [&](const auto& p) { return p.name == kv.key; });
    if (it != parsed.entry->params.end() && it->type == OptionType::path && !value.empty() && std::filesystem::path(value).is_relative())
      value = (std::filesystem::path(base_dir) / value).lexically_normal().string();
    out += (first ? ":" : ",") + kv.key + "=" + value;
    first = false;
  }
  return out;
}

std::string spec_difference(const std::string& here, const std::string& there) {
  if (here == there) return "";
  auto pieces = [](const std::string& spec) {
    const auto parts = split_problem_spec(spec);
    std::vector<std::pair<std::string, std::string>> kvs;
    if (parts.has_params)
      for (const auto& item : split(parts.params, ',')) {
        const auto eq = item.find('=');
        kvs.emplace_back(item.substr(0, eq), eq == std::string::npos ? "" : item.substr(eq + 1));
      }
    return std::make_pair(parts.family, kvs);
  };
  const auto [name_a, a] = pieces(here);
  const auto [name_b, b] = pieces(there);
  if (name_a != name_b) return "problem " + quote_text(name_a) + " here, " + quote_text(name_b) + " there";
  auto find = [](const auto& kvs, const std::string& key) -> const std::string* {
    for (const auto& [k, v] : kvs)
      if (k == key) return &v;
    return nullptr;
  };
  for (const auto& [k, v] : a) {
    const std::string* other = find(b, k);
    if (!other) return "parameter " + quote_text(k) + " is " + quote_text<200>(v) + " here, not given there";
    if (*other != v) return "parameter " + quote_text(k) + " is " + quote_text<200>(v) + " here, " + quote_text<200>(*other) + " there";
  }
  for (const auto& [k, v] : b)
    if (!find(a, k)) return "parameter " + quote_text(k) + " is not given here, " + quote_text<200>(v) + " there";
  return "the same parameters in another order";
}

}  // namespace gaintune

#include "core/build_info.hpp"

namespace gaintune {
std::map<std::string, std::string>& build_components() {
  static std::map<std::string, std::string> components;
  return components;
}
}  // namespace gaintune
