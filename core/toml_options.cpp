#include "core/toml_options.hpp"

#include <toml++/toml.h>

#include "core/error.hpp"

namespace gaintune {
namespace {

void flatten(const toml::table& table, const std::string& prefix, const std::string& where, std::vector<KeyValue>& out) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    const auto line = std::to_string(node.source().begin.line);
    if (const auto* sub = node.as_table()) {
      flatten(*sub, name + ".", where, out);
    } else if (const auto* v = node.as_integer()) {
      out.push_back({name, std::to_string(v->get())});
    } else if (const auto* v = node.as_floating_point()) {
      out.push_back({name, format_exact(v->get())});
    } else if (const auto* v = node.as_boolean()) {
      out.push_back({name, v->get() ? "true" : "false"});
    } else if (const auto* v = node.as_string()) {
      out.push_back({name, v->get()});
    } else {
      throw InputError(where + ":" + line + ": key '" + name + "': expected a number, boolean or string");
    }
  }
}

}  // namespace

std::vector<KeyValue> options_from_toml(std::string_view text, const std::string& where) {
  toml::table table;
  try {
    table = toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    std::string msg(e.description());
    for (auto& ch : msg)
      if (ch == '\n') ch = ' ';
    throw InputError(where + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                     ": " + msg);
  }
  std::vector<KeyValue> out;
  flatten(table, "", where, out);
  return out;
}

}  // namespace gaintune
