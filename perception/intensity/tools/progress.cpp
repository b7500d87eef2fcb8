#include "progress.hpp"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

namespace footing::intensity::tools {

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0) return;
  const int pct = static_cast<int>((100 * std::min(done, total)) / total);
  if (pct == shown_) return;
  shown_ = pct;
  constexpr int kWidth = 40;
  const int filled = pct * kWidth / 100;
  std::fprintf(stderr, "\r%-10s [", label_.c_str());
  for (int i = 0; i < kWidth; ++i) std::fputc(i < filled ? '#' : '.', stderr);
  std::fprintf(stderr, "] %3d%%", pct);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_ || shown_ < 0) return;
  update(1, 1);
  std::fputc('\n', stderr);
  shown_ = -1;
  enabled_ = false;
}

}  // namespace footing::intensity::tools
