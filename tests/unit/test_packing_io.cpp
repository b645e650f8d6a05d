// Packing files: the project's format with and without its header, YADE's
// text export, exact round trips, and every input error with its file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "packing/packing_io.hpp"
#include "temp_paths.hpp"

using namespace linkfem;

namespace {

/// Expect parse_packing to throw an InputError whose text contains `where`
/// (e.g. "f.txt:3") and `what`.
void expect_error(const std::string& text, const std::string& where, const std::string& what,
                  const std::optional<Eigen::Vector3d>& cell = std::nullopt) {
  try {
    parse_packing(text, "f.txt", cell);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

}  // namespace

TEST(PackingIo, ReadsHeaderFormat) {
  const Packing p = parse_packing("# cell 4 5 6\n1 2 3 0.5\n\n3.5 4.5 5.5 0.25\n", "f.txt");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.cell, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(p.x[1], Eigen::Vector3d(3.5, 4.5, 5.5));
  EXPECT_EQ(p.r[1], 0.25);
  // φ by hand: (4/3)π (0.5³ + 0.25³) / 120.
  EXPECT_NEAR(p.packing_fraction(), 4.0 / 3.0 * M_PI * (0.125 + 0.015625) / 120.0, 1e-15);
}

TEST(PackingIo, ReadsWithoutHeaderWhenCellGiven) {
  const Packing p = parse_packing("1 2 3 0.5\n", "f.txt", Eigen::Vector3d(4, 4, 4));
  EXPECT_EQ(p.cell, Eigen::Vector3d(4, 4, 4));
  // Header and given cell that agree are fine.
  EXPECT_NO_THROW(parse_packing("# cell 4 4 4\n1 2 3 0.5\n", "f.txt", Eigen::Vector3d(4, 4, 4)));
}

TEST(PackingIo, ReadsYadeTextExport) {
  // YADE's export: a '#format x_y_z_r' line, then the four columns; no cell.
  const std::string text = "#format x_y_z_r\n0.5 0.5 0.5 0.2\n1.5 1.5 1.5 0.2\n";
  const Packing p = parse_packing(text, "yade.txt", Eigen::Vector3d(3, 3, 3));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.x[1], Eigen::Vector3d(1.5, 1.5, 1.5));
  expect_error("#format x_y_z_rr\n0.5 0.5 0.5 0.2\n", "f.txt:1", "unsupported format",
               Eigen::Vector3d(3, 3, 3));
}

TEST(PackingIo, YadeExportKeepsUnequalRadiiAsWritten) {
  // A polydisperse YADE export: every radius read bit for bit (the reader
  // neither rounds nor equalises them; the link model warns about them later).
  const std::string text = "#format x_y_z_r\n0.5 0.5 0.5 0.2\n1.5 1.5 1.5 0.35\n2.5 0.5 1.5 0.12345678901234567\n";
  const Packing p = parse_packing(text, "yade.txt", Eigen::Vector3d(3, 3, 3));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.r, (std::vector<double>{0.2, 0.35, 0.12345678901234567}));
  EXPECT_NEAR(p.packing_fraction(), 4 * M_PI / 3 * (0.008 + 0.042875 + std::pow(0.12345678901234567, 3)) / 27, 1e-16);
}

TEST(PackingIo, ReadsTheStudysPackingFile) {
  const Packing p = read_packing(std::string(LINKFEM_TEST_DATA) + "/yade_N100_s1.txt");
  ASSERT_EQ(p.size(), 100u);
  const double c = 8.72288293866482;  // from the file's header
  EXPECT_EQ(p.cell[0], c);
  EXPECT_NEAR(p.packing_fraction(), 4 * M_PI * 100 / (3 * c * c * c), 1e-14);
}

TEST(PackingIo, WriteThenReadIsExact) {
  Packing p;
  p.cell = Eigen::Vector3d(10.0 / 3.0, M_PI, std::sqrt(11.0));
  p.x = {{0.1, 1.0 / 7.0, 2.0 / 3.0}, {3.0, 3.1, 3.3}, {1e-17, 0.0, 2.9999999999999996}};
  p.r = {1.0 / 3.0, 0.2, std::sqrt(0.02)};
  const std::string path = linkfem::test::temp_path("packing_roundtrip.txt").string();
  write_packing(path, p);
  const Packing q = read_packing(path);
  EXPECT_EQ(q.cell, p.cell);
  ASSERT_EQ(q.size(), p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(q.x[i], p.x[i]);
    EXPECT_EQ(q.r[i], p.r[i]);
  }
  std::ifstream tmp(path + ".tmp");
  EXPECT_FALSE(tmp.good()) << "the temporary file was left behind";
}

TEST(PackingIo, ErrorsNameFileAndLine) {
  expect_error("# cell 4 4 4\n1 2 3\n", "f.txt:2", "expected 4 numbers");
  expect_error("# cell 4 4 4\n1 2 3 0.5 7\n", "f.txt:2", "expected 4 numbers");
  expect_error("# cell 4 4 4\n1 2 x 0.5\n", "f.txt:2:5", "expected a number for z");
  expect_error("# cell 4 4 4\n1 2 3 0.5\nnan 2 3 0.5\n", "f.txt:3", "not finite");
  expect_error("# cell 4 4 4\n1 2 inf 0.5\n", "f.txt:2", "not finite");
  expect_error("# cell 4 4 4\n1 2 3 0\n", "f.txt:2", "radius must be positive");
  expect_error("# cell 4 4 4\n1 2 3 -0.5\n", "f.txt:2", "radius must be positive");
  expect_error("# cell 4 4 4\n1 2 3 0.5\n1 2 4 0.5\n", "f.txt:3", "outside the cell");
  expect_error("# cell 4 4 4\n1 -0.1 3 0.5\n", "f.txt:2", "outside the cell");
  expect_error("# cell 4 4 4\n# nothing here\n", "f.txt", "no particles");
  expect_error("1 2 3 0.5\n", "f.txt", "no cell");
  expect_error("# cell 4 4\n1 2 3 0.5\n", "f.txt:1", "three positive cell sides");
  expect_error("# cell 4 -4 4\n1 2 3 0.5\n", "f.txt:1", "must be positive");
  expect_error("# cell 4 4 4\n1 2 3 0.5\n", "f.txt:1", "disagree", Eigen::Vector3d(4, 4, 5));
  expect_error("# cell 4 4 4\n1 2 3 0.5\n# cell 4 4 4\n", "f.txt:3", "header");
}

TEST(PackingIo, CoincidentParticlesAreAnError) {
  // Also across the periodic boundary: x = 0 and x = C − 1e-12 are one place.
  expect_error("# cell 4 4 4\n1 2 3 0.5\n2 2 2 0.5\n1 2 3 0.5\n", "f.txt:4", "line 2");
  expect_error("# cell 4 4 4\n0 2 3 0.5\n3.999999999999 2 3 0.5\n", "f.txt:3", "coincides");
  // 1e-6 apart is far above 1e-9 r: allowed.
  EXPECT_NO_THROW(parse_packing("# cell 4 4 4\n1 2 3 0.5\n1.000001 2 3 0.5\n", "f.txt"));
}

TEST(PackingIo, MissingFileIsAnError) {
  EXPECT_THROW(read_packing("/nonexistent/dir/p.txt"), InputError);
}
