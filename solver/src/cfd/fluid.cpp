// Volume-averaged fluid, Eqs. (4)-(5): see fluid.hpp for the equations and the scheme.
#include "fluidbed/solver/cfd/fluid.hpp"
#include "fluidbed/solver/instability.hpp"
#include "../target_clones.hpp"

#include <algorithm>
#include <tuple>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/range_error.hpp"

namespace fluidbed::cfd {
namespace {

using theory::Bounds;
using theory::require_in_range;

constexpr double infinity = std::numeric_limits<double>::infinity();
/// Largest accepted cell count per direction (keeps int indices far from overflow) [-].
constexpr double max_cells_per_direction = 1e5;
/// Half of a cell: boundary faces' momentum control volume is the half cell [-].
constexpr double half = 0.5;
/// Weight of each of the four cells around a cell corner (corner voidage = their mean) [-].
constexpr double quarter = 0.25;
/// CG relative tolerance bounds: below the lower one double precision cannot go.
constexpr double cg_tolerance_min = 1e-15;
constexpr double cg_tolerance_max = 1e-8;
/// Gravity component along y [m s^-2] (g = (0, -9.81)).
constexpr double gravity_y = -theory::g;

std::string cell_name(int i, int j) {
  return "cell (" + std::to_string(i) + ", " + std::to_string(j) + ")";
}

std::string number(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

}  // namespace

FluidSolver::FluidSolver(FluidGrid grid, FluidProperties props, SideWall side_wall,
                         PressureSolverKind pressure_solver)
    : grid_(grid),
      props_(props),
      side_wall_(side_wall),
      solver_kind_(pressure_solver),
      row_blocks_(grid.nx <= max_row_block_cells) {
  require_in_range("grid.nx", grid_.nx, 1, max_cells_per_direction, "cells");
  require_in_range("grid.ny", grid_.ny, 1, max_cells_per_direction, "cells");
  require_in_range("grid.width", grid_.width, 0.0, infinity, "m", Bounds::open_open);
  require_in_range("grid.height", grid_.height, 0.0, infinity, "m", Bounds::open_open);
  require_in_range("grid.depth", grid_.depth, 0.0, infinity, "m", Bounds::open_open);
  require_in_range("fluid.rho", props_.rho, 0.0, infinity, "kg/m^3", Bounds::open_open);
  require_in_range("fluid.mu", props_.mu, 0.0, infinity, "Pa s", Bounds::open_open);

  const int n = grid_.cells();
  u_.assign(grid_.x_faces(), 0.0);
  v_.assign(grid_.y_faces(), 0.0);
  p_.assign(n, 0.0);
  eps_.assign(n, 1.0);
  eps_fx_old_.assign(grid_.x_faces(), 1.0);
  eps_fx_new_.assign(grid_.x_faces(), 1.0);
  eps_fy_old_.assign(grid_.y_faces(), 1.0);
  eps_fy_new_.assign(grid_.y_faces(), 1.0);
  a_u_.assign(grid_.x_faces(), 0.0);
  a_v_.assign(grid_.y_faces(), 0.0);
  ustar_.assign(grid_.x_faces(), 0.0);
  vstar_.assign(grid_.y_faces(), 0.0);
  t_x_.assign(grid_.x_faces(), 0.0);
  t_y_.assign(grid_.y_faces(), 0.0);
  rhs_.setZero(n);
  solution_.setZero(n);
  residual_work_.setZero(n);
  pcg_q_.setZero(n);
  diag_.assign(static_cast<std::size_t>(n), 0.0);

  // Fixed pattern of the pressure matrix: diagonal plus one pair per face between two cells.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(5 * n));
  for (int c = 0; c < n; ++c) triplets.emplace_back(c, c, 1.0);
  const int nx = grid_.nx, ny = grid_.ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < grid_.x_faces_per_row(); ++i) {
      const int l = left_cell_of_xface(i), r = right_cell_of_xface(i);
      if (l < 0 || r < 0 || l == r) continue;
      triplets.emplace_back(cell(l, j), cell(r, j), 0.0);
      triplets.emplace_back(cell(r, j), cell(l, j), 0.0);
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      triplets.emplace_back(cell(i, j - 1), cell(i, j), 0.0);
      triplets.emplace_back(cell(i, j), cell(i, j - 1), 0.0);
    }
  matrix_.resize(n, n);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();

