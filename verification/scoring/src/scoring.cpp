#include "fluidbed/verification/scoring.hpp"

#include "fluidbed/solver/coupling/voidage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fluidbed::verification {

namespace {

void require_same_size(std::size_t a, std::size_t b, const char* what) {
  if (a != b)
    throw std::invalid_argument(std::string(what) + ": series of different lengths (" +
                                std::to_string(a) + " and " + std::to_string(b) + ")");
}

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

}  // namespace

LinearFit fit_line(std::span<const double> x, std::span<const double> y) {
  require_same_size(x.size(), y.size(), "fit_line");
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument("fit_line: needs at least 2 points, got " + std::to_string(n));
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(n);
  my /= double(n);
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0)) throw std::invalid_argument("fit_line: all x values are equal");
  LinearFit f;
  f.n = static_cast<int>(n);
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (f.intercept + f.slope * x[i]);
    ss_res += r * r;
  }
  f.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  f.slope_stderr = n > 2 ? std::sqrt(ss_res / double(n - 2) / sxx) : 0.0;
  return f;
}

SurfaceSlope surface_slope(std::span<const double> t, std::span<const double> H, double t_step,
                           double dH_predicted, const SlopeWindowOptions& o) {
  require_same_size(t.size(), H.size(), "surface_slope");
  const int n = static_cast<int>(t.size());
  if (!(o.fraction > 0 && o.fraction <= 1))
    throw std::invalid_argument("surface_slope: fraction must lie in (0, 1]");
  if (dH_predicted == 0) throw std::invalid_argument("surface_slope: predicted change is 0");
  const double eps_t = 1e-9 * std::max(1.0, std::abs(t_step));
  SurfaceSlope s;
  // H0: mean of up to `smooth` samples at or before the step.
  double sum = 0;
  int cnt = 0;
  for (int i = n - 1; i >= 0 && cnt < std::max(1, o.smooth); --i)
    if (t[idx(i)] <= t_step + eps_t) {
      sum += H[idx(i)];
      ++cnt;
    }
  int begin = 0;
  while (begin < n && t[idx(begin)] < t_step + o.skip - eps_t) ++begin;
  if (begin >= n) throw std::invalid_argument("surface_slope: no samples after the step");
  s.H0 = cnt ? sum / cnt : H[idx(begin)];
  const int half = std::max(0, o.smooth / 2);
  const double sign = dH_predicted > 0 ? 1.0 : -1.0;
  const double target = o.fraction * std::abs(dH_predicted);
  int end = n - 1;
  for (int k = begin; k < n; ++k) {
    const int lo = std::max(begin, k - half), hi = std::min(n - 1, k + half);
    double m = 0;
    for (int i = lo; i <= hi; ++i) m += H[idx(i)];
    m /= double(hi - lo + 1);
    if (sign * (m - s.H0) >= target) {
      end = k;
      s.reached = true;
      break;
    }
  }
  if (end - begin + 1 < o.min_points) end = std::min(n - 1, begin + o.min_points - 1);
  if (end - begin + 1 < std::max(2, o.min_points))
    throw std::invalid_argument("surface_slope: only " + std::to_string(end - begin + 1) +
                                " samples in the window, need " + std::to_string(o.min_points));
  s.fit = fit_line(t.subspan(idx(begin), idx(end - begin + 1)),
                   H.subspan(idx(begin), idx(end - begin + 1)));
  s.t_begin = t[idx(begin)];
  s.t_end = t[idx(end)];
  return s;
}

double bed_height_at(double eps, double n_particles, double particle_volume, double width,
                     double depth) {
  if (!(eps < 1)) throw std::invalid_argument("bed_height_at: eps must be below 1");
  return n_particles * particle_volume / (width * depth * (1.0 - eps));
}

