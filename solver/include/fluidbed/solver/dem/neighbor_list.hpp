#pragma once
// Neighbour search: cell binning in x-y (cell edge >= largest contact distance + skin) and a
// half Verlet list (j > i) in CSR form, rebuilt when a particle moved more than skin/2 since the
// last build (O(N) per build and per check). Each pair slot carries its tangential history,
// which survives rebuilds (matched by (i, j) in the sorted rows), its contact constants and
// its force output; an incoming list (per particle p, the slots where p is the partner j, in
// slot order) lets the force gather run over particles without races and in a fixed summation
// order, so the result is bitwise independent of the number of threads (system.hpp).
#include <cstdint>
#include <vector>

namespace fluidbed::dem {

struct PairList {
  std::vector<std::int32_t> row_start;  ///< CSR rows by i, size N+1
  std::vector<std::int32_t> j;          ///< partner (j > i)
  std::vector<std::int32_t> owner;      ///< the row's particle i of each slot (derived)
  std::vector<double> shift_x;          ///< periodic image shift added to x_i - x_j [m]
  /// tangential displacement xi (history) [m]. Planar mode: xi = (hx, hy) and hz = s, the
  /// signed length of xi along the tangent t = (-n_y, n_x) of the step that stored it
  /// (xi = s t), so the rotation of the spring needs no square root.
  std::vector<double> hx, hy, hz;
  // per-pair outputs of the last force sweep, 3D on several threads only: force on i, and
  // n x F_t (torque lever). The planar sweep keeps a block's outputs in a buffer; the arrays
  // stay allocated (zeros) and in the checkpoint.
  std::vector<double> fx, fy, fz;
  std::vector<double> mx, my, mz;
  // incoming: inc[inc_start[p] .. inc_start[p+1]) = the slots whose partner j is p, ascending;
  // inc_pos[k] = the position of slot k in inc (derived). The threaded sweep writes a slot's
  // outputs a second time at inc_pos (ifx, ify, ifz, imx, imy, imz), so that a particle reads
  // its incoming pairs contiguously: every slot in 3D, the halo's slots in planar mode.
  std::vector<std::int32_t> inc_start, inc, inc_pos;
  std::vector<double> ifx, ify, ifz, imx, imy, imz;
  // contact constants of the slot's pair (derived from radii, masses and species, rebuilt
  // with the list and on checkpoint load): F_ne = kn delta^(3/2), eta_n = cn delta^(1/4), i.e.
  // kn = 4/3 E* sqrt(R*), cn = c sqrt(2 E* sqrt(R*) m*)
  std::vector<double> kn, cn;
  // positions at the last build (displacement criterion)
  std::vector<double> x0, y0, z0;
  double skin = 0;  ///< [m]
  std::int64_t builds = 0;

  std::size_t pairs() const { return j.size(); }
};

}  // namespace fluidbed::dem
