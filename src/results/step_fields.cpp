#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "results/step_result.hpp"

namespace linkfem {

namespace {

using K = StepField::Kind;
const char* const kVoigt[6] = {"xx", "yy", "zz", "yz", "zx", "xy"};

// Captureless lambdas: one getter and setter per member.
#define LF_SCALAR(member, type)                                  \
  [](const StepResult& r, int) { return double(r.member); },     \
      [](StepResult& r, int, double v) { r.member = type(v); }
#define LF_VOIGT(member)                                         \
  [](const StepResult& r, int c) { return r.member[c]; },        \
      [](StepResult& r, int c, double v) { r.member[c] = v; }

const StepField kFields[] = {
    {"step", 1, K::Integer, 0, "committed step number (1, 2, …)", LF_SCALAR(step, long)},
    {"segment", 1, K::Integer, 0, "load segment (1, 2, …)", LF_SCALAR(segment, int)},
    {"E", 6, K::Real, 12, "macroscopic strain, global frame, engineering shear", LF_VOIGT(E)},
    {"S", 6, K::Real, 12, "macroscopic stress, global frame (units of k_N)", LF_VOIGT(S)},
    {"E_load", 1, K::Real, 12, "driven strain component in the load frame", LF_SCALAR(E_load, double)},
    {"S_load", 1, K::Real, 12, "driven stress component in the load frame", LF_SCALAR(S_load, double)},
    {"w_ext", 1, K::Real, 12, "external work per volume, trapezoidal sum of S·dE", LF_SCALAR(w_ext, double)},
    {"w_stored", 1, K::Real, 12, "recoverable energy per volume", LF_SCALAR(w_stored, double)},
    {"dissipated", 1, K::Real, 12, "w_ext − w_stored", LF_SCALAR(dissipated, double)},
    {"w_links", 1, K::Real, 12, "the links' own damage and slip work per volume (the fracture energy)",
     LF_SCALAR(w_links, double)},
    {"n_damaged", 1, K::Integer, 0, "links with ω > 0", LF_SCALAR(n_damaged, long)},
    {"n_broken", 1, K::Integer, 0, "broken links (LinkMaterial::broken)", LF_SCALAR(n_broken, long)},
    {"snes_its", 1, K::Integer, 0, "Newton iterations of the step (all attempts)", LF_SCALAR(snes_its, int)},
    {"ksp_its", 1, K::Integer, 0, "Krylov iterations of the step (all attempts)", LF_SCALAR(ksp_its, int)},
    {"cuts", 1, K::Integer, 0, "rejected attempts before the step was accepted", LF_SCALAR(cuts, int)},
    {"increment", 1, K::Real, 6, "applied increment of the driven value (or |ΔE|)", LF_SCALAR(increment, double)},
    {"control", 1, K::Word, 0, "what controlled the step: strain (0) or dissipation (1)",
     LF_SCALAR(dissipation_control, bool), {"strain", "dissipation"}},
    {"implex_error", 1, K::Real, 6, "IMPL-EX extrapolation error over the peak (0 implicitly)",
     LF_SCALAR(implex_error, double)},
    {"S_frame", 6, K::Real, 12, "macroscopic stress in the load frame, Rᵀ S", LF_VOIGT(S_frame)},
    {"corrections", 1, K::Integer, 0, "IMPL-EX re-solves at the step's load (error control)",
     LF_SCALAR(corrections, int)},
};

#undef LF_SCALAR
#undef LF_VOIGT

std::string column(const StepField& f, int c) {
  return f.components == 1 ? f.name : std::string(f.name) + "_" + kVoigt[c];
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    while (!item.empty() && (item.back() == '\r' || item.back() == '\n')) item.pop_back();
    out.push_back(item);
  }
  return out;
}

}  // namespace

std::span<const StepField> step_fields() { return kFields; }

std::string steps_csv_header() {
  std::string h;
  for (const auto& f : kFields)
    for (int c = 0; c < f.components; ++c) h += (h.empty() ? "" : ",") + column(f, c);
  return h;
}

std::string steps_csv_row(const StepResult& r) {
  std::string row;
  char buf[64];
  for (const auto& f : kFields) {
    for (int c = 0; c < f.components; ++c) {
      const double v = f.get(r, c);
      switch (f.kind) {
        case K::Integer: std::snprintf(buf, sizeof buf, "%ld", long(v)); break;
        case K::Real: std::snprintf(buf, sizeof buf, "%.*e", f.digits, v); break;
        case K::Word: std::snprintf(buf, sizeof buf, "%s", f.words[v != 0]); break;
      }
      if (!row.empty()) row += ',';
      row += buf;
    }
  }
  return row;
}

bool parse_steps_csv_row(const std::string& header, const std::string& row, StepResult* r) {
  const auto names = split(header), values = split(row);
  for (const auto& f : kFields) {
    for (int c = 0; c < f.components; ++c) {
      const std::string name = column(f, c);
      size_t k = 0;
      while (k < names.size() && names[k] != name) ++k;
      if (k == names.size()) continue;  // a table without this column keeps the default
      if (k >= values.size() || values[k].empty()) return false;
      const std::string& text = values[k];
      if (f.kind == K::Word) {
        if (text != f.words[0] && text != f.words[1]) return false;
        f.set(*r, c, text == f.words[1] ? 1.0 : 0.0);
        continue;
      }
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0') return false;
      f.set(*r, c, v);
    }
  }
  return true;
}

}  // namespace linkfem
