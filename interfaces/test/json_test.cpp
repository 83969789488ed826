#include "rendezvous/interfaces/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {
namespace {

// The ParseError a call throws, or a failed test when it throws nothing or something else.
template <typename F>
ParseError ParseErrorOf(F f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError";
  return ParseError("", 0, "");
}

template <typename F>
ConfigError ConfigErrorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "");
}

TEST(Json, RoundTripsThroughText) {
  Json j;
  j["name"] = "a \"quoted\" name";
  j["value"] = 1.25;
  j["list"].push_back(1);
  j["list"].push_back(false);
  j["nested"]["x"] = nullptr;
  const Json back = ParseJson(DumpJson(j), "t.json");
  EXPECT_EQ(back, j);
  EXPECT_EQ(DumpJson(back), DumpJson(j));
}

TEST(Json, MembersKeepInsertionOrder) {
  Json j;
  j["zeta"] = 1;
  j["alpha"] = 2;
  j["mid"] = 3;
  EXPECT_EQ(DumpJson(j), "{\n  \"zeta\": 1,\n  \"alpha\": 2,\n  \"mid\": 3\n}");
}

TEST(Json, MalformedTextNamesSourceAndLine) {
  const ParseError e = ParseErrorOf([] { ParseJson("{\n  \"a\": 1,\n  \"b\" 2\n}", "r.json"); });
  EXPECT_EQ(e.file(), "r.json");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("r.json:3: "), std::string::npos) << e.what();
  EXPECT_EQ(e.reason().find("[json.exception"), std::string::npos) << e.reason();
}

TEST(Json, ErrorAtTheEndOfALineNamesThatLine) {
  // The missing value of "b" is noticed at the '}' on line 5.
  EXPECT_EQ(
      ParseErrorOf([] { ParseJson("{\n  \"a\": [1,\n   2],\n  \"b\":\n}", "s.json"); }).line(), 5);
  EXPECT_EQ(ParseErrorOf([] { ParseJson("{\n  \"a\": 1,\n", "t.json"); }).line(), 3);
  EXPECT_EQ(ParseErrorOf([] { ParseJson("[1, 2]\n\n  x", "u.json"); }).line(), 3);
}

TEST(Json, NumberOverflowIsAParseErrorWithLine) {
  const ParseError e = ParseErrorOf([] { ParseJson("{\n\"a\": 1,\n\"b\": 1e999\n}", "big.json"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(e.reason().find("1e999"), std::string::npos) << e.reason();
}

TEST(Json, MissingFileIsAnIoError) {
  EXPECT_THROW(ReadJsonFile("/nonexistent/report.json"), IoError);
  EXPECT_THROW(WriteJsonFile(Json::object(), "/nonexistent/dir/report.json"), IoError);
}

TEST(Json, ReadsWhatItWrites) {
  const std::string path = testing::TempDir() + "/json_test.json";
  Json j;
  j["count"] = 3;
  WriteJsonFile(j, path);
  EXPECT_EQ(ReadJsonFile(path), j);
  std::ofstream(path) << "{\n\n  \"count\": 3,\n}\n";
  const ParseError e = ParseErrorOf([&] { ReadJsonFile(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 4);
  std::remove(path.c_str());
}

TEST(Json, IntegersDoublesAndNonFiniteNumbersPrint) {
  Json j;
  j["count"] = 3;
  j["bytes"] = uint64_t{12345678901234};
  j["negative"] = -7;
  j["whole_double"] = 2.0;
  j["third"] = 1.0 / 3.0;
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(DumpJson(j),
            "{\n  \"count\": 3,\n  \"bytes\": 12345678901234,\n  \"negative\": -7,\n"
            "  \"whole_double\": 2.0,\n  \"third\": 0.3333333333333333,\n  \"nan\": null,\n"
            "  \"inf\": null\n}");
  // Full precision: the printed double reads back to the same bits.
  EXPECT_EQ(ParseJson(DumpJson(j))["third"].get<double>(), 1.0 / 3.0);
}

TEST(Json, InvalidUtf8IsReplacedNotThrown) {
  Json j = std::string("caf\xe9");
  EXPECT_EQ(DumpJson(j), "\"caf\xef\xbf\xbd\"");
}

TEST(Json, TypeMismatchNamesTheField) {
  const Json j = ParseJson(R"({"links": [{"robots": [0, "one"], "start_s": "soon"}]})");
  EXPECT_EQ(ConfigErrorOf([&] { JsonField(j, "tracks", "radio.json:"); }).field(),
            "radio.json: tracks");
  const Json& link = JsonArray(JsonField(j, "links", "radio.json:"), "radio.json: links")[0];
  const ConfigError s = ConfigErrorOf(
      [&] { JsonNumber(JsonField(link, "start_s", "links[0]"), "links[0].start_s"); });
  EXPECT_EQ(s.field(), "links[0].start_s");
  EXPECT_NE(std::string(s.what()).find("expected a number, got string"), std::string::npos)
      << s.what();
  const Json& robots = JsonArray(JsonField(link, "robots", "links[0]"), "links[0].robots", 2);
  EXPECT_EQ(JsonInteger(robots[0], "links[0].robots[0]"), 0);
  EXPECT_EQ(ConfigErrorOf([&] { JsonInteger(robots[1], "links[0].robots[1]"); }).field(),
            "links[0].robots[1]");
  EXPECT_EQ(ConfigErrorOf([&] { JsonField(link, "end_s", "links[0]"); }).field(), "links[0].end_s");
  EXPECT_EQ(ConfigErrorOf([&] { JsonArray(robots, "links[0].robots", 3); }).field(),
            "links[0].robots");
  EXPECT_EQ(ConfigErrorOf([&] { JsonField(robots, "x", "links[0].robots"); }).field(),
            "links[0].robots");
  EXPECT_EQ(ConfigErrorOf([&] { JsonString(robots[0], "r"); }).field(), "r");
  EXPECT_EQ(ConfigErrorOf([&] { JsonBool(robots[0], "b"); }).field(), "b");
}

TEST(Json, IntegersAreCheckedForRange) {
  const Json j = ParseJson(R"([-1, 2.0, 2.5, 18446744073709551615, 7])");
  EXPECT_THROW(JsonInteger(j[0], "a[0]"), ConfigError);  // below the default minimum 0
  EXPECT_EQ(JsonInteger(j[0], "a[0]", -5, 5), -1);
  EXPECT_EQ(JsonInteger(j[1], "a[1]"), 2);
  EXPECT_THROW(JsonInteger(j[2], "a[2]"), ConfigError);
  EXPECT_THROW(JsonInteger(j[3], "a[3]"), ConfigError);
  EXPECT_THROW(JsonInteger(j[4], "a[4]", 0, 6), ConfigError);
  EXPECT_EQ(JsonFind(j, "x"), nullptr);  // not an object
}

}  // namespace
}  // namespace rendezvous
