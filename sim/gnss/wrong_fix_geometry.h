// The position effect of a wrong integer ambiguity fix, from satellite geometry. With the
// double-difference (DD) carrier model  phi = G b + lambda n  (rows G_s = (e_ref - e_s)^T, the
// reference satellite the highest one), fixing n + dn instead of n moves the weighted
// least-squares baseline by
//     offset = (G^T W G)^-1 G^T W lambda dn,
// W diagonal with w_s = 1 / (sigma0^2 / sin^2(el_s) + sigma0^2 / sin^2(el_ref)) (elevation
// weighting as in RTKLIB). The candidates a search would confuse with the truth are those whose
// lambda dn is best explained by a baseline change, i.e. with the smallest weighted residual
//     r^T W r,  r = (I - G (G^T W G)^-1 G^T W) lambda dn;
// RankWrongFixCandidates lists dn with one or two entries of +-1 in that order. Their offsets
// run from centimetres to metres and point mostly along the weak (often vertical) direction.
//
// Usage:
//   DdGeometry g = BuildDdGeometry(looks);                  // looks from a SkyModel, >= 5 satellites
//   auto ranked = RankWrongFixCandidates(g, 0.1903);
//   Eigen::Vector3d offset_W = ranked.front().offset_W;     // the "second-best" integer vector
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/gnss/sky_model.h"

namespace adt::gnss {

struct DdGeometry {
  Eigen::MatrixXd G;  // (n-1) x 3, W frame
  Eigen::VectorXd w;  // (n-1) diagonal weights
  bool valid = false;  // false with fewer than 5 satellites (4 DD rows needed for redundancy)
};

DdGeometry BuildDdGeometry(const std::vector<SatelliteLook>& looks);

// (G^T W G)^-1 G^T W y for a DD vector y in metres.
Eigen::Vector3d WlsOffset(const DdGeometry& g, const Eigen::VectorXd& y_m);

struct WrongFixCandidate {
  Eigen::VectorXi dn;           // integer change per DD row
  Eigen::Vector3d offset_W;     // WLS baseline change, m
  double weighted_residual = 0.0;
};

// Candidates with one or two non-zero entries (+-1), smallest weighted residual first; ties by
// offset norm. Empty if the geometry is not valid.
std::vector<WrongFixCandidate> RankWrongFixCandidates(const DdGeometry& g, double wavelength_m);

// The first ranked candidate whose offset norm is in [min_m, max_m]; `skip` candidates in band are
// passed over first (a random draw picks skip). Falls back to the best-ranked candidate if none is
// in band. offset zero if there are no candidates.
Eigen::Vector3d PickWrongFixOffset(const std::vector<WrongFixCandidate>& ranked, double min_m, double max_m,
                                   int skip);

}  // namespace adt::gnss
