#include "rendezvous/interfaces/json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/se3.h"

namespace rendezvous {

namespace {

// nlohmann's DOM builder, told to keep the byte offset and reason of the first error instead of
// throwing: its exceptions carry no line, and number overflow ("1e999") comes as out_of_range
// without any position at all.
class DomBuilder : public nlohmann::detail::json_sax_dom_parser<Json> {
 public:
  explicit DomBuilder(Json* root) : json_sax_dom_parser(*root, /*allow_exceptions=*/false) {}

  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& error) {
    failed_ = true;
    position_ = position;
    reason_ = error.what();
    return false;
  }

  bool failed() const { return failed_; }
  std::size_t position() const { return position_; }
  const std::string& reason() const { return reason_; }

 private:
  bool failed_ = false;
  std::size_t position_ = 0;
  std::string reason_;
};

// nlohmann's messages read "[json.exception.parse_error.101] parse error at line 3, column 7:
// syntax error ..."; the file and line go into ParseError, so keep what follows.
std::string Reason(const std::string& what) {
  std::string reason = what;
  if (!reason.empty() && reason.front() == '[') {
    const size_t close = reason.find("] ");
    if (close != std::string::npos) reason.erase(0, close + 2);
  }
  const std::string kPrefix = "parse error";
  if (reason.compare(0, kPrefix.size(), kPrefix) == 0) {
    const size_t colon = reason.find(": ");
    if (colon != std::string::npos) reason.erase(0, colon + 2);
  }
  return reason;
}

std::string TypeName(const Json& value) { return value.type_name(); }

}  // namespace

Json ParseJson(const std::string& text, const std::string& source) {
  Json root;
  DomBuilder builder(&root);
  Json::sax_parse(text, &builder);
  if (builder.failed()) {
    // `position` counts the characters read, the offending one included.
    const size_t end = std::min(text.size(), builder.position() > 0 ? builder.position() - 1 : 0);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
    throw ParseError(source, line, Reason(builder.reason()));
  }
  return root;
}

Json ReadJsonFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw IoError("cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ParseJson(ss.str(), path);
}

std::string DumpJson(const Json& json) {
  return json.dump(2, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

void WriteJsonFile(const Json& json, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw IoError("cannot write " + path);
  f << DumpJson(json) << "\n";
  if (!f) throw IoError("error while writing " + path);
}

const Json* JsonFind(const Json& object, const std::string& key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const Json& JsonField(const Json& object, const std::string& key, const std::string& where) {
  const Json* value = JsonFind(JsonObject(object, where), key);
  if (value == nullptr) throw ConfigError(JsonPath(where, key), "is required");
  return *value;
}

const Json& JsonObject(const Json& value, const std::string& where) {
  if (!value.is_object()) throw ConfigError(where, "expected an object, got " + TypeName(value));
  return value;
}

const Json& JsonArray(const Json& value, const std::string& where, int64_t size) {
  if (!value.is_array()) throw ConfigError(where, "expected an array, got " + TypeName(value));
  if (size >= 0 && value.size() != static_cast<size_t>(size)) {
    throw ConfigError(where, "expected " + std::to_string(size) + " elements, got " +
                                 std::to_string(value.size()));
  }
  return value;
}

double JsonNumber(const Json& value, const std::string& where) {
  if (!value.is_number()) throw ConfigError(where, "expected a number, got " + TypeName(value));
  const double d = value.get<double>();
  if (!std::isfinite(d)) throw ConfigError(where, "expected a finite number");
  return d;
}

int64_t JsonInteger(const Json& value, const std::string& where, int64_t min, int64_t max) {
  const std::string range =
      "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (value.is_number_unsigned()) {
    const uint64_t u = value.get<uint64_t>();
    if (u > static_cast<uint64_t>(max)) throw ConfigError(where, range);
    return static_cast<int64_t>(u);
  }
  int64_t i = 0;
  if (value.is_number_integer()) {
    i = value.get<int64_t>();
  } else {
    const double d = JsonNumber(value, where);
    // 2^63 is exact in a double; anything at or beyond it does not fit.
    if (d != std::floor(d) || d < -9.223372036854775808e18 || d >= 9.223372036854775808e18) {
      throw ConfigError(where, range);
    }
    i = static_cast<int64_t>(d);
  }
  if (i < min || i > max) throw ConfigError(where, range);
  return i;
}

bool JsonBool(const Json& value, const std::string& where) {
  if (!value.is_boolean())
    throw ConfigError(where, "expected true or false, got " + TypeName(value));
  return value.get<bool>();
}

const std::string& JsonString(const Json& value, const std::string& where) {
  if (!value.is_string()) throw ConfigError(where, "expected a string, got " + TypeName(value));
  return value.get_ref<const std::string&>();
}

std::string JsonPath(const std::string& where, const std::string& key) {
  if (where.empty()) return key;
  return where.back() == ':' ? where + " " + key : where + "." + key;
}

std::string JsonPath(const std::string& where, size_t index) {
  return where + "[" + std::to_string(index) + "]";
}

Json PoseToJson(const Pose3& T) {
  const Eigen::Quaterniond q = T.Quaternion();
  return Json{{"position", {T.t.x(), T.t.y(), T.t.z()}},
              {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

}  // namespace rendezvous
