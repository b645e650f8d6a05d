// Reading and writing packing files (the project's `# cell` format and YADE's
// `#format x_y_z_r` text export). Every error names the file and the line.
#include "packing/packing_io.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "util/bounded_read.hpp"

namespace linkfem {
namespace {

/// Split a line into whitespace-separated words, remembering 1-based columns.
struct Word {
  std::string text;
  int col;
};

std::vector<Word> split_words(const std::string& line) {
  std::vector<Word> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    words.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return words;
}

/// Parse one number, the whole word; NaN and inf are rejected with the reason.
double parse_number(const Word& w, const std::string& what, const std::string& name, int line) {
  const char* s = w.text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0')
    throw InputError(SourceLoc{name, line, w.col},
                     "expected a number for " + what + ", found '" + w.text + "'");
  if (!std::isfinite(v))
    throw InputError(SourceLoc{name, line, w.col}, what + " is not finite ('" + w.text + "')");
  return v;
}

/// Parse the three cell sides that follow `# cell`.
Eigen::Vector3d parse_cell(const std::vector<Word>& words, size_t first, const std::string& name,
                           int line) {
  if (words.size() != first + 3)
    throw InputError(SourceLoc{name, line, 1},
                     "expected '# cell Cx Cy Cz' (three positive cell sides)");
  Eigen::Vector3d c;
  const char* axis[] = {"Cx", "Cy", "Cz"};
  for (int k = 0; k < 3; ++k) {
    c[k] = parse_number(words[first + k], std::string("cell side ") + axis[k], name, line);
    if (c[k] <= 0)
      throw InputError(SourceLoc{name, line, words[first + k].col},
                       std::string("cell side ") + axis[k] + " must be positive");
  }
  return c;
}

}  // namespace

// A cell list keeps this O(N).
void check_coincident(const Packing& p, const std::vector<int>& lines, const std::string& name) {
  double rmin = *std::min_element(p.r.begin(), p.r.end());
  const double tol = 1e-9 * rmin;
  // Cells of side >= tol; a hash map keeps memory O(N) however fine they are.
  const double h = std::max(tol, p.cell.maxCoeff() / 1024.0);
  Eigen::Vector3i n;
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>(std::floor(p.cell[k] / h)));
  auto key = [&](const Eigen::Vector3i& c) {
    return (static_cast<long long>(c[0]) * n[1] + c[1]) * n[2] + c[2];
  };
  auto cell_of = [&](const Eigen::Vector3d& x) {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) c[k] = std::min(n[k] - 1, static_cast<int>(x[k] / p.cell[k] * n[k]));
    return c;
  };
  std::unordered_map<long long, std::vector<int>> cells;
  cells.reserve(p.size());
  for (size_t i = 0; i < p.size(); ++i) cells[key(cell_of(p.x[i]))].push_back(static_cast<int>(i));
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3i c = cell_of(p.x[i]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          Eigen::Vector3i q(c[0] + dx, c[1] + dy, c[2] + dz);
          for (int k = 0; k < 3; ++k) q[k] = (q[k] % n[k] + n[k]) % n[k];
          auto it = cells.find(key(q));
          if (it == cells.end()) continue;
          for (int j : it->second) {
            if (j <= static_cast<int>(i)) continue;
            Eigen::Vector3d d = p.x[j] - p.x[i];
            for (int k = 0; k < 3; ++k) d[k] -= p.cell[k] * std::nearbyint(d[k] / p.cell[k]);
            if (d.norm() < 1e-9 * std::min(p.r[i], p.r[j]))
              throw InputError(SourceLoc{name, lines[j], 1},
                               "particle coincides with the particle on line " +
                                   std::to_string(lines[i]) + " (distance " +
                                   std::to_string(d.norm()) + ")");
          }
        }
  }
}

