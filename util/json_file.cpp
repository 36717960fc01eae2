#include "util/json_file.hpp"

#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "util/files.hpp"

namespace gaintune {

nlohmann::json read_json_file(const std::string& path, const std::string& flag, const std::string& where) {
  const std::string text = read_text_file(path, flag);
  // JSON that cannot be represented as we would read it is refused, never reinterpreted: a key
  // given twice in one object (the library would keep the last silently) and numbers outside a
  // double's range (1e400). The parser's callback sees every key in document order.
  std::vector<std::set<std::string>> keys;  // one set per open object
  std::string last_key;
  const auto callback = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start) keys.emplace_back();
    else if (event == E::object_end && !keys.empty()) keys.pop_back();
    else if (event == E::key) {
      last_key = parsed.get<std::string>();
      if (!keys.empty() && !keys.back().insert(last_key).second)
        throw InputError(where + ": key " + quote_text(last_key) + " is given twice in one object (give each key once)");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, callback);
  } catch (const nlohmann::json::out_of_range& e) {
    throw InputError(where + (last_key.empty() ? std::string() : ": key " + quote_text(last_key)) +
                     ": a number outside the range of a double (" + std::string(e.what()).substr(0, 120) + ")");
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(where + ": not JSON (" + std::string(e.what()).substr(0, 120) + ")");
  }
}

}  // namespace gaintune
