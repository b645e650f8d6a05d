#pragma once
/// The `Load` records of `Analysis quasistatic`, one load segment each, applied
/// in file order from the state the previous one left:
///   Load uniaxial direction DX DY DZ strain EPS steps N   (or: angles PHI THETA, degrees)
///   Load shear plane NX NY NZ direction DX DY DZ strain GAMMA steps N   (or: angle A, degrees)
///   Load strain strain EXX EYY EZZ EYZ EZX EXY steps N
/// uniaxial: ε'_11 along d is driven to EPS, the other five frame stresses are 0.
/// shear: the engineering shear γ'_12 = 2ε'_12 of the frame e1' = d (slip
/// direction, in the plane), e2' = n (plane normal) is driven to GAMMA, the other
/// five frame stresses are 0; `angle A` means d = (cos A, sin A, 0),
/// n = (−sin A, cos A, 0). strain: all six global E prescribed. Targets are
/// absolute values of the driven component.
#include <vector>

#include "analysis/quasistatic.hpp"
#include "deck/record.hpp"

namespace linkfem {

/// Validates every record (InputError with file:line:col); at least one is required.
std::vector<LoadSegment> parse_load_records(const std::vector<Record>& records, const SourceLoc& analysis_loc);

}  // namespace linkfem