SteadyStats steady_stats(std::span<const double> t, std::span<const double> eps_bed,
                         std::span<const double> eps_std, std::span<const double> H,
                         double t_begin, double t_end) {
  require_same_size(t.size(), eps_bed.size(), "steady_stats");
  require_same_size(t.size(), eps_std.size(), "steady_stats");
  require_same_size(t.size(), H.size(), "steady_stats");
  std::vector<double> tt, hh;
  SteadyStats s;
  double sum = 0, sum2 = 0, sstd = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t_begin || t[i] > t_end) continue;
    sum += eps_bed[i];
    sum2 += eps_bed[i] * eps_bed[i];
    sstd += eps_std[i];
    tt.push_back(t[i]);
    hh.push_back(H[i]);
  }
  s.n = static_cast<int>(tt.size());
  if (s.n < 2)
    throw std::invalid_argument("steady_stats: fewer than 2 samples in [" +
                                std::to_string(t_begin) + ", " + std::to_string(t_end) + "] s");
  s.eps_mean = sum / s.n;
  s.eps_time_std = std::sqrt(std::max(0.0, sum2 / s.n - s.eps_mean * s.eps_mean));
  s.eps_space_std = sstd / s.n;
  s.H_drift = fit_line(tt, hh).slope;
  return s;
}

// ---------------------------------------------------------------------------- regime

std::vector<double> row_solid_fraction(const VoidageField& f) {
  if (f.nx <= 0 || f.ny <= 0 || f.eps.size() != idx(f.nx * f.ny))
    throw std::invalid_argument("voidage field: eps has " + std::to_string(f.eps.size()) +
                                " values for " + std::to_string(f.nx) + " x " +
                                std::to_string(f.ny) + " cells");
  std::vector<double> phi(idx(f.ny), 0.0);
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) phi[idx(j)] += 1.0 - f.eps[idx(j * f.nx + i)];
    phi[idx(j)] /= f.nx;
  }
  return phi;
}

FieldAnalysis find_bubbles(const VoidageField& f, const BubbleOptions& o) {
  const auto phi = row_solid_fraction(f);
  FieldAnalysis a;
  int top = -1;
  for (int j = 0; j < f.ny; ++j)
    if (phi[idx(j)] > o.occupied_phi) top = j;
  a.bed_rows = std::max(0, static_cast<int>(std::floor(o.bed_top_fraction * (top + 1))));
  const int nb = a.bed_rows * f.nx;
  if (nb == 0) return a;
  double sum = 0, sum2 = 0;
  for (int c = 0; c < nb; ++c) {
    sum += f.eps[idx(c)];
    sum2 += f.eps[idx(c)] * f.eps[idx(c)];
  }
  a.eps_mean = sum / nb;
  a.eps_std = std::sqrt(std::max(0.0, sum2 / nb - a.eps_mean * a.eps_mean));
  // The noise floor: median and scaled median absolute deviation of the bed cells
  // (1.4826 MAD = sigma for Gaussian noise).
  std::vector<double> cells(f.eps.begin(), f.eps.begin() + nb);
  const auto median_of = [](std::vector<double>& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  const double median = median_of(cells);
  for (double& e : cells) e = std::abs(e - median);
  constexpr double mad_to_sigma = 1.4826;
  const double sigma = mad_to_sigma * median_of(cells);
  a.threshold = std::max(std::min(a.eps_mean + o.above_mean, o.absolute),
                         median + o.noise_sigmas * sigma);
  const double threshold = a.threshold;
  std::vector<int> label(idx(nb), -1);
  std::vector<int> stack;
  int next = 0;
  for (int c0 = 0; c0 < nb; ++c0) {
    if (label[idx(c0)] >= 0 || !(f.eps[idx(c0)] > threshold)) continue;
    Bubble b;
    double sx = 0, sy = 0;
    stack.assign(1, c0);
    label[idx(c0)] = next;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c % f.nx, j = c / f.nx;
      ++b.cells;
      sx += (i + 0.5) * f.dx;
      sy += (j + 0.5) * f.dy;
      b.eps_max = std::max(b.eps_max, f.eps[idx(c)]);
      const int nbrs[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& q : nbrs) {
        if (q[0] < 0 || q[0] >= f.nx || q[1] < 0 || q[1] >= a.bed_rows) continue;
        const int cq = q[1] * f.nx + q[0];
        if (label[idx(cq)] >= 0 || !(f.eps[idx(cq)] > threshold)) continue;
        label[idx(cq)] = next;
        stack.push_back(cq);
      }
    }
    ++next;
    if (b.cells < o.min_cells) continue;
    b.x = sx / b.cells;
    b.y = sy / b.cells;
    a.bubbles.push_back(b);
  }
  return a;
}

