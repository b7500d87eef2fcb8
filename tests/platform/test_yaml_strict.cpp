// Issue 18: YAML that is not YAML was accepted: an unterminated quoted string at the end
// of a file, anything after `---` (even a second document that does not parse), and a
// 50 MB file took 25 s and 5 GB before its error. The one guarded reader
// (platform/yaml_document.hpp) refuses each with file:line:column; the configuration,
// its calibration files, camera_info and scenes all read through it.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "footing/platform/config.hpp"
#include "footing/platform/read_file.hpp"
#include "footing/platform/yaml_document.hpp"

namespace fs = std::filesystem;
using namespace footing::platform;

namespace {

const fs::path kExamples = fs::path(FOOTING_SOURCE_DIR) / "platform" / "packaging" / "examples";

const std::string kMinimal =
    "laser:\n  backend: sim\ncamera:\n  backend: sim\n"
    "  calibration_file: camera_info_640x480.yaml\ncan:\n  backend: sim\n";

std::string yaml_error(const std::string& text) {
  const auto r = parse_yaml_document(text);
  REQUIRE_FALSE(r.has_value());
  return format_yaml_error("f.yaml", r.error());
}

std::string config_errors(const std::string& text) {
  const auto r = load_config_string(text, "robot.yaml", kExamples);
  REQUIRE_FALSE(r.has_value());
  std::string out;
  for (const auto& e : r.error()) out += format(e) + "\n";
  return out;
}

struct TempFile {
  fs::path path;
  TempFile(const std::string& name, const std::string& text)
      : path(fs::temp_directory_path() / ("footing-yaml-" + std::to_string(::getpid()) + "-" + name)) {
    std::ofstream(path, std::ios::binary) << text;
  }
  ~TempFile() { fs::remove(path); }
};

}  // namespace

TEST_CASE("an unterminated quoted string at the end of a file is an error", "[config][yaml]") {
  // yaml-cpp 0.7 alone accepts these (the string runs to the end of the file).
  CHECK(yaml_error("a: 1\nb: \"abc\n") ==
        "f.yaml:2:4: unterminated quoted string (no closing quote before the end of the file)");
  CHECK(yaml_error("a: 1\nb: 'abc\n\n").starts_with("f.yaml:2:4: unterminated"));
  CHECK(yaml_error("a: \"abc\nb: 2\n").starts_with("f.yaml:1:4: unterminated"));  // swallowed b
  CHECK(yaml_error("a:\n  - x\n  - !!str \"y\n").starts_with("f.yaml:3:5: unterminated"));
  CHECK(yaml_error("a: &anchor 'y\n").starts_with("f.yaml:1:4: unterminated"));
  CHECK(yaml_error("\xEF\xBB\xBFk: \"v\n").starts_with("f.yaml:1:4: unterminated"));  // after a BOM
  CHECK(yaml_error("a: 1\n\"b\n").starts_with("f.yaml:2:1: unterminated"));  // a key with no value
  CHECK(yaml_error("- \"x\n").starts_with("f.yaml:1:3: unterminated"));
  CHECK(yaml_error("a: \"x\r\n").starts_with("f.yaml:1:4: unterminated"));
  CHECK(parse_yaml_document("a: \"x\"\n# a comment with \" in it\nb: 'it''s' # it's\n").has_value());
  // yaml-cpp's own error when nothing follows the open quote.
  CHECK(yaml_error("a: 1\nb: \"abc").starts_with("f.yaml:2:"));
  // Closed quotes, escapes and quotes inside block scalars are fine.
  CHECK(parse_yaml_document("a: \"x \\\" y\"\nb: 'it''s'\nc: |\n  \"not a quote\n").has_value());
  CHECK(parse_yaml_document("a: [\"x\", 'y']\n").has_value());
  // In the configuration: the error names the file and the position.
  CHECK(config_errors(kMinimal + "sim:\n  scene: \"outdoor1\n") ==
        "robot.yaml:9:10: YAML syntax error: unterminated quoted string (no closing quote before the end of "
        "the "
        "file)\n");
}

