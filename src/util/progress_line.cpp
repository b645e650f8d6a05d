#include "util/progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "util/error.hpp"

namespace linkfem {

double progress_interval() {
  const char* v = std::getenv(kProgressIntervalVariable);
  if (!v) return kProgressInterval;
  char* end = nullptr;
  errno = 0;
  const double s = std::strtod(v, &end);
  if (end == v || *end != '\0' || errno == ERANGE || !std::isfinite(s) || s < 0)
    throw InputError(std::string(kProgressIntervalVariable) + " expects a number of seconds >= 0, got '" + v + "'");
  return s;
}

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

void ProgressLine::report(const ProgressState& s) {
  const double t = elapsed();
  std::string text = s.what;
  double eta = s.remaining;
  if (s.fraction >= 0) {
    const double f = std::min(s.fraction, 1.0);
    char pct[32];
    std::snprintf(pct, sizeof pct, ", %.1f %%", 100 * f);
    text += pct;
    if (first_fraction_ < 0) first_fraction_ = f, first_time_ = t;
    // If the rest goes as the part seen so far did.
    const double done = f - first_fraction_;
    if (eta < 0 && done > 0.01) eta = (t - first_time_) * (1 - f) / done;
    if (f >= 1) eta = -1;  // nothing left to estimate
  }
  update(text + elapsed_and_eta(t, eta));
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

std::string elapsed_and_eta(double seconds, double eta_seconds) {
  std::string s = ", " + clock_time(seconds);
  if (eta_seconds >= 0) s += ", ETA " + clock_time(eta_seconds);
  return s;
}

}  // namespace linkfem
