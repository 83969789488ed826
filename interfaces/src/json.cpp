#include "rendezvous/interfaces/json.h"

#include <cmath>
#include <cstdio>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {

Json& Json::operator[](const std::string& key) {
  if (type_ == Type::kNull) type_ = Type::kObject;
  for (auto& [k, v] : object_) {
    if (k == key) return v;
  }
  object_.emplace_back(key, Json());
  return object_.back().second;
}

const Json* Json::Find(const std::string& key) const {
  for (const auto& [k, v] : object_) {
    if (k == key) return &v;
  }
  return nullptr;
}

Json& Json::Push(Json value) {
  if (type_ == Type::kNull) type_ = Type::kArray;
  array_.push_back(std::move(value));
  return array_.back();
}

namespace {
void Escape(const std::string& s, std::string* out) {
  out->push_back('"');
  for (char c : s) {
    switch (c) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\t':
        *out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          *out += buf;
        } else {
          out->push_back(c);
        }
    }
  }
  out->push_back('"');
}
}  // namespace

void Json::DumpTo(std::string* out, int indent, int depth) const {
  const std::string pad(static_cast<size_t>(indent * (depth + 1)), ' ');
  const std::string end_pad(static_cast<size_t>(indent * depth), ' ');
  const char* nl = indent > 0 ? "\n" : "";
  switch (type_) {
    case Type::kNull:
      *out += "null";
      break;
    case Type::kBool:
      *out += bool_ ? "true" : "false";
      break;
    case Type::kNumber: {
      if (!std::isfinite(number_)) {
        *out += "null";
      } else if (number_ == std::floor(number_) && std::abs(number_) < 1e15) {
        *out += std::to_string(static_cast<long long>(number_));
      } else {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.17g", number_);
        *out += buf;
      }
      break;
    }
    case Type::kString:
      Escape(string_, out);
      break;
    case Type::kArray:
      if (array_.empty()) {
        *out += "[]";
        break;
      }
      *out += "[";
      *out += nl;
      for (size_t i = 0; i < array_.size(); ++i) {
        *out += pad;
        array_[i].DumpTo(out, indent, depth + 1);
        if (i + 1 < array_.size()) *out += ",";
        *out += nl;
      }
      *out += end_pad + "]";
      break;
    case Type::kObject:
      if (object_.empty()) {
        *out += "{}";
        break;
      }
      *out += "{";
      *out += nl;
      for (size_t i = 0; i < object_.size(); ++i) {
        *out += pad;
        Escape(object_[i].first, out);
        *out += indent > 0 ? ": " : ":";
        object_[i].second.DumpTo(out, indent, depth + 1);
        if (i + 1 < object_.size()) *out += ",";
        *out += nl;
      }
      *out += end_pad + "}";
      break;
  }
}

std::string Json::Dump(int indent) const {
  std::string out;
  DumpTo(&out, indent, 0);
  return out;
}

namespace {

class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  Json ParseDocument() {
    Json v = ParseValue(0);
    SkipSpace();
    if (pos_ != s_.size()) Fail("trailing characters after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    int line = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i) line += s_[i] == '\n';
    throw ParseError(source_, line, why);
  }
  void SkipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Consume(char c) {
    SkipSpace();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  Json ParseValue(int depth) {
    if (depth > 64) Fail("nesting deeper than 64");
    SkipSpace();
    if (pos_ >= s_.size()) Fail("unexpected end of input");
    const char c = s_[pos_];
    if (c == '{') return ParseObject(depth);
    if (c == '[') return ParseArray(depth);
    if (c == '"') return Json(ParseString());
    if (s_.compare(pos_, 4, "true") == 0) { pos_ += 4; return Json(true); }
    if (s_.compare(pos_, 5, "false") == 0) { pos_ += 5; return Json(false); }
    if (s_.compare(pos_, 4, "null") == 0) { pos_ += 4; return Json(); }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) Fail(std::string("unexpected character '") + c + "'");
    pos_ += static_cast<size_t>(end - begin);
    return Json(v);
  }
  std::string ParseString() {
    ++pos_;  // opening quote
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      char c = s_[pos_++];
      if (c == '\\') {
        if (pos_ >= s_.size()) break;
        const char e = s_[pos_++];
        switch (e) {
          case 'n': out.push_back('\n'); break;
          case 't': out.push_back('\t'); break;
          case 'r': out.push_back('\r'); break;
          case 'b': out.push_back('\b'); break;
          case 'f': out.push_back('\f'); break;
          case 'u': {
            if (pos_ + 4 > s_.size()) Fail("short \\u escape");
            const unsigned code = std::stoul(s_.substr(pos_, 4), nullptr, 16);
            pos_ += 4;
            out.push_back(code < 0x80 ? static_cast<char>(code) : '?');
            break;
          }
          default: out.push_back(e);
        }
      } else {
        out.push_back(c);
      }
    }
    if (pos_ >= s_.size()) Fail("unterminated string");
    ++pos_;
    return out;
  }
  Json ParseArray(int depth) {
    ++pos_;
    Json a = Json::Array();
    if (Consume(']')) return a;
    do {
      a.Push(ParseValue(depth + 1));
    } while (Consume(','));
    if (!Consume(']')) Fail("expected ',' or ']' in array");
    return a;
  }
  Json ParseObject(int depth) {
    ++pos_;
    Json o = Json::Object();
    if (Consume('}')) return o;
    do {
      SkipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '"') Fail("expected a string key");
      const std::string key = ParseString();
      if (!Consume(':')) Fail("expected ':' after key \"" + key + "\"");
      o[key] = ParseValue(depth + 1);
    } while (Consume(','));
    if (!Consume('}')) Fail("expected ',' or '}' in object");
    return o;
  }

  const std::string& s_;
  std::string source_;
  size_t pos_ = 0;
};

}  // namespace

Json ParseJson(const std::string& text, const std::string& source) {
  return JsonParser(text, source).ParseDocument();
}

Json ReadJsonFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw IoError("cannot open " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ParseJson(ss.str(), path);
}

void WriteJsonFile(const Json& json, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw IoError("cannot write " + path);
  f << json.Dump() << "\n";
  if (!f) throw IoError("error while writing " + path);
}

}  // namespace rendezvous
