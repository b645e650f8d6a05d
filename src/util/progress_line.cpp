#include "util/progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace linkfem {

ProgressLine::ProgressLine(std::FILE* out, double interval)
    : out_(out), interval_(interval), tty_(isatty(fileno(out)) == 1), start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::hours(1)) {}

double ProgressLine::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::update(const std::string& text) {
  text_ = text;
  shown_ = false;
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count();
  if (since >= (tty_ ? 0.1 : interval_)) show();
}

void ProgressLine::show() {
  if (tty_) {
    std::fprintf(out_, "\r\033[K%s", text_.c_str());
    live_ = true;
  } else {
    std::fprintf(out_, "%s\n", text_.c_str());
  }
  std::fflush(out_);
  shown_ = true;
  last_ = std::chrono::steady_clock::now();
}

void ProgressLine::message(const std::string& line) {
  if (live_) std::fputs("\r\033[K", out_);
  std::fprintf(out_, "%s\n", line.c_str());
  live_ = false;
  if (tty_ && !text_.empty()) show();
  std::fflush(out_);
}

void ProgressLine::finish() {
  if (!text_.empty() && (!shown_ || live_)) {
    if (tty_) {
      std::fprintf(out_, "\r\033[K%s\n", text_.c_str());
    } else if (!shown_) {
      std::fprintf(out_, "%s\n", text_.c_str());
    }
    std::fflush(out_);
  }
  shown_ = true;
  live_ = false;
  text_.clear();
}

std::string clock_time(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

}  // namespace linkfem