  diag_index_.resize(n);
  for (int c = 0; c < n; ++c) diag_index_[c] = matrix_index(c, c);
  x_off_lr_.assign(grid_.x_faces(), -1);
  x_off_rl_.assign(grid_.x_faces(), -1);
  y_off_lr_.assign(grid_.y_faces(), -1);
  y_off_rl_.assign(grid_.y_faces(), -1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < grid_.x_faces_per_row(); ++i) {
      const int l = left_cell_of_xface(i), r = right_cell_of_xface(i);
      if (l < 0 || r < 0 || l == r) continue;
      x_off_lr_[xface(i, j)] = matrix_index(cell(l, j), cell(r, j));
      x_off_rl_[xface(i, j)] = matrix_index(cell(r, j), cell(l, j));
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      y_off_lr_[yface(i, j)] = matrix_index(cell(i, j - 1), cell(i, j));
      y_off_rl_[yface(i, j)] = matrix_index(cell(i, j), cell(i, j - 1));
    }
}

long FluidSolver::matrix_index(int row, int col) const {
  const int* inner = matrix_.innerIndexPtr();
  const int* outer = matrix_.outerIndexPtr();
  const int* begin = inner + outer[col];
  const int* end = inner + outer[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) throw std::logic_error("pressure matrix pattern lacks an entry");
  return static_cast<long>(it - inner);
}

int FluidSolver::left_cell_of_xface(int i) const {
  if (grid_.periodic_x) return (i - 1 + grid_.nx) % grid_.nx;
  return i == 0 ? -1 : i - 1;
}

int FluidSolver::right_cell_of_xface(int i) const {
  if (grid_.periodic_x) return i;
  return i == grid_.nx ? -1 : i;
}

// ---------------------------------------------------------------------------------------------
// Input checks.

void FluidSolver::check_field_finite(std::span<const double> f, const char* name) const {
  for (std::size_t c = 0; c < f.size(); ++c)
    if (!std::isfinite(f[c])) {
      const int ci = static_cast<int>(c);
      throw Instability("fluid step " + std::to_string(step_count_ + 1) + " input: " +
                               name + " at " + cell_name(ci % grid_.nx, ci / grid_.nx) + " = " +
                               number(f[c]) + " is not finite");
    }
}

void FluidSolver::validate_input(const FluidStepInput& in) const {
  require_in_range("dt", in.dt, 0.0, infinity, "s", Bounds::open_open);
  require_in_range("U_inlet", in.U_inlet, -max_plausible_velocity, max_plausible_velocity, "m/s");
  const std::size_t n = static_cast<std::size_t>(grid_.cells());
  const std::pair<std::span<const double>, const char*> fields[] = {
      {in.eps_old, "eps_old"}, {in.eps_new, "eps_new"},   {in.beta, "beta"},
      {in.beta_v_x, "beta_v_x"}, {in.beta_v_y, "beta_v_y"}};
  for (const auto& [f, name] : fields)
    if (f.size() != n)
      throw std::invalid_argument(std::string(name) + ".size() = " + std::to_string(f.size()) +
                                  " is outside the allowed range [" + std::to_string(n) + ", " +
                                  std::to_string(n) + "] (one value per cell, nx * ny)");
  for (const auto& [f, name] : fields) check_field_finite(f, name);
  // Keys with the cell are built only on failure (no allocation on the good path).
  auto where = [&](std::size_t c) {
    const int ci = static_cast<int>(c);
    return "[" + cell_name(ci % grid_.nx, ci / grid_.nx) + "]";
  };
  for (std::size_t c = 0; c < n; ++c) {
    if (!(in.eps_old[c] > 0.0 && in.eps_old[c] <= 1.0))
      require_in_range("eps_old" + where(c), in.eps_old[c], 0.0, 1.0, "-", Bounds::open_closed);
    if (!(in.eps_new[c] > 0.0 && in.eps_new[c] <= 1.0))
      require_in_range("eps_new" + where(c), in.eps_new[c], 0.0, 1.0, "-", Bounds::open_closed);
    if (!(in.beta[c] >= 0.0))
      require_in_range("beta" + where(c), in.beta[c], 0.0, infinity, "kg m^-3 s^-1",
                       Bounds::closed_open);
  }
}

// ---------------------------------------------------------------------------------------------

void FluidSolver::compute_face_voidage(std::span<const double> eps, std::vector<double>& eps_fx,
                                       std::vector<double>& eps_fy) const {
  const int nx = grid_.nx, ny = grid_.ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < grid_.x_faces_per_row(); ++i) {
      const int l = left_cell_of_xface(i), r = right_cell_of_xface(i);
      double e;
      if (l < 0) e = eps[cell(r, j)];
      else if (r < 0) e = eps[cell(l, j)];
      else e = half * (eps[cell(l, j)] + eps[cell(r, j)]);
      eps_fx[xface(i, j)] = std::max(e, face_voidage_floor);
    }
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double e;
      if (j == 0) e = eps[cell(i, 0)];
      else if (j == ny) e = eps[cell(i, ny - 1)];
      else e = half * (eps[cell(i, j - 1)] + eps[cell(i, j)]);
      eps_fy[yface(i, j)] = std::max(e, face_voidage_floor);
    }
}

PressureSolverKind parse_pressure_solver(std::string_view name) {
  if (name == "cholesky") return PressureSolverKind::cholesky;
  if (name == "conjugate-gradient") return PressureSolverKind::conjugate_gradient;
  if (name == "lagged-cholesky") return PressureSolverKind::lagged_cholesky;
  throw std::invalid_argument("fluid.pressure_solver = '" + std::string(name) +
                              "' is not allowed; choose one of: lagged-cholesky, cholesky, "
                              "conjugate-gradient");
}

void FluidSolver::restore(const State& s) {
  for (const auto& [name, have, want] :
       {std::tuple<const char*, std::size_t, std::size_t>{"u", s.u.size(), u_.size()},
        {"v", s.v.size(), v_.size()},
        {"p", s.p.size(), p_.size()},
        {"eps", s.eps.size(), eps_.size()}})
    if (have != want)
      throw std::invalid_argument("fluid: restore: field " + std::string(name) + " has " +
                                  std::to_string(have) + " values, this grid needs " +
                                  std::to_string(want));
  u_ = s.u;
  v_ = s.v;
  p_ = s.p;
  eps_ = s.eps;
  step_count_ = s.step;
  factor_values_.clear();
  factor_age_ = s.factor_age;
  factor_iterations_ = s.factor_iterations;
  last_pcg_iterations_ = s.pcg_iterations;
  if (!s.factor_values.empty()) {
    if (solver_kind_ != PressureSolverKind::lagged_cholesky ||
        s.factor_values.size() != static_cast<std::size_t>(matrix_.nonZeros()))
      throw std::invalid_argument("fluid: restore: a lagged pressure factor of " +
                                  std::to_string(s.factor_values.size()) +
                                  " values for a solver that " +
                                  (solver_kind_ == PressureSolverKind::lagged_cholesky
                                       ? "needs " + std::to_string(matrix_.nonZeros())
                                       : std::string("keeps none")));
    // Refactorise the saved values: the same factor, so the run continues bitwise.
    Eigen::SparseMatrix<double> m = matrix_;
    std::copy(s.factor_values.begin(), s.factor_values.end(), m.valuePtr());
    if (!factorise(m))
      throw std::invalid_argument("fluid: restore: the saved pressure factor's matrix is not SPD");
    factor_values_ = s.factor_values;
  }
}

