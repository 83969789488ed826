// Command lines of the rendezvous executables on CLI11: one help layout, exit codes and checks.
// CLI11 is heavy to compile: include this only from files that hold a main or a subcommand.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <utility>

namespace rendezvous::cli {

/// Help as the executables print it: a top-level program's description, "usage: USAGE", the
/// paragraphs ABOUT, CLI11's list of arguments and options, the footer. A subcommand's
/// description is its line in the parent's list of commands and is not repeated.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter(std::string usage, std::string about)
      : usage_(std::move(usage)), about_(std::move(about)) {}

  std::string make_description(const CLI::App* app) const override {
    if (app->get_parent() != nullptr || app->get_description().empty()) return "";
    return app->get_description() + "\n\n";
  }
  std::string make_usage(const CLI::App*, std::string) const override {
    return "usage: " + usage_ + "\n" + (about_.empty() ? "" : "\n" + about_ + "\n");
  }

 private:
  std::string usage_;
  std::string about_;
};

/// Sets up `app` the house way: the help above, `-h,--help` as "this text", `footer` (exit
/// codes, examples) last, and the last of a repeated option wins.
inline void Describe(CLI::App* app, const std::string& usage, const std::string& about = "",
                     const std::string& footer = "") {
  app->formatter(std::make_shared<HelpFormatter>(usage, about));
  app->set_help_flag("-h,--help", "this text");
  app->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  if (!footer.empty()) app->footer(footer);
}

/// Parses the command line into `app`. Returns nothing when the program should go on, else its
/// exit code: 0 after --help (printed on stdout), 2 after a usage error (on stderr, prefixed by
/// the program and subcommand; CLI11's message names the flag or value at fault).
inline std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::string name = app.get_name();
    for (const CLI::App* sub = &app; !sub->get_subcommands().empty();) {
      sub = sub->get_subcommands().front();
      name += " " + sub->get_name();
    }
    std::cerr << name << ": " << e.what() << " (see --help)\n";
    return 2;
  }
}

/// Accepts only values that read as a finite number (not nan or inf).
inline const CLI::Validator kFinite(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v)) {
        return "expects a finite number, got '" + text + "'";
      }
      return "";
    },
    "", "FINITE");

}  // namespace rendezvous::cli
