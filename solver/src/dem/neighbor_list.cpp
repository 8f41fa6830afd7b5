// Neighbour search of DemSystem: cell binning + half Verlet list with skin (neighbor_list.hpp).
#include "fluidbed/solver/dem/system.hpp"
#include "fluidbed/solver/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace fluidbed::dem {

namespace {
/// Periodic binning needs at least this many cells across x so that the 3 neighbour cells of a
/// cell are distinct (no pair found twice).
constexpr int min_periodic_cells = 3;
}  // namespace

void DemSystem::build_neighbors() {
  const std::size_t n = p_.size();
  Particles& p = p_;
  const double W = config_.box_width;
  nl_.skin = config_.skin_ratio * 2.0 * max_radius_;
  const double skin = nl_.skin;
  if (config_.periodic_x) {
    for (std::size_t i = 0; i < n; ++i) p.x[i] -= W * std::floor(p.x[i] / W);
  }
  // cell grid in x-y: edge >= largest contact distance + skin
  const double cut = 2.0 * max_radius_ + skin;
  double xmin = 0, xmax = W, ymin = std::numeric_limits<double>::max(), ymax = -ymin;
  for (std::size_t i = 0; i < n; ++i) {
    ymin = std::min(ymin, p.y[i]);
    ymax = std::max(ymax, p.y[i]);
    if (!config_.periodic_x) {
      xmin = std::min(xmin, p.x[i]);
      xmax = std::max(xmax, p.x[i]);
    }
  }
  if (n == 0) ymin = ymax = 0;
  const int ncx = std::max(1, static_cast<int>((xmax - xmin) / cut));
  const int ncy = std::max(1, static_cast<int>((ymax - ymin) / cut));
  if (config_.periodic_x && ncx < min_periodic_cells) {
    std::ostringstream os;
    os << "dem: box_width = " << W << " m is too narrow for periodic_x: needs at least "
       << min_periodic_cells << " neighbour cells of " << cut << " m";
    throw std::invalid_argument(os.str());
  }
  const double inv_cx = ncx / std::max(xmax - xmin, cut);
  const double inv_cy = ncy / std::max(ymax - ymin, cut);
  std::vector<std::int32_t> cell_of(n);
  std::vector<std::int32_t> cell_start(static_cast<std::size_t>(ncx * ncy) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>((p.x[i] - xmin) * inv_cx), 0, ncx - 1);
    const int cy = std::clamp(static_cast<int>((p.y[i] - ymin) * inv_cy), 0, ncy - 1);
    cell_of[i] = cy * ncx + cx;
    ++cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 0; c + 1 < cell_start.size(); ++c) cell_start[c + 1] += cell_start[c];
  std::vector<std::int32_t> cell_items(n);
  {
    std::vector<std::int32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      cell_items[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
          static_cast<std::int32_t>(i);
  }
  // rows: two passes (count, fill), each row sorted by j
  const std::int64_t ni = static_cast<std::int64_t>(n);
  const std::int64_t par_min = config_.parallel_min_particles;
  std::vector<std::int32_t> count(n + 1, 0);
  PairList fresh;
  auto scan = [&](std::int64_t i, auto&& emit) {
    const int c = cell_of[static_cast<std::size_t>(i)];
    const int cx = c % ncx, cy = c / ncx;
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], Ri = p.radius[i];
    for (int oy = -1; oy <= 1; ++oy) {
      const int yy = cy + oy;
      if (yy < 0 || yy >= ncy) continue;
      for (int ox = -1; ox <= 1; ++ox) {
        int xx = cx + ox;
        double shift = 0.0;
        if (xx < 0 || xx >= ncx) {
          if (!config_.periodic_x) continue;
          shift = xx < 0 ? W : -W;  // j's image lies one width to the left (xx<0) or right
          xx = (xx + ncx) % ncx;
        }
        if (ncx == 1 && ox != 0) continue;
        const int cc = yy * ncx + xx;
        for (std::int32_t q = cell_start[static_cast<std::size_t>(cc)];
             q < cell_start[static_cast<std::size_t>(cc) + 1]; ++q) {
          const std::int32_t j = cell_items[static_cast<std::size_t>(q)];
          if (j <= i) continue;
          const double dx = xi - p.x[j] + shift, dy = yi - p.y[j], dz = zi - p.z[j];
          const double reach = Ri + p.radius[j] + skin;
          if (dx * dx + dy * dy + dz * dz < reach * reach) emit(j, shift);
        }
      }
    }
  };