void FluidSolver::initialise_hydrostatic(std::span<const double> eps, double U_inlet) {
  const std::size_t n = static_cast<std::size_t>(grid_.cells());
  if (eps.size() != n)
    throw std::invalid_argument("eps.size() = " + std::to_string(eps.size()) +
                                " is outside the allowed range [" + std::to_string(n) + ", " +
                                std::to_string(n) + "] (one value per cell, nx * ny)");
  require_in_range("U_inlet", U_inlet, -max_plausible_velocity, max_plausible_velocity, "m/s");
  for (std::size_t c = 0; c < n; ++c) {
    const int ci = static_cast<int>(c);
    require_in_range("eps[" + cell_name(ci % grid_.nx, ci / grid_.nx) + "]", eps[c], 0.0, 1.0,
                     "-", Bounds::open_closed);
  }
  std::copy(eps.begin(), eps.end(), eps_.begin());
  compute_face_voidage(eps, eps_fx_new_, eps_fy_new_);
  std::fill(u_.begin(), u_.end(), 0.0);
  for (std::size_t f = 0; f < v_.size(); ++f) v_[f] = U_inlet / eps_fy_new_[f];
  const double dy = grid_.dy();
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      const double y = (j + half) * dy;
      p_[cell(i, j)] = -props_.rho * gravity_y * (grid_.height - y);
    }
}

// ---------------------------------------------------------------------------------------------
// Momentum predictor: A_f and u*_f = R_f / A_f for every solved face (Eq. 5).

double FluidSolver::explicit_weight(double m_e, double m_w, double m_n, double m_s, double inv_hx,
                                    double inv_hy, double eps_f) const {
  const double mu = props_.mu, dx = grid_.dx(), dy = grid_.dy();
  return half * ((std::abs(m_e) + std::abs(m_w)) * inv_hx + (std::abs(m_n) + std::abs(m_s)) * inv_hy) +
         2.0 * eps_f * mu * (1.0 / (dx * dx) + 1.0 / (dy * dy));
}

void FluidSolver::track_stability(double explicit_w, double inertia, double drag, char dir, int i,
                                  int j) {
  // The explicit update keeps every coefficient non-negative, hence stays bounded, while
  // E_f <= rho eps_f/dt + B_f/2 (E_f: the explicit convection and diffusion weights of the
  // face): the implicit drag B_f relaxes the classic CFL and viscous limits inside a bed.
  // Compared as products (no division per face): sigma = E_f / (inertia + B_f/2) exceeds the
  // largest so far where E_f > largest x (inertia + B_f/2); the dt ratio likewise.
  const double stiff = inertia + half * drag;
  if (explicit_w > stability_.number * stiff)
    stability_ = {explicit_w / stiff, dir, i, j, stability_.dt_ratio};
  const double net = explicit_w - half * drag;  // sigma = 1 where inertia = net
  if (net > 0 && inertia < stability_.dt_ratio * net) stability_.dt_ratio = inertia / net;
}