namespace {

struct TrackCount {
  int rising = 0;
  double speed_sum = 0;  ///< sum of the rising tracks' mean speeds [m/s]
};

/// Greedy nearest matching of each snapshot's bubbles to the tracks open after the previous
/// snapshot; bubbles[k] is matched as if seen at t[k].
TrackCount track_bubbles(const std::vector<std::vector<Bubble>>& bubbles,
                         std::span<const double> t, double dx, double dy,
                         const BubbleOptions& o) {
  struct Track {
    double y0, t0, x, y, t;
    int count;
    bool open;
  };
  std::vector<Track> tracks;
  for (std::size_t k = 0; k < bubbles.size(); ++k) {
    const auto& bs = bubbles[k];
    const double dt_snap = k > 0 ? t[k] - t[k - 1] : 0.0;
    const double max_jump = std::min(
        o.max_jump_cells, o.jitter_cells + o.max_rise_speed * std::max(0.0, dt_snap) / dy);
    std::vector<char> used(bs.size(), 0);
    for (auto& tr : tracks) {
      if (!tr.open) continue;
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t b = 0; b < bs.size(); ++b) {
        if (used[b]) continue;
        const double ddx = (bs[b].x - tr.x) / dx, ddy = (bs[b].y - tr.y) / dy;
        const double d = std::hypot(ddx, ddy);
        if (ddy < -1.0 || d > max_jump) continue;
        if (d < best_d) {
          best_d = d;
          best = static_cast<int>(b);
        }
      }
      if (best < 0) {
        tr.open = false;
        continue;
      }
      used[idx(best)] = 1;
      tr.x = bs[idx(best)].x;
      tr.y = bs[idx(best)].y;
      tr.t = t[k];
      ++tr.count;
    }
    for (std::size_t b = 0; b < bs.size(); ++b)
      if (!used[b]) tracks.push_back({bs[b].y, t[k], bs[b].x, bs[b].y, t[k], 1, true});
  }
  TrackCount c;
  for (const auto& tr : tracks) {
    if (tr.count < o.min_track_snapshots || tr.y - tr.y0 < o.min_rise_cells * dy) continue;
    ++c.rising;
    if (tr.t > tr.t0) c.speed_sum += (tr.y - tr.y0) / (tr.t - tr.t0);
  }
  return c;
}

}  // namespace

RegimeResult classify_regime(std::span<const VoidageField> snaps, const BubbleOptions& o) {
  RegimeResult r;
  r.snapshots = static_cast<int>(snaps.size());
  if (snaps.empty()) return r;
  std::vector<std::vector<Bubble>> bubbles;
  std::vector<double> t;
  int with = 0;
  double sum_mean = 0, sum_std = 0;
  for (const auto& f : snaps) {
    auto a = find_bubbles(f, o);
    sum_mean += a.eps_mean;
    sum_std += a.eps_std;
    r.bubble_detections += static_cast<int>(a.bubbles.size());
    if (!a.bubbles.empty()) ++with;
    bubbles.push_back(std::move(a.bubbles));
    t.push_back(f.t);
  }
  const double dx = snaps.front().dx, dy = snaps.front().dy;
  const auto real = track_bubbles(bubbles, t, dx, dy, o);
  r.rising_tracks = real.rising;
  r.mean_rise_speed = real.rising ? real.speed_sum / real.rising : 0.0;
  // The chance level: the same bubbles in reversed time. A rising bubble runs down then and
  // is not counted; voids that come and go at random places match as often either way.
  std::vector<std::vector<Bubble>> reversed(bubbles.rbegin(), bubbles.rend());
  std::vector<double> t_reversed;
  for (auto it = t.rbegin(); it != t.rend(); ++it) t_reversed.push_back(t.back() - *it + t.front());
  r.chance_tracks = track_bubbles(reversed, t_reversed, dx, dy, o).rising;
  r.snapshots_with_bubbles = double(with) / double(snaps.size());
  r.eps_mean = sum_mean / double(snaps.size());
  r.eps_std = sum_std / double(snaps.size());
  r.bubbling = r.rising_tracks - (o.subtract_chance ? r.chance_tracks : 0) >= o.min_rising_tracks;
  return r;
}

