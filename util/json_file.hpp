#pragma once
// A JSON document from a file the user names, read strictly.
#include <nlohmann/json.hpp>
#include <string>

namespace gaintune {

/// The JSON document in the file `path` (read_text_file names `flag` if it cannot be read);
/// InputError "WHERE: not JSON (...)" if it does not parse, and for what cannot be represented as
/// read: a key given twice in one object, a number outside a double's range.
nlohmann::json read_json_file(const std::string& path, const std::string& flag, const std::string& where);

}  // namespace gaintune