void FluidSolver::assemble_momentum(const FluidStepInput& in) {
  stability_ = {};
  stability_.dt_ratio = std::numeric_limits<double>::infinity();
  const int nx = grid_.nx, ny = grid_.ny, nxf = grid_.x_faces_per_row();
  const double dx = grid_.dx(), dy = grid_.dy(), dt = in.dt;
  const double rho = props_.rho, mu = props_.mu;
  // Reciprocals once: a face's terms multiply (a division per term would bound the loop).
  const double inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;
  const double inv_half_dx = 1.0 / (half * dx), inv_half_dy = 1.0 / (half * dy);
  const double rho_dt = rho / dt;
  const std::span<const double> eps = in.eps_old;  // explicit terms at t^n
  auto fx = [&](int f) { return eps_fx_old_[f] * u_[f]; };  // superficial, x-faces
  auto fy = [&](int f) { return eps_fy_old_[f] * v_[f]; };  // superficial, y-faces

  // x-momentum on x-faces.
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nxf; ++i) {
      const int f = xface(i, j);
      if (xface_is_wall(i)) {
        a_u_[f] = 1.0;
        ustar_[f] = 0.0;
        continue;
      }
      const int il = left_cell_of_xface(i), ir = right_cell_of_xface(i);
      const int cl = cell(il, j), cr = cell(ir, j);
      const int f_w = xface(il, j);                       // left face of the left cell
      const int f_e = xface(right_xface_of_cell(ir), j);  // right face of the right cell
      const double uf = u_[f];
      // Convection, upwind, conservative.
      const double m_e = rho * half * (fx(f) + fx(f_e));
      const double m_w = rho * half * (fx(f_w) + fx(f));
      const double u_e = m_e > 0 ? uf : u_[f_e];
      const double u_w = m_w > 0 ? u_[f_w] : uf;
      const double m_n = rho * half * (fy(yface(il, j + 1)) + fy(yface(ir, j + 1)));
      const double m_s = rho * half * (fy(yface(il, j)) + fy(yface(ir, j)));
      const double u_n = (j == ny - 1 || m_n > 0) ? uf : u_[xface(i, j + 1)];
      const double u_s = m_s > 0 ? (j == 0 ? 0.0 : u_[xface(i, j - 1)]) : uf;
      const double conv = (m_e * u_e - m_w * u_w) * inv_dx + (m_n * u_n - m_s * u_s) * inv_dy;
      // Viscous div(eps mu grad u).
      const double tau_e = eps[cr] * mu * (u_[f_e] - uf) * inv_dx;
      const double tau_w = eps[cl] * mu * (uf - u_[f_w]) * inv_dx;
      double tau_n = 0.0, tau_s;
      if (j < ny - 1) {
        const double e = quarter * (eps[cl] + eps[cr] + eps[cell(il, j + 1)] + eps[cell(ir, j + 1)]);
        tau_n = e * mu * (u_[xface(i, j + 1)] - uf) * inv_dy;
      }
      if (j > 0) {
        const double e = quarter * (eps[cl] + eps[cr] + eps[cell(il, j - 1)] + eps[cell(ir, j - 1)]);
        tau_s = e * mu * (uf - u_[xface(i, j - 1)]) * inv_dy;
      } else {
        tau_s = half * (eps[cl] + eps[cr]) * mu * uf * inv_half_dy;  // inlet: tangential u = 0
      }
      const double visc = (tau_e - tau_w) * inv_dx + (tau_n - tau_s) * inv_dy;
      const double b_pv = half * (in.beta[cl] + in.beta[cr]);
      const double s_pv = half * (in.beta_v_x[cl] + in.beta_v_x[cr]);
      const double inertia_old = rho_dt * eps_fx_old_[f];
      const double a = rho_dt * eps_fx_new_[f] + b_pv;
      const double r = inertia_old * uf - conv + visc + s_pv;
      a_u_[f] = a;
      ustar_[f] = r / a;
      track_stability(explicit_weight(m_e, m_w, m_n, m_s, inv_dx, inv_dy, eps_fx_old_[f]),
                      inertia_old, b_pv, 'x', i, j);
    }

  // y-momentum on y-faces j = 1..ny (j = 0 is the prescribed inlet).
  const bool no_slip = side_wall_ == SideWall::no_slip;
  for (int j = 1; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int f = yface(i, j);
      const bool top = j == ny;
      const double inv_hy = top ? inv_half_dy : inv_dy;  // 1 / the momentum control volume's height
      const int cd = cell(i, j - 1);
      const double vf = v_[f];
      // Neighbour columns (-1: wall).
      const int i_w = grid_.periodic_x ? (i - 1 + nx) % nx : i - 1;
      const int i_e = grid_.periodic_x ? (i + 1) % nx : (i + 1 < nx ? i + 1 : -1);
      const int fx_w = i;                      // x-face index left of column i
      const int fx_e = right_xface_of_cell(i);  // x-face index right of column i
      // Convection.
      const double m_n = top ? rho * fy(f) : rho * half * (fy(f) + fy(yface(i, j + 1)));
      const double v_n = (top || m_n > 0) ? vf : v_[yface(i, j + 1)];
      const double m_s = rho * half * (fy(yface(i, j - 1)) + fy(f));
      const double v_s = m_s > 0 ? v_[yface(i, j - 1)] : vf;
      double m_e = 0.0, m_w = 0.0, v_e = 0.0, v_w = 0.0;
      if (!xface_is_wall(fx_e)) {
        m_e = top ? rho * fx(xface(fx_e, j - 1))
                  : rho * half * (fx(xface(fx_e, j - 1)) + fx(xface(fx_e, j)));
        v_e = m_e > 0 ? vf : v_[yface(i_e, j)];
      }
      if (!xface_is_wall(fx_w)) {
        m_w = top ? rho * fx(xface(fx_w, j - 1))
                  : rho * half * (fx(xface(fx_w, j - 1)) + fx(xface(fx_w, j)));
        v_w = m_w > 0 ? v_[yface(i_w, j)] : vf;
      }
      const double conv = (m_n * v_n - m_s * v_s) * inv_hy + (m_e * v_e - m_w * v_w) * inv_dx;
      // Viscous.
      const double tau_n = top ? 0.0 : eps[cell(i, j)] * mu * (v_[yface(i, j + 1)] - vf) * inv_dy;
      const double tau_s = eps[cd] * mu * (vf - v_[yface(i, j - 1)]) * inv_dy;
      auto corner_eps = [&](int i2) {
        return top ? half * (eps[cd] + eps[cell(i2, j - 1)])
                   : quarter * (eps[cd] + eps[cell(i, j)] + eps[cell(i2, j - 1)] + eps[cell(i2, j)]);
      };
      double tau_e = 0.0, tau_w = 0.0;
      if (i_e >= 0) tau_e = corner_eps(i_e) * mu * (v_[yface(i_e, j)] - vf) * inv_dx;
      else if (no_slip) tau_e = eps_fy_old_[f] * mu * (0.0 - vf) * inv_half_dx;
      if (i_w >= 0) tau_w = corner_eps(i_w) * mu * (vf - v_[yface(i_w, j)]) * inv_dx;
      else if (no_slip) tau_w = eps_fy_old_[f] * mu * (vf - 0.0) * inv_half_dx;
      const double visc = (tau_n - tau_s) * inv_hy + (tau_e - tau_w) * inv_dx;
      // Particle source: B_f Omega / V_f.
      double b_pv, s_pv;
      if (top) {
        b_pv = in.beta[cd];
        s_pv = in.beta_v_y[cd];
      } else {
        const int cu = cell(i, j);
        b_pv = half * (in.beta[cd] + in.beta[cu]);
        s_pv = half * (in.beta_v_y[cd] + in.beta_v_y[cu]);
      }
      const double inertia_old = rho_dt * eps_fy_old_[f];
      const double a = rho_dt * eps_fy_new_[f] + b_pv;
      const double r = inertia_old * vf - conv + visc + rho * eps_fy_new_[f] * gravity_y + s_pv;
      a_v_[f] = a;
      vstar_[f] = r / a;
      track_stability(explicit_weight(m_e, m_w, m_n, m_s, inv_dx, inv_hy, eps_fy_old_[f]),
                      inertia_old, b_pv, 'y', i, j);
    }
}