TEST_CASE("one YAML document per file: nothing after ---", "[config][yaml]") {
  CHECK(yaml_error("a: 1\n---\nb: 2\n") ==
        "f.yaml:2:1: a second YAML document (after ---): one document per file");
  CHECK(yaml_error("a: 1\n---\n").starts_with("f.yaml:2:1: a second YAML document"));
  CHECK(yaml_error("a: 1\n---\n[unclosed\n").starts_with("f.yaml:4:1: end of sequence flow not found"));
  CHECK(yaml_error("a: 1\n--- ]]]\n").starts_with("f.yaml:2:"));
  CHECK(yaml_error("a: 1\n...\n]]]\n").starts_with("f.yaml:3:"));
  // A leading --- (and OpenCV's directive line) is one document.
  CHECK(parse_yaml_document("---\na: 1\n").has_value());
  CHECK(parse_yaml_document("a: 1\n...\n").has_value());
  CHECK(config_errors(kMinimal + "---\nlaser: {backend: linux}\n")
            .starts_with("robot.yaml:8:1: YAML syntax error: a "
                         "second YAML document"));
}

TEST_CASE("a flow entry at the top level is refused, not read as endless documents", "[config][yaml]") {
  // yaml-cpp 0.7's LoadAll collected empty documents without end for these (fuzz_scene:
  // a 599-byte scene grew to gigabytes); the reader stops at the second document.
  for (const char* text : {",", "{a: 1},", "\"x\",", "a: [1, 2]\n,"}) {
    INFO(text);
    const auto r = parse_yaml_document(text);
    CHECK_FALSE(r.has_value());
  }
  CHECK(parse_yaml_document("a: [1, 2]\n").has_value());
}

TEST_CASE("an alias that contains itself does not hang the reader", "[config][yaml]") {
  CHECK(parse_yaml_document("x: &a [*a]\n").has_value());
  CHECK(parse_yaml_document("x: &a {k: *a}\n").has_value());
}

TEST_CASE("YAML text must be UTF-8", "[config][yaml]") {
  CHECK(yaml_error("a: 1\nb: caf\xC3\n") == "f.yaml:2:7: not UTF-8 text (YAML is Unicode)");
  CHECK(yaml_error("a: \xED\xA0\x80\n").starts_with("f.yaml:1:4: not UTF-8"));  // a surrogate
  CHECK(yaml_error("a: \xC0\xAF\n").starts_with("f.yaml:1:4: not UTF-8"));      // overlong
  CHECK(parse_yaml_document("a: caf\xC3\xA9 \xF0\x9F\x98\x80\n").has_value());
  CHECK(config_errors(kMinimal + "sim:\n  scene: \"out\xFF\"\n")
            .starts_with("robot.yaml:9:14: YAML syntax error: not UTF-8"));
}

TEST_CASE("YAML files are capped in size before they are read", "[config][yaml]") {
  // What took 25 s and 5 GB: a long list. Refused by size, before yaml-cpp sees it.
  std::string big = "laser:\n  backend: sim\nlist: [";
  while (big.size() <= kMaxConfigYamlBytes) big += "1, ";
  big += "1]\n";
  TempFile file("big.yaml", big);
  const auto r = load_config_file(file.path);
  REQUIRE_FALSE(r.has_value());
  REQUIRE(r.error().size() == 1);
  CHECK(format(r.error()[0]) == file.path.string() + ": larger than the limit of 262144 bytes (" +
                                    std::to_string(big.size()) + " bytes)");
  CHECK(parse_yaml_document(big).error().code == footing::Error::capacity_exceeded);
  // A referenced calibration file is held to the same cap, reported at the key.
  TempFile cal("big-cal.yaml", std::string(kMaxConfigYamlBytes + 1, '#'));
  const std::string cfg =
      "laser:\n  backend: sim\ncamera:\n  backend: sim\n  calibration_file: " + cal.path.string() +
      "\ncan:\n  backend: sim\n";
  const std::string errors = config_errors(cfg);
  CHECK(errors.find("robot.yaml:5:21: camera.calibration_file: " + cal.path.string() +
                    ": larger than the limit") == 0);
}

TEST_CASE("a calibration file with a second document or an open quote is refused", "[config][yaml]") {
  const auto good = footing::platform::read_file(kExamples / "camera_info_640x480.yaml", kMaxConfigYamlBytes);
  REQUIRE(good.has_value());
  TempFile two("two.yaml", *good + "---\nimage_width: 1\n");
  TempFile open_quote("quote.yaml", *good + "camera_name: \"front\n");
  for (const TempFile* f : {&two, &open_quote}) {
    const std::string cfg =
        "laser:\n  backend: sim\ncamera:\n  backend: sim\n  calibration_file: " + f->path.string() +
        "\ncan:\n  backend: sim\n";
    const std::string errors = config_errors(cfg);
    INFO(errors);
    CHECK(errors.starts_with(f->path.string() + ":"));
    CHECK(errors.find("referenced by camera.calibration_file") != std::string::npos);
  }
}
