#pragma once
/// Packing files: optional first line `# cell Cx Cy Cz`, then `x y z r` per line;
/// also YADE's text export (first line `#format x_y_z_r`).
#include <optional>
#include <string>

#include "packing/packing.hpp"
#include "util/error.hpp"

namespace linkfem {

/// Read a packing file. `cell` (e.g. from the deck's Cell record) is used when
/// the file has no `# cell` header; if both are given they must agree.
/// Throws InputError (file:line) for malformed lines, NaN/inf, r <= 0, a particle
/// outside [0, C), no cell at all, or a file with no particles.
Packing read_packing(const std::string& path, const std::optional<Eigen::Vector3d>& cell = std::nullopt);

/// Same, from text already in memory (`name` is used in messages).
Packing parse_packing(const std::string& text, const std::string& name,
                      const std::optional<Eigen::Vector3d>& cell = std::nullopt);

/// Reject two particles at (nearly) one place (closer than 1e-9 of the smaller
/// radius, across the periodic boundary too): they make a singular model.
/// `lines` gives each particle's line in the file `name`, for the message.
void check_coincident(const Packing& p, const std::vector<int>& lines, const std::string& name);

/// Write `# cell Cx Cy Cz` and `x y z r` lines with round-trip precision.
/// Writes to path.tmp and renames, so a crash never leaves a half file.
void write_packing(const std::string& path, const Packing& p);

}  // namespace linkfem
