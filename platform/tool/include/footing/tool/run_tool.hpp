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

// g++ 12 at -O2 reports a "potential null pointer dereference" inside CLI11's inlined
// std::vector<std::string> growth (a false positive); not ours to fix, so not reported.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

// Fills `text` into lines of at most `width` columns, each continuation line indented by
// `indent` spaces. A '\n' in the text starts a new line; a line that begins with a space
// is preformatted and kept as it is.
inline std::string wrap_text(std::string_view text, std::size_t indent, std::size_t first_column,
                             std::size_t width = 80) {
  std::string out;
  std::size_t column = first_column;
  bool first_line = true;
  while (true) {
    const std::size_t eol = text.find('\n');
    const std::string_view line = text.substr(0, eol);
    if (!first_line) {
      out += '\n';
      out.append(indent, ' ');
      column = indent;
    }
    if (!line.empty() && line.front() == ' ') {
      out += line;
    } else {
      std::size_t pos = 0;
      bool line_start = true;
      while (pos < line.size()) {
        const std::size_t end = std::min(line.find(' ', pos), line.size());
        const std::string_view word = line.substr(pos, end - pos);
        if (!word.empty()) {
          if (!line_start && column + 1 + word.size() > width) {
            out += '\n';
            out.append(indent, ' ');
            column = indent;
            line_start = true;
          }
          if (!line_start) {
            out += ' ';
            ++column;
          }
          out += word;
          column += word.size();
          line_start = false;
        }
        pos = end + 1;
      }
    }
    first_line = false;
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 1);
  }
  return out;
}

// Help as "usage: NAME [OPTIONS]" first (or the tool's own synopsis, set_usage()), then the
// description, options and footer, filled to 80 columns.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() {
    label("Usage", "usage");
    column_width(kNameColumns);
  }
  void set_usage(std::string synopsis) { usage_ = std::move(synopsis); }
  std::string make_usage(const CLI::App* app, std::string name) const override {
    if (usage_.empty()) return CLI::Formatter::make_usage(app, std::move(name));
    return usage_ + "\n";
  }
  std::string make_description(const CLI::App* app) const override {
    const std::string d = app->get_description();
    return d.empty() ? std::string() : wrap_text(d, 0, 0) + "\n";
  }
  std::string make_footer(const CLI::App* app) const override {
    const std::string f = app->get_footer();
    return f.empty() ? std::string() : wrap_text(f, 0, 0) + "\n";
  }
  // "  --name VALUE   description", the description filled beside the names, or below
  // them when the names are wider than their column.
  std::string make_option(const CLI::Option* opt, bool is_positional) const override {
    std::string out = "  " + make_option_name(opt, is_positional) + make_option_opts(opt);
    const std::string desc = make_option_desc(opt);
    if (desc.empty()) return out + "\n";
    if (out.size() + 1 > kNameColumns) {
      out += "\n";
      out.append(kNameColumns, ' ');
    } else {
      out.append(kNameColumns - out.size(), ' ');
    }
    return out + wrap_text(desc, kNameColumns, kNameColumns) + "\n";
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
  static constexpr std::size_t kNameColumns = 26;
  std::string usage_;
};

// The application with the project's help layout and the footer that states the exit
// statuses. A tool adds its options to it.
inline void configure_app(CLI::App& app) {
  app.formatter(std::make_shared<HelpFormatter>());
  app.footer("Exit status: 0 done, 1 runtime failure (bad input, device or I/O error), 2 bad usage.");
}

// Replaces the generated "usage: NAME [OPTIONS]" line, for tools whose options combine in
// ways the generated line cannot say ("(--device PATH | --host HOST[:PORT])").
inline void set_usage(CLI::App& app, std::string synopsis) {
  auto f = std::make_shared<HelpFormatter>();
  f->set_usage(std::move(synopsis));
  app.formatter(std::move(f));
}

// A value that must be one of `names`; the option's type_name lists them in the help
// ("yuyv|mjpeg"), so the validator adds no text of its own there.
inline CLI::Validator one_of(std::vector<std::string> names) {
  CLI::Validator v = CLI::IsMember(std::move(names));
  v.description("");
  return v;
}

// An option that takes a value and shows its default in --help ("[default: 0.5]"), the
// shape of most of the tools' options. Returns the option, for ->check() and the like.
template <typename T>
CLI::Option* add_defaulted_option(CLI::App& app, std::string name, T& value, std::string help,
                                  std::string type_name) {
  return app.add_option(std::move(name), value, std::move(help))
      ->type_name(std::move(type_name))
      ->capture_default_str();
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
    // CLI11 checks required options before unknown ones; a misspelt option is the more
    // useful message ("--scenaro" rather than "--scenario is required").
    if (const auto extras = app.remaining(); !extras.empty())
      return usage_error(name, CLI::ExtrasError(extras).what());
    return usage_error(name, e.what());
  }
  return -1;
}

// Runs one program: define(app) adds the options, then the command line is parsed, then
// body() runs and its return value is the exit status. Every exception is caught here:
// a UsageError or CLI11 parse error ends with status 2; std::bad_alloc with "out of
// memory" and status 1; anything else (a CLI11 construction error too: a tool defining
// an option twice is the tool's bug) with its message and status 1.
template <typename Define, typename Body>
int run_tool(int argc, const char* const* argv, std::string_view name, std::string description,
             Define&& define, Body&& body) noexcept {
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
  } catch (const CLI::ParseError& e) {  // a body may use CLI11's checks, too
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
