// The energy-balance warning of a quasi-static run's summary
// (analysis/quasistatic_report.hpp): the links' own work may exceed
// w_ext − w_stored only by the trapezoidal sum's slack (3 %).
#include <gtest/gtest.h>

#include "analysis/quasistatic_report.hpp"

using namespace linkfem;

TEST(EnergyBalance, WarnsWhenTheLinksDissipateMoreThanThePathAllows) {
  StepResult r;
  r.dissipated = 4.0e-8;
  r.w_links = 6.0e-8;
  const std::string w = energy_balance_warning(r);
  EXPECT_NE(w.find("w_links = 6.000e-08 exceeds w_ext - w_stored = 4.000e-08 by 50 %"), std::string::npos) << w;
}

TEST(EnergyBalance, SilentWithinTheSlackAndWhenBelow) {
  StepResult r;
  r.dissipated = 4.0e-8;
  r.w_links = 4.1e-8;  // +2.5 %
  EXPECT_EQ(energy_balance_warning(r), "");
  r.w_links = 3.0e-8;  // a snap-back passed by a jump: less than dissipated
  EXPECT_EQ(energy_balance_warning(r), "");
  r.dissipated = 0;  // nothing dissipated (elastic)
  r.w_links = 1e-20;
  EXPECT_EQ(energy_balance_warning(r), "");
}
