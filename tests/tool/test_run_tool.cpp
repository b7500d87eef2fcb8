// run_tool(): how every program ends. The exit status for each way a program can end, and
// that nothing escapes it (a throwing body or option definition is a status, not
// std::terminate).
#include <catch2/catch.hpp>

#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "footing/tool/run_tool.hpp"

namespace {

using footing::tool::run_tool;

// argv for run_tool: the program name, then `args`.
struct Argv {
  explicit Argv(std::vector<std::string> args) : strings(std::move(args)) {
    strings.insert(strings.begin(), "footing-test");
    for (const auto& s : strings) pointers.push_back(s.c_str());
  }
  [[nodiscard]] int argc() const { return static_cast<int>(pointers.size()); }
  [[nodiscard]] const char* const* argv() const { return pointers.data(); }
  std::vector<std::string> strings;
  std::vector<const char*> pointers;
};

template <typename Body>
int run(std::vector<std::string> args, Body body, int& count, std::string& name) {
  const Argv a(std::move(args));
  return run_tool(
      a.argc(), a.argv(), "footing-test", "A test program.",
      [&](CLI::App& app) {
        app.add_option("--count", count, "how many")->check(CLI::PositiveNumber);
        app.add_option("NAME", name, "a name");
      },
      body);
}

}  // namespace

TEST_CASE("run_tool: the body's status, parsed values reach it", "[tools]") {
  int count = 1;
  std::string name;
  bool ran = false;
  CHECK(run(
            {"--count", "3", "x"},
            [&] {
              ran = true;
              return 0;
            },
            count, name) == 0);
  CHECK(ran);
  CHECK(count == 3);
  CHECK(name == "x");
  CHECK(run(
            {}, [] { return 1; }, count, name) == 1);
  CHECK(run(
            {}, [] { return 3; }, count, name) == 3);  // a tool's own status (a timeout)
}

TEST_CASE("run_tool: --help exits 0 without running the body", "[tools]") {
  int count = 1;
  std::string name;
  bool ran = false;
  CHECK(run(
            {"--help"},
            [&] {
              ran = true;
              return 1;
            },
            count, name) == 0);
  CHECK(run(
            {"-h"},
            [&] {
              ran = true;
              return 1;
            },
            count, name) == 0);
  CHECK_FALSE(ran);
}

TEST_CASE("run_tool: usage errors exit 2 without running the body", "[tools]") {
  int count = 1;
  std::string name;
  bool ran = false;
  const auto body = [&] {
    ran = true;
    return 0;
  };
  CHECK(run({"--no-such-option"}, body, count, name) == 2);
  CHECK(run({"--count"}, body, count, name) == 2);          // value missing
  CHECK(run({"--count", "many"}, body, count, name) == 2);  // not a number
  CHECK(run({"--count", "0"}, body, count, name) == 2);     // fails the check
  CHECK(run({"a", "b"}, body, count, name) == 2);           // one positional too many
  CHECK_FALSE(ran);
  // A rule the body checks after parsing.
  CHECK(run(
            {}, []() -> int { throw footing::tool::UsageError("--a and --b exclude each other"); }, count,
            name) == 2);
}

TEST_CASE("run_tool: an exception from the body or the definitions exits 1", "[tools]") {
  int count = 1;
  std::string name;
  CHECK(run(
            {}, []() -> int { throw std::runtime_error("disk on fire"); }, count, name) == 1);
  CHECK(run(
            {}, []() -> int { throw std::bad_alloc(); }, count, name) == 1);
  CHECK(run(
            {}, []() -> int { throw 42; }, count, name) == 1);
  const Argv a({});
  // Defining one option twice is a programming error: status 1 (not 2, not a crash).
  CHECK(run_tool(
            a.argc(), a.argv(), "footing-test", "",
            [](CLI::App& app) {
              app.add_flag("--twice");
              app.add_flag("--twice");
            },
            [] { return 0; }) == 1);
}

TEST_CASE("wrap_text: fills to the width, keeps preformatted lines", "[tools]") {
  using footing::tool::wrap_text;
  CHECK(wrap_text("aaa bbb ccc", 2, 0, 8) == "aaa bbb\n  ccc");
  CHECK(wrap_text("aaa\n  x  y\nbbb", 0, 0, 80) == "aaa\n  x  y\nbbb");
  CHECK(wrap_text("averyveryverylongword b", 4, 4, 10) == "averyveryverylongword\n    b");
}
