// Whole-file byte output for the tools, with messages that name the file. (Reading is
// footing::platform::read_file.)
#pragma once

#include <cstdint>
#include <expected>
#include <span>
#include <string>

namespace footing::intensity::tools {

std::expected<void, std::string> write_bytes(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace footing::intensity::tools
