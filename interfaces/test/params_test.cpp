#include "rendezvous/interfaces/params.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"

namespace rendezvous {
namespace {

const char* kYaml = R"(optimizer:
  sor_gamma: 1.5
  flagged_init: false
  order: [2, 0, 1]
radio:
  bytes_per_second: lots
)";

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, ReadsTypedValuesWithDefaults) {
  const ParamNode p = ParamNode::Parse(kYaml, "exp.yaml");
  const ParamNode opt = p.Section("optimizer");
  EXPECT_DOUBLE_EQ(opt.GetDouble("sor_gamma", 1.0), 1.5);
  EXPECT_FALSE(opt.GetBool("flagged_init", true));
  EXPECT_EQ(opt.GetIntList("order", {}), (std::vector<long>{2, 0, 1}));
  EXPECT_EQ(opt.GetInt("max_iterations", 1000), 1000);
  EXPECT_TRUE(p.Section("missing").IsEmpty());
}

TEST(Params, WrongTypeNamesFileLineAndField) {
  const ParamNode p = ParamNode::Parse(kYaml, "exp.yaml");
  const std::string m = MessageOf([&] { p.Section("radio").GetDouble("bytes_per_second", 0); });
  EXPECT_NE(m.find("exp.yaml:6"), std::string::npos) << m;
  EXPECT_NE(m.find("radio.bytes_per_second"), std::string::npos) << m;
  EXPECT_NE(m.find("lots"), std::string::npos) << m;
}

TEST(Params, DoubleListsAreCheckedPerElement) {
  const ParamNode p =
      ParamNode::Parse("a: [1, 2.5, -3]\nb: [1, x]\nc: [1, .nan]\nd: 4\n", "l.yaml");
  EXPECT_EQ(p.GetDoubleList("a", {}), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(p.GetDoubleList("missing", {7}), (std::vector<double>{7}));
  EXPECT_NE(MessageOf([&] { p.GetDoubleList("b", {}); }).find("l.yaml:2: b[1]"), std::string::npos);
  EXPECT_NE(MessageOf([&] { p.GetDoubleList("c", {}); }).find("l.yaml:3: c[1]"), std::string::npos);
  EXPECT_NE(MessageOf([&] { p.GetDoubleList("c", {}); }).find("must be finite"), std::string::npos);
  EXPECT_NE(MessageOf([&] { p.GetDoubleList("d", {}); }).find("list of numbers"),
            std::string::npos);
}

TEST(Params, UnknownKeyIsNamed) {
  const ParamNode p = ParamNode::Parse(kYaml, "exp.yaml");
  const std::string m = MessageOf([&] {
    p.Section("optimizer").RequireOnlyKeys({"sor_gamma", "order"});
  });
  EXPECT_NE(m.find("optimizer.flagged_init"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

// Found by fuzzing (test/fuzz/regressions/params/non_scalar_key.yaml): a list as a key made
// RequireOnlyKeys throw yaml-cpp's bad conversion instead of a ConfigError.
TEST(Params, NonScalarKeyIsAConfigErrorNamingLineAndSection) {
  const ParamNode p = ParamNode::Parse("radio:\n  loss: 0.1\n  [a, b]: 2\n", "exp.yaml");
  const std::string m = MessageOf([&] { p.Section("radio").RequireOnlyKeys({"loss"}); });
  EXPECT_NE(m.find("exp.yaml:3: radio"), std::string::npos) << m;
  EXPECT_NE(m.find("a key must be a name"), std::string::npos) << m;
}

TEST(Params, MissingRequiredFieldIsNamed) {
  const ParamNode p = ParamNode::Parse(kYaml, "exp.yaml");
  const std::string m = MessageOf([&] { p.Section("optimizer").RequireString("graph"); });
  EXPECT_NE(m.find("optimizer.graph"), std::string::npos) << m;
  EXPECT_NE(m.find("required"), std::string::npos) << m;
}

TEST(Params, MalformedYamlNamesTheLine) {
  const std::string m = MessageOf([] { ParamNode::Parse("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("invalid YAML"), std::string::npos) << m;
}

TEST(Params, MissingFileIsAnIoError) {
  EXPECT_THROW(ParamNode::LoadFile("/nonexistent/params.yaml"), IoError);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {
TEST(Params, ToYamlRoundTrips) {
  const ParamNode n = ParamNode::Parse("a:\n  x: 1.5\n  list: [1, 2]\n  sub: {name: chair}\n");
  const ParamNode back = ParamNode::Parse("a: " + n.Section("a").ToYaml());
  EXPECT_DOUBLE_EQ(back.Section("a").GetDouble("x", 0), 1.5);
  EXPECT_EQ(back.Section("a").GetIntList("list", {}), (std::vector<long>{1, 2}));
  EXPECT_EQ(back.Section("a").Section("sub").GetString("name", ""), "chair");
  EXPECT_EQ(n.Section("missing").ToYaml(), "{}");
}
}  // namespace
}  // namespace rendezvous