// ---------------------------------------------------------------------------------------------
// Pressure equation: sum_f T_f (p_c - p_nb) = -(deps) Omega/dt - net outflow of u*.

void FluidSolver::assemble_pressure(const FluidStepInput& in) {
  const int nx = grid_.nx, ny = grid_.ny, nxf = grid_.x_faces_per_row();
  const double dx = grid_.dx(), dy = grid_.dy(), depth = grid_.depth;
  const double area_x = dy * depth, area_y = dx * depth, omega = grid_.cell_volume();
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  for (int c = 0; c < grid_.cells(); ++c)
    rhs_[c] = -(in.eps_new[c] - in.eps_old[c]) * omega / in.dt;

  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nxf; ++i) {
      const int f = xface(i, j);
      if (xface_is_wall(i)) continue;
      const int cl = cell(left_cell_of_xface(i), j), cr = cell(right_cell_of_xface(i), j);
      const double e = eps_fx_new_[f];
      const double flux_star = area_x * e * ustar_[f];
      rhs_[cl] -= flux_star;
      rhs_[cr] += flux_star;
      if (cl == cr) {
        t_x_[f] = 0.0;
        continue;
      }
      const double t = area_x * e * e / (a_u_[f] * dx);
      t_x_[f] = t;
      values[diag_index_[cl]] += t;
      values[diag_index_[cr]] += t;
      values[x_off_lr_[f]] -= t;
      values[x_off_rl_[f]] -= t;
    }
  for (int i = 0; i < nx; ++i) rhs_[cell(i, 0)] += in.U_inlet * area_y;  // prescribed inflow
  for (int j = 1; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int f = yface(i, j);
      const double e = eps_fy_new_[f];
      const double flux_star = area_y * e * vstar_[f];
      const int cd = cell(i, j - 1);
      rhs_[cd] -= flux_star;
      if (j == ny) {  // outlet: neighbour is p = 0 at dy/2
        const double t = area_y * e * e / (a_v_[f] * half * dy);
        t_y_[f] = t;
        values[diag_index_[cd]] += t;
        continue;
      }
      const int cu = cell(i, j);
      rhs_[cu] += flux_star;
      const double t = area_y * e * e / (a_v_[f] * dy);
      t_y_[f] = t;
      values[diag_index_[cd]] += t;
      values[diag_index_[cu]] += t;
      values[y_off_lr_[f]] -= t;
      values[y_off_rl_[f]] -= t;
    }
  for (int c = 0; c < grid_.cells(); ++c) diag_[c] = values[diag_index_[c]];
}

// y = A x from the matrix's stencil (the diagonal, and -T_f to the neighbour across each face),
// the terms in a fixed order per cell: diagonal, left, right, below, above. The interior cells
// of a row take a loop without branches (vectorised).
FLUIDBED_CLONES void FluidSolver::pressure_product(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  const int nx = grid_.nx, ny = grid_.ny, nxf = grid_.x_faces_per_row();
  const double* xv = x.data();
  double* yv = y.data();
  const double* d = diag_.data();
  const double* tx = t_x_.data();
  const double* ty = t_y_.data();
  for (int j = 0; j < ny; ++j) {
    const bool below = j > 0, above = j < ny - 1;
    const int row = j * nx;
    const auto edge = [&](int i) __attribute__((always_inline)) {
      const int c = row + i;
      double s = d[c] * xv[c];
      const int l = left_cell_of_xface(i), fr = right_xface_of_cell(i);
      const int r = right_cell_of_xface(fr);
      if (l >= 0 && l != i) s -= tx[xface(i, j)] * xv[row + l];
      if (r >= 0 && r != i) s -= tx[xface(fr, j)] * xv[row + r];
      if (below) s -= ty[yface(i, j)] * xv[c - nx];
      if (above) s -= ty[yface(i, j + 1)] * xv[c + nx];
      yv[c] = s;
    };
    edge(0);
    // Interior cells 1 .. nx-2: left face i (cell i-1), right face i+1 (cell i+1).
    const double* t_row = tx + j * nxf;
    const double* t_below = ty + j * nx;
    const double* t_above = ty + (j + 1) * nx;
    if (below && above) {
      for (int i = 1; i < nx - 1; ++i) {
        const int c = row + i;
        yv[c] = d[c] * xv[c] - t_row[i] * xv[c - 1] - t_row[i + 1] * xv[c + 1] -
                t_below[i] * xv[c - nx] - t_above[i] * xv[c + nx];
      }
    } else {
      for (int i = 1; i < nx - 1; ++i) {
        const int c = row + i;
        double s = d[c] * xv[c] - t_row[i] * xv[c - 1] - t_row[i + 1] * xv[c + 1];
        if (below) s -= t_below[i] * xv[c - nx];
        if (above) s -= t_above[i] * xv[c + nx];
        yv[c] = s;
      }
    }
    if (nx > 1) edge(nx - 1);
  }
}

