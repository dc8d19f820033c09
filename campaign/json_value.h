// a small strict JSON reader (RFC 8259): one value per text, no comments,
// no trailing commas, no duplicate keys, no raw control characters in
// strings. errors name the text's name, line and column.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cablesim::campaign {

struct JsonValue {
  enum class Type { null, boolean, number, string, array, object };
  Type type = Type::null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonValue> items;      // array elements, or object values
  std::vector<std::string> keys;     // object keys, in text order (items[i] is keys[i]'s value)

  // an object's member, or nullptr (also when this is not an object)
  const JsonValue* find(const std::string& key) const;
};

// throws std::runtime_error("NAME:LINE:COLUMN: what")
JsonValue parse_json(const std::string& text, const std::string& name);
JsonValue read_json_file(const std::string& path);

// every number and boolean leaf under v by its path ("a.b", "a.list[2]");
// booleans become 1 or 0, null becomes NaN; strings are skipped
void flatten_numbers(const JsonValue& v, const std::string& prefix, std::map<std::string, double>& out);

}  // namespace cablesim::campaign
