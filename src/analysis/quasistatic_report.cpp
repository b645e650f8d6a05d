#include "analysis/quasistatic_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace linkfem {

std::string energy_balance_warning(const StepResult& last) {
  if (!(last.dissipated > 0) || !(last.w_links > 1.03 * last.dissipated)) return "";
  char w[400];
  std::snprintf(w, sizeof w,
                "the links' own work w_links = %.3e exceeds w_ext - w_stored = %.3e by %.0f %%: the energy balance "
                "of the path does not close, so the fracture energy is in doubt (compare with integration implicit)",
                last.w_links, last.dissipated, 100 * (last.w_links / last.dissipated - 1));
  return w;
}

QuasiStaticReport::QuasiStaticReport(bool root, const std::string& log_path, const std::vector<LoadSegment>& segments,
                                     bool append)
    : root_(root), segments_(segments), progress_(stdout) {
  if (!root_) return;
  log_ = std::fopen(log_path.c_str(), append ? "a" : "w");
  if (!log_) throw std::runtime_error("cannot write '" + log_path + "'");
  std::fprintf(log_, "%6s %3s %14s %14s %4s %4s %8s %3s %s\n", "step", "seg", "E_load", "S_load", "its", "kits",
               "damaged", "cut", "ctl");
  std::fflush(log_);
}

QuasiStaticReport::~QuasiStaticReport() {
  if (log_) std::fclose(log_);
}

void QuasiStaticReport::line(const std::string& text) {
  if (!root_) return;
  progress_.message(text);
  std::fprintf(log_, "%s\n", text.c_str());
  std::fflush(log_);
}

void QuasiStaticReport::notice(const std::string& text) {
  if (!root_) return;
  std::fprintf(log_, "%s\n", text.c_str());
  std::fflush(log_);
  pending_.push_back(text);
}

void QuasiStaticReport::summarise(const std::string& what) {
  if (pending_.empty()) return;
  int retries = 0, cuts = 0;
  for (const auto& n : pending_) retries += n.rfind("retry:", 0) == 0, cuts += n.rfind("cut:", 0) == 0;
  const int other = int(pending_.size()) - retries - cuts;
  std::string s = what + ": ";
  auto count = [&](int n, const char* one, const char* many) {
    if (n == 0) return;
    if (s.back() != ' ') s += ", ";
    s += std::to_string(n) + " " + (n == 1 ? one : many);
  };
  count(retries, "retry", "retries");
  count(cuts, "cut", "cuts");
  count(other, "notice", "notices");
  // The first notice says what went wrong first; solver.log has every one.
  s += " (all in solver.log); first: " + pending_.front();
  pending_.clear();
  progress_.message(s);
}

void QuasiStaticReport::step(const StepResult& r, double peak) {
  if (!root_) return;
  std::fprintf(log_, "%6ld %3d %14.6e %14.6e %4d %4d %8ld %3d %s\n", r.step, r.segment, r.E_load, r.S_load,
               r.snes_its, r.ksp_its, r.n_damaged, r.cuts, r.dissipation_control ? "D" : "E");
  std::fflush(log_);
  summarise("step " + std::to_string(r.step));
  last_step_ = r.step;
  if (r.segment != segment_) {  // a new segment starts where the last one ended (approximately: its first step)
    // A restart may begin inside a segment; the first one starts unstrained.
    const bool first = r.segment == 1;
    segment_ = r.segment;
    start_ = first ? 0.0 : r.E_load - r.increment;
    start_all_ = first ? Vec6::Zero() : r.E;
  }
  // How far the segment has come: the driven strain between its start and target.
  double f = 0;
  const size_t si = size_t(std::max(r.segment - 1, 0));  // StepResult::segment counts from 1
  const LoadSegment* seg = si < segments_.size() ? &segments_[si] : nullptr;
  if (seg && seg->frame.driven >= 0 && seg->target != start_) f = (r.E_load - start_) / (seg->target - start_);
  if (seg && seg->frame.driven < 0 && (seg->target_all - start_all_).norm() > 0)
    f = (r.E - start_all_).norm() / (seg->target_all - start_all_).norm();
  f = std::clamp(f, 0.0, 1.0);
  const double whole = segments_.empty() ? f : (double(si) + f) / double(segments_.size());
  const double t = progress_.elapsed();
  char buf[256];
  std::snprintf(buf, sizeof buf, "step %ld%s: strain %.1f %% of target, stress %.3f x peak%s, its %d/%d, %s",
                r.step, segments_.size() > 1 ? (" (segment " + std::to_string(r.segment) + ")").c_str() : "",
                100 * f, peak > 0 ? std::abs(r.S_load) / peak : 0.0,
                std::abs(r.S_load) < peak ? " (past it)" : "", r.snes_its, r.ksp_its, clock_time(t).c_str());
  std::string text = buf;
  // The remaining time if the rest goes as the start did: an upper bound when
  // the run stops at separation before the target. From where this process
  // began (a restart's start), since t counts only its own time.
  if (whole_start_ < 0) whole_start_ = r.step == 1 ? 0.0 : whole;
  const double done = whole - whole_start_;
  if (done > 0.01 && whole < 1) text += ", ETA " + clock_time(t * (1 - whole) / done);
  progress_.update(text);
}

void QuasiStaticReport::finish() {
  if (!root_) return;
  summarise("step " + std::to_string(last_step_ + 1) + " (not committed)");
  progress_.finish();
}

}  // namespace linkfem