// The iterative solvers' tolerance: the domain sum of the continuity residual <=
// mass_balance_target x the flux scale (|inflow| + |storage|), with |sum r| <= sqrt(N) ||r||.
double FluidSolver::iterative_tolerance(const FluidStepReport& rep, double rhs_norm) const {
  const double flux_scale = rep.inflow != 0 || rep.storage != 0
                                ? std::abs(rep.inflow) + std::abs(rep.storage)
                                : rhs_norm;
  double tol = cg_tolerance_min;
  if (rhs_norm > 0)
    tol = mass_balance_target * flux_scale / (std::sqrt(double(grid_.cells())) * rhs_norm);
  return std::clamp(tol, cg_tolerance_min, cg_tolerance_max);
}

// The exact factor of m: by rows of cells on a narrow grid, else sparse (symbolic analysis
// once). False where m is not numerically SPD.
bool FluidSolver::factorise(const Eigen::SparseMatrix<double>& m) {
  if (row_blocks_) return row_factor_.factorise(m, grid_.nx, grid_.ny);
  if (!pattern_analysed_) cholesky_.analyzePattern(m);
  pattern_analysed_ = true;
  cholesky_.factorize(m);
  return cholesky_.info() == Eigen::Success;
}

// x = M^-1 b for the factorised M (preconditioner: the row factor's float copy, for the CG).
void FluidSolver::factor_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, bool preconditioner) const {
  if (row_blocks_)
    row_factor_.solve(b, x, preconditioner ? RowBlockFactor::Precision::preconditioner
                                           : RowBlockFactor::Precision::exact);
  else
    x = cholesky_.solve(b);
}

// The factor of the current matrix and the direct solve.
void FluidSolver::factorise_and_solve() {
  if (!factorise(matrix_))
    throw Instability("fluid step " + std::to_string(step_count_) +
                      ": Cholesky factorisation of the pressure matrix failed");
  factor_solve(rhs_, solution_);
}

void FluidSolver::solve_pressure(FluidStepReport& rep) {
  const double rhs_norm = rhs_.norm();
  Eigen::Map<Eigen::VectorXd> p(p_.data(), grid_.cells());
  if (solver_kind_ == PressureSolverKind::cholesky) {
    factorise_and_solve();
    rep.iterations = 0;
  } else if (solver_kind_ == PressureSolverKind::lagged_cholesky) {
    const bool stale = factor_values_.empty() ||
                       lagged_factor_stale(factor_age_, last_pcg_iterations_, factor_iterations_,
                                           lagged_factor_cost(grid_.nx));
    if (stale || !solve_lagged(iterative_tolerance(rep, rhs_norm))) {
      factorise_and_solve();
      factor_values_.assign(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros());
      factor_age_ = 0;
      factor_iterations_ = 0;
      last_pcg_iterations_ = 0;
    }
    ++factor_age_;
    factor_iterations_ += last_pcg_iterations_;
    rep.iterations = last_pcg_iterations_;
  } else {
    if (!pattern_analysed_) cg_.analyzePattern(matrix_);
    pattern_analysed_ = true;
    cg_.factorize(matrix_);
    cg_.setTolerance(iterative_tolerance(rep, rhs_norm));
    solution_ = cg_.solveWithGuess(rhs_, p);
    rep.iterations = static_cast<int>(cg_.iterations());
  }
  pressure_product(solution_, residual_work_);
  residual_work_ = rhs_ - residual_work_;
  rep.residual = rhs_norm > 0 ? residual_work_.norm() / rhs_norm : residual_work_.norm();
  p = solution_;
}

// Conjugate gradients on the current matrix, preconditioned by the factor (on the row-block path
// its float copy) of a matrix fewer than lagged_max_age steps before (the voidage and drag
// move little per step, so M^-1 A is close to I), warm-started from the previous pressure. False where it has not
// reached tol within lagged_max_iterations: the caller then factorises the current matrix.
bool FluidSolver::solve_lagged(double tol) {
  const Eigen::Map<const Eigen::VectorXd> p_old(p_.data(), grid_.cells());
  solution_ = p_old;
  pressure_product(solution_, pcg_q_);
  pcg_r_ = rhs_ - pcg_q_;
  const double target = tol * rhs_.norm();
  double r_norm = pcg_r_.norm();
  int it = 0;
  if (r_norm > target) {
    factor_solve(pcg_r_, pcg_z_, true);
    pcg_d_ = pcg_z_;
    double rz = pcg_r_.dot(pcg_z_);
    for (it = 1; it <= lagged_max_iterations; ++it) {
      pressure_product(pcg_d_, pcg_q_);
      const double alpha = rz / pcg_d_.dot(pcg_q_);
      solution_ += alpha * pcg_d_;
      pcg_r_ -= alpha * pcg_q_;
      r_norm = pcg_r_.norm();
      if (r_norm <= target) break;
      factor_solve(pcg_r_, pcg_z_, true);
      const double rz_new = pcg_r_.dot(pcg_z_);
      pcg_d_ = pcg_z_ + (rz_new / rz) * pcg_d_;
      rz = rz_new;
    }
    if (it > lagged_max_iterations) return false;
  }
  last_pcg_iterations_ = it;
  return true;
}

void FluidSolver::correct_velocity(const FluidStepInput& in) {
  const int nx = grid_.nx, ny = grid_.ny, nxf = grid_.x_faces_per_row();
  const double dx = grid_.dx(), dy = grid_.dy();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nxf; ++i) {
      const int f = xface(i, j);
      if (xface_is_wall(i)) {
        u_[f] = 0.0;
        continue;
      }
      const int cl = cell(left_cell_of_xface(i), j), cr = cell(right_cell_of_xface(i), j);
      const double dpdn = (p_[cr] - p_[cl]) / dx;
      u_[f] = ustar_[f] - eps_fx_new_[f] * dpdn / a_u_[f];
    }
  for (int i = 0; i < nx; ++i) v_[yface(i, 0)] = in.U_inlet / eps_fy_new_[yface(i, 0)];
  for (int j = 1; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int f = yface(i, j);
      const double dpdn = j == ny ? (0.0 - p_[cell(i, j - 1)]) / (half * dy)
                                  : (p_[cell(i, j)] - p_[cell(i, j - 1)]) / dy;
      v_[f] = vstar_[f] - eps_fy_new_[f] * dpdn / a_v_[f];
    }
}