#pragma omp parallel for schedule(static) if (ni >= par_min) num_threads(parallel::max_threads())
  for (std::int64_t i = 0; i < ni; ++i) {
    std::int32_t c = 0;
    scan(i, [&](std::int32_t, double) { ++c; });
    count[static_cast<std::size_t>(i) + 1] = c;
  }
  fresh.row_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) fresh.row_start[i + 1] = fresh.row_start[i] + count[i + 1];
  const std::size_t np = static_cast<std::size_t>(fresh.row_start[n]);
  fresh.j.resize(np);
  fresh.shift_x.resize(np);
  fresh.hx.assign(np, 0.0), fresh.hy.assign(np, 0.0), fresh.hz.assign(np, 0.0);
  // slot outputs of the force sweep (force_sweep.hpp): 3D only; planar keeps fx, fy, mz
  // allocated (zeros, written to checkpoints) but unused
  fresh.fx.assign(np, 0.0), fresh.fy.assign(np, 0.0), fresh.mz.assign(np, 0.0);
  if (config_.mode == Mode::full3d) {
    fresh.fz.assign(np, 0.0), fresh.mx.assign(np, 0.0), fresh.my.assign(np, 0.0);
  }
  const bool has_old = nl_.row_start.size() == n + 1;
#pragma omp parallel for schedule(static) if (ni >= par_min) num_threads(parallel::max_threads())
  for (std::int64_t i = 0; i < ni; ++i) {
    const std::size_t begin = static_cast<std::size_t>(fresh.row_start[i]);
    std::size_t k = begin;
    scan(i, [&](std::int32_t j, double shift) {
      fresh.j[k] = j;
      fresh.shift_x[k] = shift;
      ++k;
    });
    // sort the row by j (insertion sort: rows are short), keeping shift with j
    for (std::size_t a = begin + 1; a < k; ++a) {
      const std::int32_t jj = fresh.j[a];
      const double ss = fresh.shift_x[a];
      std::size_t b = a;
      while (b > begin && fresh.j[b - 1] > jj) {
        fresh.j[b] = fresh.j[b - 1];
        fresh.shift_x[b] = fresh.shift_x[b - 1];
        --b;
      }
      fresh.j[b] = jj;
      fresh.shift_x[b] = ss;
    }
    // carry the tangential history over: merge with the old row (both sorted by j)
    if (has_old) {
      std::size_t o = static_cast<std::size_t>(nl_.row_start[i]);
      const std::size_t o_end = static_cast<std::size_t>(nl_.row_start[i + 1]);
      for (std::size_t a = begin; a < k && o < o_end; ++a) {
        while (o < o_end && nl_.j[o] < fresh.j[a]) ++o;
        if (o < o_end && nl_.j[o] == fresh.j[a]) {
          fresh.hx[a] = nl_.hx[o], fresh.hy[a] = nl_.hy[o], fresh.hz[a] = nl_.hz[o];
        }
      }
    }
  }
  fresh.x0 = p.x, fresh.y0 = p.y, fresh.z0 = p.z;
  fresh.skin = skin;
  fresh.builds = nl_.builds + 1;
  nl_ = std::move(fresh);
  derive_pair_data();
  need_build_ = false;
}

void DemSystem::derive_pair_data() {
  halo_threads_ = 0;  // the threaded sweep's halo belongs to the list (find_halo)
  const std::size_t n = p_.size();
  PairList& nl = nl_;
  if (nl.row_start.size() != n + 1) return;
  const std::size_t np = nl.pairs();
  // incoming lists, in slot order (deterministic)
  nl.inc_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++nl.inc_start[static_cast<std::size_t>(nl.j[k]) + 1];
  for (std::size_t i = 0; i < n; ++i) nl.inc_start[i + 1] += nl.inc_start[i];
  nl.inc.resize(np);
  {
    std::vector<std::int32_t> fill(nl.inc_start.begin(), nl.inc_start.end() - 1);
    for (std::size_t k = 0; k < np; ++k)
      nl.inc[static_cast<std::size_t>(fill[static_cast<std::size_t>(nl.j[k])]++)] =
          static_cast<std::int32_t>(k);
  }
  nl.inc_pos.resize(np);
  for (std::size_t q = 0; q < np; ++q) nl.inc_pos[static_cast<std::size_t>(nl.inc[q])] = static_cast<std::int32_t>(q);
  for (auto* v : {&nl.ifx, &nl.ify, &nl.imz}) v->assign(np, 0.0);
  if (config_.mode == Mode::full3d)
    for (auto* v : {&nl.ifz, &nl.imx, &nl.imy}) v->assign(np, 0.0);
  nl.owner.resize(np);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = static_cast<std::size_t>(nl.row_start[i]);
         k < static_cast<std::size_t>(nl.row_start[i + 1]); ++k)
      nl.owner[k] = static_cast<std::int32_t>(i);
  // per-slot contact constants
  nl.kn.resize(np);
  nl.cn.resize(np);
  const Particles& p = p_;
  for (std::size_t i = 0; i < n; ++i) {
    for (auto k = static_cast<std::size_t>(nl.row_start[i]);
         k < static_cast<std::size_t>(nl.row_start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nl.j[k]);
      const ContactPairParams& cp = pair_params(p.species[i], p.species[j]);
      const double R_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double m_star = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      const ContactCoefficients c = contact_coefficients(cp, R_star, m_star);
      nl.kn[k] = c.kn;
      nl.cn[k] = c.cn;
    }
  }
}

}  // namespace fluidbed::dem
