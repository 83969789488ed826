// The project's JSON value (nlohmann::ordered_json) and the functions that turn file, syntax and
// type problems into the project's typed errors.
//
// This header only forward-declares nlohmann's types: files that build or read values include
// <nlohmann/json.hpp> themselves (it costs seconds per translation unit).
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace rendezvous {

/// A JSON value whose object members keep insertion order (reports are read by people).
using Json = nlohmann::ordered_json;

struct Pose3;
/// {"position": [x, y, z], "quaternion_xyzw": [x, y, z, w]}: a pose in a report.
Json PoseToJson(const Pose3& T);

/// Parses JSON text; throws ParseError naming `source`, the line and the reason.
Json ParseJson(const std::string& text, const std::string& source = "<string>");
/// Reads and parses a file; throws IoError or ParseError.
Json ReadJsonFile(const std::string& path);

/// Pretty text, two-space indentation: integers print as integers, doubles with round-trip
/// precision, non-finite numbers as null, invalid UTF-8 in strings as U+FFFD.
std::string DumpJson(const Json& json);
/// Writes DumpJson(json) and a newline to `path`; throws IoError.
void WriteJsonFile(const Json& json, const std::string& path);

// Typed reading of JSON that came from a file or the network. Each throws ConfigError naming
// `where`, the path of the value (e.g. "radio.json: links[2].robots"), instead of nlohmann's
// exceptions.

/// Member `key` of `object`, or nullptr when `object` is not an object or has no such member.
const Json* JsonFind(const Json& object, const std::string& key);
/// Member `key` of the object at `where`; the error names `where.key` when it is missing.
const Json& JsonField(const Json& object, const std::string& key, const std::string& where);
/// `value` itself, checked to be an object.
const Json& JsonObject(const Json& value, const std::string& where);
/// `value` itself, checked to be an array (of `size` elements unless size is -1).
const Json& JsonArray(const Json& value, const std::string& where, int64_t size = -1);
/// A finite number.
double JsonNumber(const Json& value, const std::string& where);
/// An integer in [min, max] (a whole floating-point number counts).
int64_t JsonInteger(const Json& value, const std::string& where, int64_t min = 0,
                    int64_t max = std::numeric_limits<int64_t>::max());
bool JsonBool(const Json& value, const std::string& where);
const std::string& JsonString(const Json& value, const std::string& where);

/// Paths for the functions above: "where.key", "where[i]". A document's root is "FILE:", so
/// JsonPath("radio.json:", "links") is "radio.json: links"; an empty `where` gives "key".
std::string JsonPath(const std::string& where, const std::string& key);
std::string JsonPath(const std::string& where, size_t index);

}  // namespace rendezvous