// ---------------------------------------------------------------------------------------------

void FluidSolver::diagnose(const FluidStepInput& in, FluidStepReport& rep) const {
  const int nx = grid_.nx, ny = grid_.ny, nxf = grid_.x_faces_per_row();
  const double dx = grid_.dx(), dy = grid_.dy(), depth = grid_.depth, dt = in.dt;
  const double area_x = dy * depth, area_y = dx * depth, omega = grid_.cell_volume();
  double max_div = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = cell(i, j);
      const int fl = xface(i, j), fr = xface(right_xface_of_cell(i), j);
      const double out_x = area_x * (eps_fx_new_[fr] * u_[fr] - eps_fx_new_[fl] * u_[fl]);
      const int fb = yface(i, j), ft = yface(i, j + 1);
      const double out_y = area_y * (eps_fy_new_[ft] * v_[ft] - eps_fy_new_[fb] * v_[fb]);
      const double storage = (in.eps_new[c] - in.eps_old[c]) * omega / dt;
      max_div = std::max(max_div, std::abs(out_x + out_y + storage));
    }
  rep.max_abs_divergence = max_div / omega;  // x -> x / omega is monotone: the largest cell's
  double outflow = 0.0;
  for (int i = 0; i < nx; ++i) outflow += area_y * eps_fy_new_[yface(i, ny)] * v_[yface(i, ny)];
  rep.outflow = outflow;
  // Scale: the larger of the inflow and the gross volume exchange sum_c |d eps/dt| Omega. The
  // net storage alone vanishes when particles only move inside the domain (a batch suspension
  // at zero inflow), which would turn a round-off imbalance into a huge "relative" one.
  const double scale = std::max(std::abs(rep.inflow), rep.gross_storage);
  const double imbalance = rep.storage + rep.outflow - rep.inflow;
  rep.mass_balance_relative = scale > 0 ? std::abs(imbalance) / scale : std::abs(imbalance);

  // The largest speed per direction, then its CFL number (x -> x dt / h is monotone in floating
  // point: the same value as the largest face's number).
  double u_max = 0.0, v_max = 0.0;
  for (double u : u_) u_max = std::max(u_max, std::abs(u));
  for (double v : v_) v_max = std::max(v_max, std::abs(v));
  rep.max_cfl = std::max(u_max * dt / dx, v_max * dt / dy);
  rep.explicit_stability = stability_.number;
  rep.explicit_stability_face = stability_.dir;
  rep.explicit_stability_i = stability_.i;
  rep.explicit_stability_j = stability_.j;
  rep.explicit_stable_dt = stability_.dt_ratio * in.dt;
  const double eps_min = *std::min_element(in.eps_old.begin(), in.eps_old.end());
  rep.viscous_number =
      props_.mu * dt * (1.0 / (dx * dx) + 1.0 / (dy * dy)) / (props_.rho * eps_min);

  // Particle-fluid exchange summed over all faces (prescribed ones included), B_f, S_f as in
  // the header: equals sum_c (beta_v_c - beta_c ucell_c) Omega.
  double fxs = 0.0, fys = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nxf; ++i) {
      const int f = xface(i, j);
      const int il = left_cell_of_xface(i), ir = right_cell_of_xface(i);
      for (int ic : {il, ir}) {
        if (ic < 0) continue;
        const int c = cell(ic, j);
        fxs += half * (in.beta_v_x[c] - in.beta[c] * u_[f]) * omega;
      }
    }
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int f = yface(i, j);
      for (int jc : {j - 1, j}) {
        if (jc < 0 || jc >= ny) continue;
        const int c = cell(i, jc);
        fys += half * (in.beta_v_y[c] - in.beta[c] * v_[f]) * omega;
      }
    }
  rep.exchange_force_x = fxs;
  rep.exchange_force_y = fys;
}

void FluidSolver::check_result() const {
  const int nx = grid_.nx, nxf = grid_.x_faces_per_row();
  auto prefix = [this] { return "fluid step " + std::to_string(step_count_) + ": "; };
  auto bad = [](double x, double limit) { return !std::isfinite(x) || std::abs(x) > limit; };
  for (std::size_t f = 0; f < u_.size(); ++f)
    if (bad(u_[f], max_plausible_velocity)) {
      const int i = static_cast<int>(f) % nxf, j = static_cast<int>(f) / nxf;
      const int ic = right_cell_of_xface(i) >= 0 ? right_cell_of_xface(i) : left_cell_of_xface(i);
      throw Instability(prefix() + "x-velocity u on the left face of " + cell_name(ic, j) +
                               " (x-face " + std::to_string(i) + ") = " + number(u_[f]) +
                               (std::isfinite(u_[f]) ? " exceeds " + number(max_plausible_velocity) +
                                                           " m/s in magnitude"
                                                     : " is not finite"));
    }
  for (std::size_t f = 0; f < v_.size(); ++f)
    if (bad(v_[f], max_plausible_velocity)) {
      const int i = static_cast<int>(f) % nx, j = static_cast<int>(f) / nx;
      throw Instability(prefix() + "y-velocity v on the bottom face of " +
                               cell_name(i, std::min(j, grid_.ny - 1)) + " (y-face " +
                               std::to_string(j) + ") = " + number(v_[f]) +
                               (std::isfinite(v_[f]) ? " exceeds " + number(max_plausible_velocity) +
                                                           " m/s in magnitude"
                                                     : " is not finite"));
    }
  for (std::size_t c = 0; c < p_.size(); ++c)
    if (!std::isfinite(p_[c])) {
      const int ci = static_cast<int>(c);
      throw Instability(prefix() + "pressure p at " + cell_name(ci % nx, ci / nx) + " = " +
                               number(p_[c]) + " is not finite");
    }
}