Packing parse_packing(const std::string& text, const std::string& name,
                      const std::optional<Eigen::Vector3d>& cell) {
  Packing p;
  std::optional<Eigen::Vector3d> header_cell;
  int header_line = 0;
  std::vector<int> lines;  // the line of each particle, for later messages
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // A binary file given by mistake: say so instead of "expected 4 numbers".
    for (size_t k = 0; k < line.size(); ++k) {
      const auto c = static_cast<unsigned char>(line[k]);
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        char byte[8];
        std::snprintf(byte, sizeof byte, "0x%02x", c);
        throw InputError(SourceLoc{name, ln, static_cast<int>(k) + 1},
                         std::string("file does not look like a text packing (control byte ") + byte + ")");
      }
    }
    const std::vector<Word> w = split_words(line);
    if (w.empty()) continue;
    if (w[0].text[0] == '#') {
      // "# cell Cx Cy Cz" or "#cell ..."; "#format x_y_z_r" (YADE); other comments are free text.
      const bool glued = w[0].text.size() > 1;
      const std::string key = glued ? w[0].text.substr(1) : (w.size() > 1 ? w[1].text : "");
      const size_t after = glued ? 1 : 2;
      if (key == "cell") {
        if (header_cell)
          throw InputError(SourceLoc{name, ln, 1},
                           "second '# cell' header (the first is on line " +
                               std::to_string(header_line) + ")");
        if (!p.x.empty())
          throw InputError(SourceLoc{name, ln, 1}, "'# cell' header after the first particle");
        header_cell = parse_cell(w, after, name, ln);
        header_line = ln;
      } else if (key == "format") {
        if (w.size() != after + 1 || w[after].text != "x_y_z_r")
          throw InputError(SourceLoc{name, ln, 1},
                           "unsupported format line: expected '#format x_y_z_r'");
      }
      continue;
    }
    if (w.size() != 4)
      throw InputError(SourceLoc{name, ln, w[0].col},
                       "expected 4 numbers 'x y z r', found " + std::to_string(w.size()) +
                           " words");
    Eigen::Vector3d x;
    x[0] = parse_number(w[0], "x", name, ln);
    x[1] = parse_number(w[1], "y", name, ln);
    x[2] = parse_number(w[2], "z", name, ln);
    const double r = parse_number(w[3], "radius r", name, ln);
    if (r <= 0)
      throw InputError(SourceLoc{name, ln, w[3].col},
                       "radius must be positive, found " + w[3].text);
    p.x.push_back(x);
    p.r.push_back(r);
    lines.push_back(ln);
  }
  if (header_cell && cell) {
    const double tol = 1e-12 * header_cell->maxCoeff();
    if ((*header_cell - *cell).cwiseAbs().maxCoeff() > tol) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "the file's cell (" << header_cell->transpose() << ") and the given cell ("
          << cell->transpose() << ") disagree";
      throw InputError(SourceLoc{name, header_line, 1}, msg.str());
    }
  }
  // Checked before the cell, so an empty file is reported as empty.
  if (p.x.empty()) throw InputError(SourceLoc{name, ln, 0}, "the file holds no particles");
  if (header_cell)
    p.cell = *header_cell;
  else if (cell)
    p.cell = *cell;
  else
    throw InputError(SourceLoc{name, 0, 0},
                     "no cell: the file has no '# cell Cx Cy Cz' header and none was given");
  if (p.cell.minCoeff() <= 0 || !p.cell.allFinite())
    throw InputError(SourceLoc{name, 0, 0}, "the cell sides must be positive and finite");
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (p.x[i][k] < 0 || p.x[i][k] >= p.cell[k]) {
        std::ostringstream msg;
        msg.precision(17);
        msg << "particle outside the cell: " << "xyz"[k] << " = " << p.x[i][k]
            << " is not in [0, " << p.cell[k] << ")";
        throw InputError(SourceLoc{name, lines[i], 1}, msg.str());
      }
  check_coincident(p, lines, name);
  return p;
}

Packing read_packing(const std::string& path, const std::optional<Eigen::Vector3d>& cell) {
  // The command line's default input limit (a sweep's packings have no --max-input-mb).
  return parse_packing(read_bounded(path, size_t(256) << 20, SourceLoc{path, 0, 0}), path, cell);
}

void write_packing(const std::string& path, const Packing& p) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw InputError(SourceLoc{path, 0, 0}, "cannot write the packing file");
  // %.17g round-trips every double exactly, so reading the file back gives the
  // same packing bit for bit.
  std::fprintf(f, "# cell %.17g %.17g %.17g\n", p.cell[0], p.cell[1], p.cell[2]);
  for (size_t i = 0; i < p.size(); ++i)
    std::fprintf(f, "%.17g %.17g %.17g %.17g\n", p.x[i][0], p.x[i][1], p.x[i][2], p.r[i]);
  const bool ok = std::fflush(f) == 0 && !std::ferror(f);
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw InputError(SourceLoc{path, 0, 0}, "error while writing the packing file");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(SourceLoc{path, 0, 0}, "cannot rename " + tmp + " to the packing file");
  }
}

}  // namespace linkfem