// ---------------------------------------------------------------------------- rain-down

std::vector<char> plug_members(std::span<const double> x, std::span<const double> y,
                               std::span<const double> R, double width, bool periodic_x,
                               double top, double gap) {
  require_same_size(x.size(), y.size(), "plug_members");
  require_same_size(x.size(), R.size(), "plug_members");
  const std::size_t n = x.size();
  std::vector<char> member(n, 0);
  if (n == 0) return member;
  const double R_max = *std::max_element(R.begin(), R.end());
  const double reach = 2.0 * R_max * (1.0 + gap);
  if (!(width > 0) || !(reach > 0)) throw std::invalid_argument("plug_members: width and R must be positive");
  // Cell list in x and y: neighbours of a particle lie in the 3 x 3 cells around its own.
  const int nx = std::max(1, static_cast<int>(width / reach));
  double y_min = y[0], y_max = y[0];
  for (double v : y) y_min = std::min(y_min, v), y_max = std::max(y_max, v);
  const int ny = std::max(1, static_cast<int>((y_max - y_min) / reach) + 1);
  const double cx = width / nx;
  auto cell_x = [&](double v) { return std::clamp(static_cast<int>(v / cx), 0, nx - 1); };
  auto cell_y = [&](double v) { return std::clamp(static_cast<int>((v - y_min) / reach), 0, ny - 1); };
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx * ny));
  for (std::size_t i = 0; i < n; ++i)
    cells[static_cast<std::size_t>(cell_y(y[i]) * nx + cell_x(x[i]))].push_back(i);
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (y[i] + R[i] >= top - 2.0 * R[i] * gap) {
      member[i] = 1;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const std::size_t a = queue.back();
    queue.pop_back();
    const int ia = cell_x(x[a]), ja = cell_y(y[a]);
    for (int dj = -1; dj <= 1; ++dj) {
      const int j = ja + dj;
      if (j < 0 || j >= ny) continue;
      for (int di = -1; di <= 1; ++di) {
        int i = ia + di;
        if (periodic_x) i = (i + nx) % nx;
        else if (i < 0 || i >= nx) continue;
        for (std::size_t b : cells[static_cast<std::size_t>(j * nx + i)]) {
          if (member[b]) continue;
          double dx = std::abs(x[a] - x[b]);
          if (periodic_x) dx = std::min(dx, width - dx);
          const double dy = y[a] - y[b], lim = (R[a] + R[b]) * (1.0 + gap);
          if (dx * dx + dy * dy <= lim * lim) {
            member[b] = 1;
            queue.push_back(b);
          }
        }
      }
    }
  }
  return member;
}