double max_stable_dt(const FluidGrid& grid, const FluidProperties& props, double U) {
  // The explicit number of a particle-free face (eps = 1, B = 0) in a flow U along y; the
  // outlet face, whose momentum control volume is half a cell tall, is the strictest.
  const double dx = grid.dx(), dy = grid.dy(), nu = props.mu / props.rho;
  return 1.0 / (std::abs(U) / (half * dy) + 2.0 * nu * (1.0 / (dx * dx) + 1.0 / (dy * dy)));
}

double FluidSolver::max_stable_dt(double U) const { return cfd::max_stable_dt(grid_, props_, U); }

FluidStepReport FluidSolver::step(const FluidStepInput& in) {
  validate_input(in);
  ++step_count_;
  FluidStepReport rep;
  rep.step = step_count_;
  const double omega = grid_.cell_volume();
  rep.inflow = in.U_inlet * grid_.width * grid_.depth;
  double storage = 0.0, gross = 0.0;
  for (int c = 0; c < grid_.cells(); ++c) {
    const double dV = (in.eps_new[c] - in.eps_old[c]) * omega / in.dt;
    storage += dV;
    gross += std::abs(dV);
  }
  rep.storage = storage;
  rep.gross_storage = gross;

  compute_face_voidage(in.eps_old, eps_fx_old_, eps_fy_old_);
  compute_face_voidage(in.eps_new, eps_fx_new_, eps_fy_new_);
  assemble_momentum(in);
  assemble_pressure(in);
  solve_pressure(rep);
  correct_velocity(in);
  std::copy(in.eps_new.begin(), in.eps_new.end(), eps_.begin());
  check_result();
  diagnose(in, rep);
  return rep;
}

// ---------------------------------------------------------------------------------------------
// Read access.

double FluidSolver::ux_cell(int c) const {
  const int i = c % grid_.nx, j = c / grid_.nx;
  return half * (u_[xface(i, j)] + u_[xface(right_xface_of_cell(i), j)]);
}

double FluidSolver::uy_cell(int c) const {
  const int i = c % grid_.nx, j = c / grid_.nx;
  return half * (v_[yface(i, j)] + v_[yface(i, j + 1)]);
}

double FluidSolver::dpdx_cell(int c) const {
  const int nx = grid_.nx, i = c % nx, j = c / nx;
  const double dx = grid_.dx();
  if (grid_.periodic_x) return (p_[cell((i + 1) % nx, j)] - p_[cell((i - 1 + nx) % nx, j)]) / (2 * dx);
  if (nx == 1) return 0.0;
  if (i == 0) return (p_[cell(1, j)] - p_[c]) / dx;
  if (i == nx - 1) return (p_[c] - p_[cell(nx - 2, j)]) / dx;
  return (p_[cell(i + 1, j)] - p_[cell(i - 1, j)]) / (2 * dx);
}

double FluidSolver::dpdy_cell(int c) const {
  const int ny = grid_.ny, i = c % grid_.nx, j = c / grid_.nx;
  const double dy = grid_.dy();
  const double top_gradient = (0.0 - p_[c]) / (half * dy);  // used when j == ny - 1
  if (j == ny - 1) {
    if (ny == 1) return top_gradient;
    return half * (top_gradient + (p_[c] - p_[cell(i, j - 1)]) / dy);
  }
  if (j == 0) return (p_[cell(i, 1)] - p_[c]) / dy;  // inlet face: the face above alone
  return (p_[cell(i, j + 1)] - p_[cell(i, j - 1)]) / (2 * dy);
}

void FluidSolver::cell_fields(std::span<double> ux, std::span<double> uy, std::span<double> dpdx,
                              std::span<double> dpdy) const {
  const std::size_t n = static_cast<std::size_t>(grid_.cells());
  if (ux.size() != n || uy.size() != n || dpdx.size() != n || dpdy.size() != n)
    throw std::invalid_argument("cell_fields: each field needs one value per cell (" +
                                std::to_string(n) + ")");
  for (int c = 0; c < grid_.cells(); ++c) {  // the accessors below, inlined here
    ux[std::size_t(c)] = ux_cell(c);
    uy[std::size_t(c)] = uy_cell(c);
    dpdx[std::size_t(c)] = dpdx_cell(c);
    dpdy[std::size_t(c)] = dpdy_cell(c);
  }
}

double FluidSolver::superficial_vy(int i, int j) const {
  const int f = yface(i, j);
  return eps_fy_new_[f] * v_[f];
}

double FluidSolver::row_mean_pressure(int j) const {
  double sum = 0.0;
  for (int i = 0; i < grid_.nx; ++i) sum += p_[cell(i, j)];
  return sum / grid_.nx;
}

double FluidSolver::pressure_drop() const { return row_mean_pressure(0) - row_mean_pressure(grid_.ny - 1); }

double FluidSolver::inlet_pressure() const {
  const double p0 = row_mean_pressure(0);
  // Gradient over the bottom row: to the next row's centre (dy), or to the outlet face (dy/2).
  const double gradient_step = grid_.ny > 1 ? p0 - row_mean_pressure(1) : 2.0 * p0;
  return p0 + half * gradient_step;
}

}  // namespace fluidbed::cfd
