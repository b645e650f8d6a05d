#pragma once
/// What a quasi-static run tells its user while it runs (rank 0): one
/// progress line (util/progress_line.hpp: live on a terminal, every few
/// seconds in a log) with the step, the driven strain as a percentage of the
/// segment's target, the stress against the peak, the last step's Newton and
/// Krylov iterations, elapsed and estimated remaining time; the notices of a
/// step's rejected attempts (retry:, cut:) as one summary line when the step
/// is committed; and the whole story — the table of every step and every
/// notice as it happened — in OUTDIR/solver.log.
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/quasistatic.hpp"
#include "util/progress_line.hpp"

namespace linkfem {

/// After the last step: a warning when the links' own work exceeds w_ext −
/// w_stored by more than the trapezoidal sum of w_ext can explain (3 %),
/// which no path of equilibria allows (docs/validation.md, rotation study);
/// empty otherwise.
std::string energy_balance_warning(const StepResult& last);

class QuasiStaticReport {
 public:
  /// `root`: this rank prints (the others do nothing). `append`: continue the
  /// solver.log of an interrupted run (restart) instead of starting one.
  QuasiStaticReport(bool root, const std::string& log_path, const std::vector<LoadSegment>& segments, bool append);
  ~QuasiStaticReport();
  QuasiStaticReport(const QuasiStaticReport&) = delete;
  QuasiStaticReport& operator=(const QuasiStaticReport&) = delete;

  /// A permanent line on stdout (and in the log).
  void line(const std::string& text);
  /// A notice of the step in progress (a rejected attempt, a change of control).
  void notice(const std::string& text);
  /// Step r was committed; `peak` is the largest |S_load| so far.
  void step(const StepResult& r, double peak);
  /// The run is over: the last progress line stays, pending notices are summarised.
  void finish();

 private:
  void summarise(const std::string& what);
  bool root_;
  std::FILE* log_ = nullptr;
  std::vector<LoadSegment> segments_;
  ProgressLine progress_;
  std::vector<std::string> pending_;  ///< notices of the step in progress
  long last_step_ = 0;                ///< the last committed step
  int segment_ = -1;                  ///< of the last step seen
  double start_ = 0;                  ///< driven value at that segment's start
  Vec6 start_all_ = Vec6::Zero();
  double whole_start_ = -1;           ///< fraction of the load done at this process's first step
};

}  // namespace linkfem