PlugState plug_state(std::span<const double> y, std::span<const double> R,
                     std::span<const char> members, double width, double depth, double top,
                     double slab) {
  require_same_size(y.size(), R.size(), "plug_state");
  require_same_size(y.size(), members.size(), "plug_state");
  if (!(slab > 0) || !(width > 0) || !(depth > 0))
    throw std::invalid_argument("plug_state: slab, width and depth must be positive");
  PlugState st;
  double y_low = top;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (members[i]) {
      ++st.members;
      st.volume += 4.0 / 3.0 * std::numbers::pi * R[i] * R[i] * R[i];
      y_low = std::min(y_low, y[i] - R[i]);
    }
  if (st.members == 0) return st;
  const int n_slabs = std::max(1, static_cast<int>(std::ceil((top - y_low) / slab)));
  std::vector<double> phi(static_cast<std::size_t>(n_slabs), 0.0);  // k = 0 at the top
  const double slab_volume = width * depth * slab;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!members[i]) continue;
    const int k_hi = std::clamp(static_cast<int>((top - (y[i] + R[i])) / slab), 0, n_slabs - 1);
    const int k_lo = std::clamp(static_cast<int>((top - (y[i] - R[i])) / slab), 0, n_slabs - 1);
    for (int k = k_hi; k <= k_lo; ++k)
      phi[static_cast<std::size_t>(k)] +=
          coupling::sphere_slab_volume(y[i], R[i], top - (k + 1) * slab, top - k * slab) / slab_volume;
  }
  const double densest = *std::max_element(phi.begin(), phi.end());
  int edge = 0;  // slabs 0 .. edge-1 are the plug
  while (edge < n_slabs && phi[static_cast<std::size_t>(edge)] >= 0.5 * densest) ++edge;
  int first = 1, last = edge - 2;  // leave out the grid row and the part-filled lowest slab
  if (last < first) first = 0, last = edge - 1;
  for (int k = first; k <= last; ++k) st.phi_interior += phi[static_cast<std::size_t>(k)];
  st.interior_slabs = last - first + 1;
  st.phi_interior /= st.interior_slabs;
  st.thickness = st.volume / (width * depth * st.phi_interior);
  return st;
}

RainDownMeasure rain_down_interface(std::span<const double> t,
                                    std::span<const std::optional<double>> edge, double t_drop,
                                    double top, double lo, double hi) {
  require_same_size(t.size(), edge.size(), "rain_down_interface");
  RainDownMeasure m;
  std::size_t k0 = 0;
  while (k0 < t.size() && t[k0] < t_drop) ++k0;
  if (k0 >= t.size() || !edge[k0])
    throw std::invalid_argument("rain_down_interface: no plug at the velocity drop");
  const double e0 = *edge[k0];
  m.H_plug0 = top - e0;
  std::vector<double> tt, ee;
  std::size_t k = k0;
  for (; k < t.size(); ++k) {
    if (!edge[k]) break;
    const double consumed = (*edge[k] - e0) / m.H_plug0;
    if (consumed >= lo && consumed <= hi) {
      tt.push_back(t[k]);
      ee.push_back(*edge[k]);
    }
  }
  if (k < t.size()) {
    m.detached = true;
    m.t_detach = 0.5 * (t[k] + t[k - 1]) - t_drop;  // between the last sample with a plug and the first without
    m.speed_paper = m.H_plug0 / m.t_detach;
  }
  m.points = static_cast<int>(tt.size());
  if (tt.size() >= 2 && tt.front() < tt.back()) m.tracked = fit_line(tt, ee);
  return m;
}

// --------------------------------------------------------------- fluidization curve

