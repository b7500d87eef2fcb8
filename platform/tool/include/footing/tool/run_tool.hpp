// The top of every Footing program: its command line (CLI11) and the one handler that
// decides how it ends. Exit statuses, the same in every tool (docs/tools.md):
//   0  done (and --help, --version)
//   1  a runtime failure: bad input file, device or I/O error, any escaped exception
//   2  a usage error: unknown option, missing or malformed value, conflicting options
//
//   int main(int argc, char** argv) {
//     Options o;
//     return footing::tool::run_tool(argc, argv, "footing-x", "What it does.",
//         [&](CLI::App& app) { app.add_option("--in", o.in, "input file")->required(); },
//         [&] { return run(o); });
//   }
//
// Everything, defining the options included, runs inside the handler, so no tool can end
// by an uncaught exception (std::terminate, a core dump and no message).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace footing::tool {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// A usage error found after parsing (two options that exclude each other, a value out of
// range that CLI11 cannot check). Thrown from the body; run_tool prints it, exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Help as "usage: NAME [OPTIONS]" first (or the tool's own synopsis, set_usage()), then the
// description, options and footer.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() { label("Usage", "usage"); }
  void set_usage(std::string synopsis) { usage_ = std::move(synopsis); }
  std::string make_usage(const CLI::App* app, std::string name) const override {
    if (usage_.empty()) return CLI::Formatter::make_usage(app, std::move(name));
    return usage_ + "\n";
  }
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    std::stringstream out;
    out << make_usage(app, name) << '\n'
        << make_description(app) << make_positionals(app) << make_groups(app, mode)
        << make_subcommands(app, mode) << '\n'
        << make_footer(app);
    return out.str();
  }

 private:
  std::string usage_;
};

// The application with the project's help layout and the footer that states the exit
// statuses. A tool adds its options to it.
inline void configure_app(CLI::App& app) {
  app.formatter(std::make_shared<HelpFormatter>());
  app.get_formatter()->column_width(28);
  app.footer("Exit status: 0 done, 1 runtime failure (bad input, device or I/O error), 2 bad usage.");
}

// Replaces the generated "usage: NAME [OPTIONS]" line, for tools whose options combine in
// ways the generated line cannot say ("(--device PATH | --host HOST[:PORT])").
inline void set_usage(CLI::App& app, std::string synopsis) {
  auto f = std::make_shared<HelpFormatter>();
  f->set_usage(std::move(synopsis));
  f->column_width(28);
  app.formatter(std::move(f));
}

// Prints a usage error the same way for every tool and returns kExitUsage.
inline int usage_error(std::string_view name, std::string_view message) {
  std::fprintf(stderr, "%.*s: %.*s\nrun with --help for usage\n", static_cast<int>(name.size()), name.data(),
               static_cast<int>(message.size()), message.data());
  return kExitUsage;
}

// Parses argv into `app` (already defined). Returns the exit status when the program is
// done (help or version printed: 0; a usage error printed: 2), -1 when it should go on.
inline int parse_or_exit(CLI::App& app, int argc, const char* const* argv, std::string_view name) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    std::fputs((app.version() + "\n").c_str(), stdout);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    return usage_error(name, e.what());
  }
  return -1;
}

// Runs one program: define(app) adds the options, then the command line is parsed, then
// body() runs and its return value is the exit status. Every exception is caught here:
// a UsageError or CLI11 error ends with status 2, std::bad_alloc with "out of memory" and
// status 1, anything else with its message and status 1.
template <typename Define, typename Body>
int run_tool(int argc, const char* const* argv, std::string_view name, std::string description, Define&& define,
             Body&& body) noexcept {
  const auto fail = [name](std::string_view what) {
    std::fprintf(stderr, "%.*s: error: %.*s\n", static_cast<int>(name.size()), name.data(),
                 static_cast<int>(what.size()), what.data());
    return kExitFailure;
  };
  try {
    CLI::App app(std::move(description), std::string(name));
    configure_app(app);
    std::forward<Define>(define)(app);
    if (const int rc = parse_or_exit(app, argc, argv, name); rc >= 0) return rc;
    return std::forward<Body>(body)();
  } catch (const UsageError& e) {
    return usage_error(name, e.what());
  } catch (const CLI::Error& e) {
    return usage_error(name, e.what());
  } catch (const std::bad_alloc&) {
    return fail("out of memory");
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (...) {
    return fail("unknown exception");
  }
}

}  // namespace footing::tool
