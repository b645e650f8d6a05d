#pragma once
/// How far a long run has come, on one output stream: on a terminal one live
/// line, rewritten in place (at most ten times a second); otherwise (a log
/// file, a pipe) a plain line at most every `interval` seconds, so a batch
/// log gets a heartbeat without a line per step. Lines printed through
/// message() stay and go above the live line. Every long command (a
/// quasi-static run, pack, sweep, calibrate) reports through one of these.
#include <chrono>
#include <cstdio>
#include <string>

namespace linkfem {

/// Seconds between the plain lines when the output is not a terminal, unless
/// the environment variable LINKFEM_PROGRESS_INTERVAL gives another number of
/// seconds (0: every state; tests use it to see the lines of a short run).
inline constexpr double kProgressInterval = 5.0;
inline constexpr const char* kProgressIntervalVariable = "LINKFEM_PROGRESS_INTERVAL";

/// kProgressInterval or the environment's value; InputError for one that is
/// not a number of seconds >= 0.
double progress_interval();

/// One state of a run, as report() shows it: "WHAT, 42.0 %, 1:23, ETA 0:45".
struct ProgressState {
  std::string what;       ///< the stage or step and what is known of it
  double fraction = -1;   ///< of the whole run done, in [0, 1]; < 0: not known
  double remaining = -1;  ///< seconds left, where the run knows better than its fraction; < 0: from the fraction
};

class ProgressLine {
 public:
  explicit ProgressLine(std::FILE* out, double interval = progress_interval());
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// The current state; shown now or later, as the stream allows.
  void update(const std::string& text);
  /// The state with its percentage, the elapsed time and the estimated time
  /// left appended (see ProgressState), then update().
  void report(const ProgressState& state);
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
  // The first reported fraction and when: the estimate counts from there, so
  // that work done before (resumed rows, a restart) does not shorten it.
  double first_fraction_ = -1, first_time_ = 0;
};

/// "1:23", "1:02:03" for a number of seconds.
std::string clock_time(double seconds);

/// ", 1:23" (elapsed) and, when `eta_seconds` >= 0, ", ETA 0:45": the tail of
/// every progress line.
std::string elapsed_and_eta(double seconds, double eta_seconds);

}  // namespace linkfem
