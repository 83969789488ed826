// Minimal JSON values for reports: build, serialise (pretty, full double precision).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rendezvous {

class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::kBool), bool_(b) {}
  Json(double d) : type_(Type::kNumber), number_(d) {}
  Json(int i) : Json(static_cast<double>(i)) {}
  Json(long i) : Json(static_cast<double>(i)) {}
  Json(long long i) : Json(static_cast<double>(i)) {}
  Json(unsigned i) : Json(static_cast<double>(i)) {}
  Json(unsigned long i) : Json(static_cast<double>(i)) {}
  Json(unsigned long long i) : Json(static_cast<double>(i)) {}
  Json(const char* s) : type_(Type::kString), string_(s) {}
  Json(std::string s) : type_(Type::kString), string_(std::move(s)) {}

  static Json Array() { Json j; j.type_ = Type::kArray; return j; }
  static Json Object() { Json j; j.type_ = Type::kObject; return j; }

  /// Object member (creates the object / member as needed). Keys keep insertion order.
  Json& operator[](const std::string& key);
  /// Appends to an array (turns null into an array).
  Json& Push(Json value);

  Type type() const { return type_; }
  /// Element count of an array or object.
  size_t size() const { return type_ == Type::kArray ? array_.size() : object_.size(); }
  /// Member of an object, or nullptr.
  const Json* Find(const std::string& key) const;
  double AsNumber() const { return number_; }
  bool AsBool() const { return bool_; }
  const std::string& AsString() const { return string_; }
  const std::vector<Json>& items() const { return array_; }
  const std::vector<std::pair<std::string, Json>>& members() const { return object_; }
  /// Pretty-printed text with two-space indentation; non-finite numbers become null.
  std::string Dump(int indent = 2) const;

 private:
  void DumpTo(std::string* out, int indent, int depth) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> array_;
  std::vector<std::pair<std::string, Json>> object_;
};

/// Parses JSON text; throws ParseError naming `source`, the line and the reason.
Json ParseJson(const std::string& text, const std::string& source = "<string>");
/// Reads and parses a file; throws IoError or ParseError.
Json ReadJsonFile(const std::string& path);

/// Writes `json.Dump()` to `path`; throws IoError.
void WriteJsonFile(const Json& json, const std::string& path);

}  // namespace rendezvous
