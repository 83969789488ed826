#include "rendezvous/interfaces/command_line.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace rendezvous::cli {
namespace {

// A program with one subcommand, run on `args` (without the program name); returns Parse's
// result and what went to stdout and stderr.
struct Outcome {
  std::optional<int> code;
  std::string out;
  std::string err;
  double tolerance = 0.1;
  long count = 3;
};

Outcome RunOn(std::vector<std::string> args) {
  Outcome o;
  CLI::App app("tool: does things", "tool");
  Describe(&app, "tool COMMAND [options]", "", "Exit codes: 0 success, 2 usage.");
  app.require_subcommand(1);
  CLI::App* sub = app.add_subcommand("go", "go somewhere");
  Describe(sub, "tool go INPUT [options]", "Goes to INPUT.");
  static std::string input;
  sub->add_option("INPUT", input, "where")->required();
  sub->add_option("--tolerance", o.tolerance, "stop below T (default 0.1)")
      ->option_text("T")
      ->check(kFinite);
  sub->add_option("--count", o.count, "how many (default 3)")->option_text("N");
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  o.code = Parse(app, static_cast<int>(argv.size()), argv.data());
  o.out = testing::internal::GetCapturedStdout();
  o.err = testing::internal::GetCapturedStderr();
  return o;
}

TEST(CommandLine, ParsesValuesAndGoesOn) {
  const Outcome o = RunOn({"go", "here", "--tolerance", "0.5", "--count=7"});
  EXPECT_FALSE(o.code.has_value());
  EXPECT_DOUBLE_EQ(o.tolerance, 0.5);
  EXPECT_EQ(o.count, 7);
}

TEST(CommandLine, LastOfARepeatedOptionWins) {
  const Outcome o = RunOn({"go", "here", "--count", "1", "--count", "2"});
  EXPECT_FALSE(o.code.has_value());
  EXPECT_EQ(o.count, 2);
}

TEST(CommandLine, HelpShowsUsageAboutOptionsAndFooter) {
  const Outcome top = RunOn({"--help"});
  ASSERT_EQ(top.code, 0);
  EXPECT_EQ(top.out.rfind("tool: does things\n\nusage: tool COMMAND [options]\n", 0), 0u)
      << top.out;
  EXPECT_NE(top.out.find("go somewhere"), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("Exit codes: 0 success, 2 usage."), std::string::npos) << top.out;
  const Outcome sub = RunOn({"go", "--help"});
  ASSERT_EQ(sub.code, 0);
  EXPECT_EQ(sub.out.rfind("usage: tool go INPUT [options]\n\nGoes to INPUT.\n", 0), 0u) << sub.out;
  EXPECT_NE(sub.out.find("--tolerance T"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("stop below T (default 0.1)"), std::string::npos) << sub.out;
}

TEST(CommandLine, UnknownFlagExits2NamingCommandAndFlag) {
  const Outcome o = RunOn({"go", "here", "--bogus"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("tool go: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("--bogus"), std::string::npos) << o.err;
}

TEST(CommandLine, MissingPositionalExits2) {
  const Outcome o = RunOn({"go"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("INPUT"), std::string::npos) << o.err;
}

TEST(CommandLine, NonNumberExits2NamingFlag) {
  const Outcome o = RunOn({"go", "here", "--count", "many"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--count"), std::string::npos) << o.err;
}

TEST(CommandLine, NotFiniteIsRejected) {
  for (const char* bad : {"nan", "inf", "1x", ""}) {
    const Outcome o = RunOn({"go", "here", "--tolerance", bad});
    EXPECT_EQ(o.code, 2) << bad;
    EXPECT_NE(o.err.find("--tolerance"), std::string::npos) << bad << ": " << o.err;
  }
}

}  // namespace
}  // namespace rendezvous::cli
