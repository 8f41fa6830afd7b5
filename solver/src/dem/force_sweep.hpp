#pragma once
// The force sweep of DemSystem (internal to the DEM): four stages over structure-of-arrays data.
//   gather + evaluate  (evaluate_pairs): per neighbour-list slot, the geometry of the pair and
//                      the contact law (contact_model.hpp) in one vectorised loop; the force on
//                      i, the torque lever n x F_t and the spring go to the slot's own storage.
//   scatter + finish   (finish_particles): per particle, its own row's slots and its incoming
//                      slots summed in slot order, gravity, external force, the walls (the same
//                      law), the half kick and the checks.
// On several threads each thread sweeps its range of particles. Planar: in blocks, as on one
// thread, but the halo (particles with a pair in a row of an earlier range) is summed from
// incoming copies and finished after a barrier. 3D: each thread evaluates the slots of its
// rows, waits at a barrier and finishes its particles. Every slot is evaluated alone and every
// particle sums in a fixed order, so the result is bitwise the same for any thread count; the
// pair loop is compiled with -ffp-contract=off, so each instruction-set clone gives the same
// bits as the portable one.
#include "fluidbed/solver/dem/contact_geometry.hpp"
#include "fluidbed/solver/dem/contact_model.hpp"
#include "fluidbed/solver/dem/walls.hpp"

#include <climits>
#include <cstdint>

namespace fluidbed::dem::sweep {

inline constexpr int no_index = INT_MAX;

/// Everything the sweep reads and writes (raw pointers into the SoA arrays).
struct Data {
  // particles
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *fx, *fy, *fz, *tx, *ty, *tz;
  const double *fx_ext, *fy_ext, *fz_ext, *radius, *mass, *inv_mass, *inv_inertia;
  const int* species;
  // pair list
  const std::int32_t *row_start, *owner, *j, *inc_start, *inc, *inc_pos;
  const double *shift_x, *kn, *cn;
  double *hx, *hy, *hz;
  double *sfx, *sfy, *sfz, *smx, *smy, *smz;  // slot outputs: force on i, lever n x F_t
  double *ifx, *ify, *ifz, *imx, *imy, *imz;  // the same at inc_pos (read by the partner)
  double *afx, *afy, *amz;  // per particle: incoming sums of the sweep (zero between)
  // several threads, planar: per particle, 1 where a pair of it lies in a row of an earlier
  // range (its sums wait for the barrier); null on one thread
  const std::uint8_t* halo;
  // one species and one radius: the particle's constants and the pairs' kn, cn
  bool uniform;
  double R0, m0, inv_m0, inv_I0, kn0, cn0;
  // walls
  const WallPlane* walls;
  std::size_t nw;
  // all walls axis-aligned, one per direction: a particle with c_a - plus[a] >= R and
  // -c_a - minus[a] >= R on every axis touches none (exactly the test n . x - offset >= R)
  bool wall_box;
  double plus[3], minus[3];
  std::uint8_t* wall_flag;  ///< particle touched a wall at the last evaluation (history may be set)
  const ContactPairParams* wparams;
  double *whx, *why, *whz;  ///< wall springs [i * nw + w]; planar: xi = (whx, why), s = whz
  // contact constants per species pair
  const PairRatios* ratios;
  int ns;
  bool periodic, one_species, planar;
  double dt_hist, half, g, vmax2, overlap_ratio;
  bool kick;
};

struct Bad {
  int pair = no_index;      ///< smallest slot with a bad overlap
  int particle = no_index;  ///< smallest particle with a bad wall overlap, speed or NaN
};

/// 3D, on several threads: stages gather + evaluate on slots [k0, k1) into the slot outputs
/// and their incoming copies. Returns the smallest slot whose overlap is beyond the limit (or at
/// zero distance), or no_index.
int evaluate_pairs(const Data& d, std::int32_t k0, std::int32_t k1);

/// Stages scatter + finish on particles [b, e), after the barrier: 3D, every slot evaluated
/// (evaluate_pairs); planar, halo particles whose own sums sweep_block left in afx, afy, amz and
/// whose incoming slots it copied to inc_pos.
void finish_particles(const Data& d, std::int64_t b, std::int64_t e, Bad& bad);

/// Particles [b, e) of one thread's range (rows in order, the range's rows < b already swept):
/// the pair stage of their rows into `buffer` (3 x their slot count doubles, in L1), then
/// scatter + finish. with_halo (several threads, planar; d.halo set): a halo particle's
/// incoming slots go to their copies at inc_pos and the particle is left for finish_particles
/// after the barrier, with its own row's sums in afx, afy, amz. Without it, neither the block's
/// particles nor its slots' partners may be halo particles.
void sweep_block(const Data& d, std::int64_t b, std::int64_t e, Bad& bad, double* buffer,
                 bool with_halo = false);

/// The instruction set the pair stage runs with on this machine ("avx512f", "avx2", "default").
const char* pair_kernel_isa();

}  // namespace fluidbed::dem::sweep
