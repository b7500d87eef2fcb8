// Shared by the recording tests (test_record.cpp, test_record_faults.cpp): a scratch
// directory for one test case, removed before and after it.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace footing::platform::test {

struct TempDir {
  // The writer tests start without the directory (RecordWriter creates it); the reader
  // tests write segment files into it themselves.
  enum class Start { absent, created };

  std::filesystem::path path;

  // Named for the case and the process: both files run in one test program, and parallel
  // runs of it must not share a directory.
  explicit TempDir(const std::string& name, Start start = Start::absent)
      : path(std::filesystem::temp_directory_path() /
             ("footing-rec-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    if (start == Start::created) std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace footing::platform::test
