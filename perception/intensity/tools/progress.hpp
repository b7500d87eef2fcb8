// A progress bar on stderr, drawn only when stderr is a terminal (so logs stay clean).
#pragma once

#include <cstddef>
#include <string>

namespace footing::intensity::tools {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  // Redraws when the whole percentage changes.
  void update(std::size_t done, std::size_t total);
  // Completes the bar and ends its line.
  void finish();

 private:
  std::string label_;
  bool enabled_ = false;
  int shown_ = -1;
};

}  // namespace footing::intensity::tools
