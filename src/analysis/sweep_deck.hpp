#pragma once
/// The sweep as a deck (`Analysis sweep`): the Analysis record's scalars and the
/// `Sweep` records' lists, read into the SweepOptions that `linkfem sweep` fills
/// from its command line (src/app/sweep_command.cpp):
///
///   Analysis sweep csv "sweep.csv" kn 1 radius 1 [cache "DIR"] [threads T] [count_modes]
///   Sweep n 200 400  seeds 1 2 3        # generated packings, or
///   Sweep packings "a.txt" "b.txt"      # packing files (relative to the deck)
///   Sweep ratio 1.05 1.3  ksr 0.1 1 10
///
/// Each list key (n, seeds, packings, ratio, ksr) takes one or more values and
/// may stand in any Sweep record, once per deck.
#include <vector>

#include "analysis/sweep.hpp"
#include "deck/params.hpp"
#include "deck/record.hpp"

namespace linkfem {

/// Parameters of the `Analysis sweep` record.
ParamSpec sweep_analysis_params();

/// Validate the Analysis record's values and the Sweep records (InputError with
/// file:line:col). Packing files are resolved against `deck_dir` and must
/// exist. `csv` and `cache_dir` are left relative to the output folder (the
/// runner knows it; `-o` may change it).
SweepOptions sweep_options_from_deck(const ParamValues& analysis, const std::vector<Record>& sweep_records,
                                     const std::string& deck_dir);

}  // namespace linkfem