std::vector<CurveLevel> curve_levels(std::span<const double> t, std::span<const double> U_in,
                                     std::span<const double> dp, std::span<const double> eps_bed,
                                     double window_fraction) {
  constexpr double same_level = 1e-9;  // relative change of U_in that starts a new level
  std::vector<CurveLevel> levels;
  const std::size_t n = std::min({t.size(), U_in.size(), dp.size(), eps_bed.size()});
  std::size_t begin = 0;
  double U_top = 0;
  for (std::size_t i = 0; i < n; ++i) U_top = std::max(U_top, U_in[i]);
  bool rising = true;
  for (std::size_t i = 1; i <= n; ++i) {
    if (i < n && std::abs(U_in[i] - U_in[begin]) <= same_level * std::max(std::abs(U_in[begin]), 1e-300))
      continue;
    // Samples [begin, i) hold U_in[begin]; the window is its last window_fraction.
    CurveLevel L;
    L.U = U_in[begin];
    L.t_begin = t[begin];
    L.t_end = t[i - 1];
    L.up = rising;
    if (L.U >= U_top) rising = false;
    const double t_from = L.t_end - window_fraction * (L.t_end - L.t_begin);
    std::vector<double> w;
    double eps_sum = 0;
    for (std::size_t k = begin; k < i; ++k)
      if (t[k] >= t_from - 1e-12) {
        w.push_back(dp[k]);
        eps_sum += eps_bed[k];
      }
    L.samples = static_cast<int>(w.size());
    if (!w.empty()) {
      double sum = 0;
      for (double v : w) sum += v;
      L.dp = sum / static_cast<double>(w.size());
      L.eps_bed = eps_sum / static_cast<double>(w.size());
      const std::size_t h = w.size() / 2;
      if (h >= 1) {
        double a = 0, b = 0;
        for (std::size_t k = 0; k < h; ++k) a += w[k];
        for (std::size_t k = w.size() - h; k < w.size(); ++k) b += w[k];
        L.drift = L.dp != 0 ? (b - a) / static_cast<double>(h) / L.dp : 0.0;
      }
    }
    levels.push_back(L);
    begin = i;
  }
  return levels;
}

CurveReading read_curve(std::span<const CurveLevel> levels, bool up, double W, double packed_max,
                        double fluidized_min, const std::function<double(double)>& shape,
                        const std::function<double(double)>& inverse) {
  CurveReading r;
  double sxy = 0, sxx = 0, plateau_sum = 0;
  std::vector<double> xs, ys, plateau_dp;
  for (const auto& L : levels) {
    if (L.up != up || L.samples == 0) continue;
    if (L.U > 0 && L.U <= packed_max) {
      const double x = W * shape(L.U);
      sxy += x * L.dp;
      sxx += x * x;
      xs.push_back(x);
      ys.push_back(L.dp);
    } else if (L.U >= fluidized_min) {
      plateau_sum += L.dp;
      plateau_dp.push_back(L.dp);
    }
  }
  r.packed_points = static_cast<int>(xs.size());
  r.plateau_points = static_cast<int>(plateau_dp.size());
  if (sxx > 0) {
    r.scale = sxy / sxx;
    double mean = 0;
    for (double y : ys) mean += y / static_cast<double>(ys.size());
    double ss_res = 0, ss_tot = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      ss_res += (ys[k] - r.scale * xs[k]) * (ys[k] - r.scale * xs[k]);
      ss_tot += (ys[k] - mean) * (ys[k] - mean);
    }
    r.packed_r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  }
  if (!plateau_dp.empty()) {
    r.plateau = plateau_sum / static_cast<double>(plateau_dp.size());
    for (double v : plateau_dp) r.plateau_spread = std::max(r.plateau_spread, std::abs(v - r.plateau));
  }
  if (r.scale > 0 && r.plateau > 0 && W > 0) r.u_mf = inverse(r.plateau / (r.scale * W));
  return r;
}

// ---------------------------------------------------------------------------- scores

Score score_relative(double measured, double theory, double tolerance) {
  Score s{measured, theory, 0, tolerance, true, false, false};
  s.error = theory != 0 ? std::abs(measured - theory) / std::abs(theory)
                        : std::numeric_limits<double>::infinity();
  s.pass = std::isfinite(measured) && s.error <= tolerance;
  return s;
}

Score score_below(double measured, double bound) {
  Score s{measured, bound, std::max(0.0, measured - bound), 0.0, false, true, false};
  s.pass = std::isfinite(measured) && measured < bound;
  return s;
}

Score score_absolute(double measured, double theory, double tolerance) {
  Score s{measured, theory, std::abs(measured - theory), tolerance, false, false, false};
  s.pass = std::isfinite(measured) && s.error <= tolerance;
  return s;
}

}  // namespace fluidbed::verification
