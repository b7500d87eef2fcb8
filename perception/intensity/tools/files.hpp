// Whole-file byte I/O for the tools, with messages that name the file.
#pragma once

#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <vector>

namespace footing::intensity::tools {

std::expected<std::vector<std::uint8_t>, std::string> read_bytes(const std::string& path);
std::expected<void, std::string> write_bytes(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace footing::intensity::tools
