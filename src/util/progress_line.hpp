#pragma once
/// How far a long run has come, on one output stream: on a terminal one live
/// line, rewritten in place (at most ten times a second); otherwise (a log
/// file, a pipe) a plain line at most every `interval` seconds, so a batch
/// log gets a heartbeat without a line per step. Lines printed through
/// message() stay and go above the live line.
#include <chrono>
#include <cstdio>
#include <string>

namespace linkfem {

class ProgressLine {
 public:
  explicit ProgressLine(std::FILE* out, double interval = 5.0);
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// The current state; shown now or later, as the stream allows.
  void update(const std::string& text);
  /// A permanent line (the live one is cleared first and redrawn after).
  void message(const std::string& line);
  /// The last state as a permanent line, if it was not shown yet; then the
  /// live line is left for good.
  void finish();
  /// Seconds since construction.
  double elapsed() const;
  bool terminal() const { return tty_; }

 private:
  void show();
  std::FILE* out_;
  double interval_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  std::string text_;
  bool shown_ = true;  // text_ is on the screen (or in the log)
  bool live_ = false;  // a live line is on the terminal now
};

/// "1:23", "1:02:03" for a number of seconds.
std::string clock_time(double seconds);

}  // namespace linkfem
