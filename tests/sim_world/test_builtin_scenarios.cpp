// The built-in scenarios live in the programs, not in files beside them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "footing/sim/world/scene.hpp"

using namespace footing::sim::world;

TEST_CASE("the built-in scenarios are compiled in: the same as their files, no source tree needed",
          "[world][scene]") {
  // sim/scenarios holds exactly the names in kBuiltinScenarios, kGeometryScenarios,
  // kObstacleScenarios and kObjectScenarios, and each compiled-in text is its file's (a stale generated table
  // would differ).
  REQUIRE(builtin_scenarios().size() == kBuiltinScenarios.size() + kGeometryScenarios.size() +
                                            kObstacleScenarios.size() + kObjectScenarios.size());
  std::vector<std::string_view> names(kBuiltinScenarios.begin(), kBuiltinScenarios.end());
  names.insert(names.end(), kGeometryScenarios.begin(), kGeometryScenarios.end());
  names.insert(names.end(), kObstacleScenarios.begin(), kObstacleScenarios.end());
  names.insert(names.end(), kObjectScenarios.begin(), kObjectScenarios.end());
  for (auto name : names) {
    INFO(name);
    std::filesystem::path file = std::filesystem::path(FOOTING_SOURCE_DIR) / "sim" / "scenarios" / name;
    file += ".yaml";
    std::ifstream in(file, std::ios::binary);
    REQUIRE(in);
    std::ostringstream file_text;
    file_text << in.rdbuf();
    const BuiltinScenario* b = nullptr;
    for (const auto& s : builtin_scenarios()) b = s.name == name ? &s : b;
    REQUIRE(b != nullptr);
    CHECK(b->yaml == file_text.str());
  }
}
