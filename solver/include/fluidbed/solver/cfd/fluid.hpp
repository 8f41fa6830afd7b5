#pragma once
// Volume-averaged incompressible fluid ("model A") on a staggered 2D grid, one cell deep.
//
// Equations (rho, mu constant; eps the voidage, given per cell by the particle side; u the
// interstitial velocity; p the full pressure, hydrostatic part included; g = (0, -theory::g)):
//   d(rho eps)/dt + div(rho eps u) = 0                                               // Eq. (4)
//   d(rho eps u)/dt + div(rho eps u u) = -eps grad p + div(tau) + F_fp + rho eps g  // Eq. (5)
// with the particle source in semi-implicit form F_fp = beta_c (vbar_c - u): per cell c the
// caller gives beta[c] [kg m^-3 s^-1] and beta_v[c] = beta vbar [N m^-3].
// Stress: the simplified form div(tau) = div(eps mu grad u) (mu_eff = eps mu, the transpose
// part grad u^T dropped: it vanishes for eps = const by continuity and is small beside the
// drag in a bed). eps is taken where the stress lives: at cell centres for normal stresses, at
// cell corners (mean of the adjacent cells) for shear.
//
// Grid and unknowns (MAC): p, eps at cell centres, u on x-faces, v on y-faces. Cell c = j nx + i.
//   x-faces: (nx + 1) per row, face i between cells i-1 and i (i = 0 and nx are walls, u = 0);
//            periodic_x: nx per row, face i between cells (i-1) mod nx and i.
//   y-faces: ny + 1 per column, face j between cells j-1 and j; j = 0 is the inlet
//            (eps_f v_f = U_in prescribed), j = ny the pressure outlet (p = 0 on the face).
// Every face has a momentum control volume V_f = w_f Omega (w_f = 1 inside, 1/2 on a boundary
// face: the half cell between the cell centre and the boundary).
//
// Particle source on faces (exactly conservative with the particle side): for each face
//   B_f = sum over the (one or two) adjacent cells of beta_c / 2,   S_f = same of beta_v_c / 2,
// applied per control volume as B_f Omega / V_f (so a boundary face, V_f = Omega/2, gets the full
// beta_c of its cell). Then sum_f (S_f - B_f u_f) Omega = sum_c (beta_v_c - beta_c ucell_c) Omega
// with ucell_c the mean of the cell's two faces (walls 0, the inlet face its prescribed v): the
// force the particles receive in a cell (beta_c (ucell_c - vbar_c) Omega) is returned exactly by
// the fluid, summed over faces. The shares that fall on prescribed faces (the inlet, and the
// wall x-faces, where only S_f is non-zero) are taken by the boundary; the step report gives
// the total over all faces (exchange_force_x/y) so the coupling can check the balance.
//
// Time step (projection with implicit drag), for each solved face f with normal n:
//   A_f u_f^{n+1} = R_f - eps_f^{n+1} (dp/dn)^{n+1},
//   A_f = rho eps_f^{n+1}/dt + B_f Omega/V_f,
//   R_f = rho eps_f^n u_f^n/dt - C_f + D_f + rho eps_f^{n+1} g_n + S_f Omega/V_f,
// C_f: explicit convection, first-order upwind of rho eps u u in conservative (flux) form; the
//      mass fluxes through the momentum control volume's faces are the means of the adjacent
//      cell-face fluxes rho eps_f u_f, so they inherit the discrete continuity of Eq. (4).
// D_f: explicit viscous term div(eps mu grad u). C_f and D_f bound dt: each step reports
//      explicit_stability = max_f E_f / (rho eps_f/dt + B_f/2) (<= 1: the CFL and viscous
//      limits in clear fluid, relaxed by the implicit drag inside a bed); CoupledRun sizes the
//      automatic coupling interval by max_stable_dt() and stops a run where it exceeds 1.
// Continuity per cell (Eq. 4 divided by rho):
//   sum_faces (out - in) eps_f^{n+1} u_f^{n+1} area_f = -(eps_c^{n+1} - eps_c^n) Omega / dt.
// Substituting u_f gives, per cell, the SPD variable-coefficient Poisson equation
//   sum_f T_f (p_c - p_nb) = -(eps_c^{n+1} - eps_c^n) Omega/dt - sum_f (out - in) eps_f u*_f area_f,
//   T_f = area_f (eps_f^{n+1})^2 / (A_f h_f),   u*_f = R_f / A_f,
// h_f the distance of the two pressure points (dx, dy; dy/2 at the outlet, where the neighbour
// is the Dirichlet value p = 0). The matrix pattern is fixed; its values change each step. It is
// solved by CG preconditioned by the factor of a recent matrix (lagged_cholesky, the scenes'
// default; on the row-block path the factor's float copy), by an exact factorisation every step
// (by rows of cells, RowBlockFactor, up to max_row_block_cells per row; beyond, Eigen
// SimplicialLLT, symbolic analysis once; the constructor's default) or by Eigen's
// ConjugateGradient +
// IncompleteCholesky, both CGs warm-started from the previous p; see PressureSolverKind for the
// measured choice. The CG tolerance is set each step so that the continuity residual summed over
// the domain is below mass_balance_target times the flux scale (|inflow| + |sum_c d(eps)/dt
// Omega|), which closes the fluid mass balance per step; the direct solver closes it to round-off.
//
// Stability of the d(eps)/dt source. Others report a noisy source when particles cross cells.
// Here: (i) the caller gives eps from the exact sphere-cell intersection volume, which is
// continuous and piecewise smooth in time, so (eps^{n+1} - eps^n)/dt is bounded by the particle
// speed and carries no jump when a centre crosses a face; (ii) the same eps^n, eps^{n+1} appear in
// the time derivative of Eq. (4) and Eq. (5) and in the face fluxes (eps_f^{n+1} u_f^{n+1}), so the
// discrete mass balance holds to solver tolerance every step and no spurious mass is created when
// eps changes; (iii) the pressure equation carries eps_f^2/A_f with A_f >= rho eps_f/dt > 0: it
// stays SPD for any drag; (iv) face voidage is floored at face_voidage_floor (only reached for
// unphysical input) so no coefficient vanishes. Inputs are checked (eps in (0, 1], finite fields)
// before any work; after each step u, v, p are checked for non-finite or absurd values.
//
// Boundaries: bottom inlet, eps_f v_f = U_in on every bottom face (U_in per step; tangential
// inflow velocity 0); top outlet p = 0, zero-gradient velocity (no stress, outflow momentum
// carried by the face value); side walls zero normal flux, tangential no-slip (ghost v = -v at
// dx/2) or free-slip (no shear); or periodic in x.
//
// Memory: structure of arrays, every work array sized in the constructor; no virtual calls.
// Eigen's solvers may allocate their own temporaries inside solve/factorize.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fluidbed/solver/cfd/lagged_factor_policy.hpp"
#include "fluidbed/solver/cfd/row_block_factor.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace fluidbed::cfd {

/// Structured grid nx x ny over [0, width] x [0, height], one cell of `depth` deep. [m]
struct FluidGrid {
  int nx = 1;
  int ny = 1;
  double width = 0;
  double height = 0;
  double depth = 0;
  bool periodic_x = false;

  double dx() const { return width / nx; }
  double dy() const { return height / ny; }
  double cell_volume() const { return dx() * dy() * depth; }
  int cells() const { return nx * ny; }
  /// Number of x-faces per row: nx (periodic) or nx + 1 (walls).
  int x_faces_per_row() const { return periodic_x ? nx : nx + 1; }
  int x_faces() const { return x_faces_per_row() * ny; }
  int y_faces() const { return nx * (ny + 1); }
};

/// Tangential condition at the side walls x = 0 and x = width (not used when periodic_x).
enum class SideWall { no_slip, free_slip };

/// Linear solver for the pressure equation. Measured (Release, g++ 12, one core, bubbling-like
/// voidage field, verification/cfd/step_timing): per fluid step 2.1-2.4 ms (cholesky) against
/// 11.5-18 ms (conjugate_gradient, 146-164 iterations) on 36 x 100; 1.1 ms against 6.4-7.7 ms
/// (114-133 iterations) on 25 x 100. The drag makes the coefficients T_f jump by orders of
/// magnitude between bed and freeboard, which IncompleteCholesky handles poorly; the
/// factorisation (AMD ordering, analysed once; natural ordering measured 50 % slower) is exact
/// to round-off. cholesky is therefore preferred to conjugate_gradient (and is the constructor's
/// default, the unit tests' reference).
///
/// lagged_cholesky (the scenes' default, fluid.pressure_solver = "lagged-cholesky"): CG on the
/// current matrix preconditioned by the factor of an earlier step's matrix (its float copy on
/// the row-block path, below), warm-started from the last pressure, to the same mass-balance
/// tolerance as conjugate_gradient. The factor is renewed where the iterations it costs have
/// grown past the mean cost of its cycle, the factorisation's cost included
/// (lagged_factor_stale, lagged_factor_policy.hpp: iteration counts only, no clocks), when it is
/// lagged_max_age steps old, or when a solve does not converge in lagged_max_iterations.
/// Measured on the paper's water bed (36 x 100, one thread, 2026-12-23, `fluidbed run
/// water-glass --duration 0.1`): 28 factorisations in 1075 steps, 4.9 iterations per lagged
/// solve (the earlier schedule, renewed at 16 steps or after a solve of more than 4 iterations:
/// 4 iterations, but a factorisation every other step for the first ~160 steps and every 16
/// after); fluid 1.21 against 1.28 ms per step. On 3000 particles (the same grid), whose
/// solves take 5 iterations, the earlier schedule renewed every 2 to 8 steps: 41 factorisations
/// in 1149 steps now, fluid 0.53 against 0.74-0.77 ms per step.
///
/// The factor (cholesky, and lagged_cholesky's): on grids up to max_row_block_cells wide, by
/// rows of cells (RowBlockFactor: dense Schur-complement inverses; the CG preconditions with
/// their float copy); wider grids take Eigen's SimplicialLLT (AMD ordering, analysed once). The
/// CG's matrix product runs on the 5-point stencil (pressure_product). Measured on the paper's
/// water bed (36 x 100, one thread, 2026-12-23, `fluidbed run water-glass --duration 0.1`): 4
/// CG iterations per lagged solve, the pressure solve about 2 % of the run's wall time
/// (4.5 % with the sparse factor), the largest mass balance 7.4e-13.
enum class PressureSolverKind { cholesky, conjugate_gradient, lagged_cholesky };

/// "cholesky", "conjugate-gradient" or "lagged-cholesky" (the scene key fluid.pressure_solver);
/// throws std::invalid_argument naming the allowed values.
PressureSolverKind parse_pressure_solver(std::string_view name);

struct FluidProperties {
  double rho = 0;  ///< fluid density [kg m^-3]
  double mu = 0;   ///< dynamic viscosity [Pa s]
};

/// Input of one fluid step. All spans have one value per cell (c = j nx + i).
struct FluidStepInput {
  double dt = 0;                       ///< [s]
  double U_inlet = 0;                  ///< superficial inlet velocity eps v at the bottom [m/s]
  std::span<const double> eps_old;     ///< voidage at t^n [-], (0, 1]
  std::span<const double> eps_new;     ///< voidage at t^{n+1} [-], (0, 1]
  std::span<const double> beta;        ///< implicit drag coefficient [kg m^-3 s^-1], >= 0
  std::span<const double> beta_v_x;    ///< beta * particle velocity x [N m^-3]
  std::span<const double> beta_v_y;    ///< beta * particle velocity y [N m^-3]
};

struct FluidStepReport {
  long step = 0;                     ///< number of this step (1 = first)
  int iterations = 0;                ///< CG iterations (0 for the direct solver)
  double residual = 0;               ///< ||b - A p|| / ||b|| of the pressure equation [-]
  double max_abs_divergence = 0;     ///< max over cells of the continuity residual / Omega [1/s]
  double mass_balance_relative = 0;  ///< |sum deps Omega/dt + out - in| / max(|in|, gross storage) [-]
  double inflow = 0;                 ///< volumetric inflow U_in * width * depth [m^3/s]
  double outflow = 0;                ///< volumetric outflow through the top, sum eps v area [m^3/s]
  double storage = 0;                ///< sum_c (eps_new - eps_old) Omega / dt [m^3/s]
  double gross_storage = 0;          ///< sum_c |eps_new - eps_old| Omega / dt [m^3/s]
  double max_cfl = 0;                ///< max |u| dt/dx, |v| dt/dy over faces [-]
  /// Max over faces of E_f / (rho eps_f/dt + B_f/2), E_f the explicit convection and diffusion
  /// weights: the explicit terms stay bounded while it is <= 1 (the CFL and viscous limits,
  /// relaxed by the implicit drag inside a bed) [-]; where: face direction and indices.
  double explicit_stability = 0;
  char explicit_stability_face = 'y';
  int explicit_stability_i = 0, explicit_stability_j = 0;
  /// The dt at which this step's explicit number would have reached 1: min over faces of
  /// rho eps_f / (E_f - B_f/2) (infinite where the drag alone bounds the face) [s]. The
  /// automatic coupling interval follows it from step to step.
  double explicit_stable_dt = 0;
  double viscous_number = 0;         ///< mu dt (1/dx^2 + 1/dy^2) / (rho eps_min): stable < 1/2
  double exchange_force_x = 0;       ///< sum_f (S_f - B_f u_f) Omega, particles on fluid [N]
  double exchange_force_y = 0;       ///< same, y [N]
};

/// Face voidage floor (only active for unphysical eps; keeps A_f and T_f away from 0) [-].
inline constexpr double face_voidage_floor = 1e-3;
/// Widest rows (cells per row) whose pressure factor is taken by rows of cells (RowBlockFactor);
/// wider grids take the sparse Cholesky factor.
inline constexpr int max_row_block_cells = 64;
/// Per-step target of the fluid-mass balance, relative to the flux scale [-].
inline constexpr double mass_balance_target = 1e-11;
/// Velocities above this are declared absurd (a diverged step) [m/s].
inline constexpr double max_plausible_velocity = 1e3;

/// The largest dt at which a particle-free face in a flow U along y keeps the explicit number
/// <= 1: 1 / (|U| / (dy/2) + 2 nu (1/dx^2 + 1/dy^2)), the outlet face's half cell the
/// strictest [s]. Needs no solver: the checks before packing use it.
double max_stable_dt(const FluidGrid& grid, const FluidProperties& props, double U);

class FluidSolver {
 public:
  FluidSolver(FluidGrid grid, FluidProperties props, SideWall side_wall,
              PressureSolverKind pressure_solver = PressureSolverKind::cholesky);

  /// Uniform superficial flow U_inlet upward (v_f = U_inlet / eps_f, u = 0) and hydrostatic
  /// pressure p = rho g (height - y) at the cell centres.
  void initialise_hydrostatic(std::span<const double> eps, double U_inlet);

  /// Advance one step; throws std::invalid_argument for bad input (nothing changed) and
  /// std::runtime_error for non-finite fields in the input or a diverged result.
  FluidStepReport step(const FluidStepInput& in);

  const FluidGrid& grid() const { return grid_; }
  const FluidProperties& properties() const { return props_; }
  long steps_done() const { return step_count_; }

  /// The state carried between steps: face velocities, cell pressures (the next pressure
  /// solve's starting guess too), the voidage of the last step and the step count. Everything
  /// else is rebuilt inside each step, so restore(state()) continues bitwise (checkpoints).
  struct State {
    std::vector<double> u, v, p, eps;
    long step = 0;
    /// lagged_cholesky: the matrix values of the factor in use (empty: none yet), its age in
    /// steps, the last solve's iterations and the sum of the iterations since the factor
    /// (lagged_factor_stale's inputs); restore() refactorises from the values.
    std::vector<double> factor_values;
    std::int64_t factor_age = 0;
    std::int32_t pcg_iterations = 0;
    std::int64_t factor_iterations = 0;
  };
  State state() const {
    return {u_, v_, p_, eps_, step_count_, factor_values_, factor_age_, last_pcg_iterations_,
            factor_iterations_};
  }
  /// Restores a state() of a solver on the same grid; throws std::invalid_argument naming the
  /// field whose size does not match this grid.
  void restore(const State& s);

  /// Face velocities: u on x-faces (index j * x_faces_per_row + i), v on y-faces (j * nx + i).
  /// The largest dt at which a particle-free face in a flow U along y keeps
  /// explicit_stability <= 1 [s].
  double max_stable_dt(double U) const;
  const std::vector<double>& u_faces() const { return u_; }
  const std::vector<double>& v_faces() const { return v_; }
  /// Pressure at cell centres [Pa] (full pressure, hydrostatic included; p = 0 at the top face).
  const std::vector<double>& pressure() const { return p_; }
  /// Voidage the faces were last computed with (eps_new of the last step) [-].
  const std::vector<double>& voidage() const { return eps_; }

  /// Cell-centred interstitial velocity: mean of the cell's two faces (walls 0) [m/s].
  double ux_cell(int c) const;
  double uy_cell(int c) const;
  /// Cell-centred pressure gradient [Pa/m]: mean of the gradients on the cell's two faces
  /// (central difference inside); at a wall or the inlet, the other face alone; the top row
  /// uses the Dirichlet value p = 0 at distance dy/2.
  double dpdx_cell(int c) const;
  double dpdy_cell(int c) const;
  /// Whether the pressure factor is taken by rows of cells (nx <= max_row_block_cells), else
  /// sparse.
  bool pressure_factor_by_rows() const { return row_blocks_; }
  /// ux_cell, uy_cell, dpdx_cell and dpdy_cell of every cell, in one pass (the same values).
  void cell_fields(std::span<double> ux, std::span<double> uy, std::span<double> dpdx,
                   std::span<double> dpdy) const;
  /// Superficial velocity eps_f v_f on y-face (i, j) [m/s].
  double superficial_vy(int i, int j) const;
  /// Mean pressure of cell row j [Pa].
  double row_mean_pressure(int j) const;
  /// Mean pressure of the bottom cell row minus that of the top cell row [Pa].
  double pressure_drop() const;
  /// Pressure at the inlet face [Pa]: the bottom row's mean extrapolated linearly over the half
  /// cell below its centre (from the row above, or from the outlet's p = 0 when ny = 1). The
  /// outlet face holds p = 0, so this is the drop across the whole column, as a manometer at
  /// the distributor reads it.
  double inlet_pressure() const;

 private:
  struct Stability {
    double number = 0;
    char dir = 'y';
    int i = 0, j = 0;
    double dt_ratio = 0;  ///< min over faces of (rho eps_f/dt) / (E_f - B_f/2): stable dt / dt
  };
  Stability stability_;  ///< of the last momentum assembly
  double explicit_weight(double m_e, double m_w, double m_n, double m_s, double inv_hx,
                         double inv_hy, double eps_f) const;
  void track_stability(double explicit_w, double inertia, double drag, char dir, int i, int j);
  int xface(int i, int j) const { return j * grid_.x_faces_per_row() + i; }
  int yface(int i, int j) const { return j * grid_.nx + i; }
  int cell(int i, int j) const { return j * grid_.nx + i; }
  int left_cell_of_xface(int i) const;   // -1 at the wall
  int right_cell_of_xface(int i) const;  // -1 at the wall
  int right_xface_of_cell(int i) const { return grid_.periodic_x ? (i + 1) % grid_.nx : i + 1; }
  bool xface_is_wall(int i) const {
    return !grid_.periodic_x && (i == 0 || i == grid_.nx);
  }

  void validate_input(const FluidStepInput& in) const;
  void check_field_finite(std::span<const double> f, const char* name) const;
  void compute_face_voidage(std::span<const double> eps, std::vector<double>& eps_fx,
                            std::vector<double>& eps_fy) const;
  void assemble_momentum(const FluidStepInput& in);
  void assemble_pressure(const FluidStepInput& in);
  void solve_pressure(FluidStepReport& rep);
  void correct_velocity(const FluidStepInput& in);
  void diagnose(const FluidStepInput& in, FluidStepReport& rep) const;
  void check_result() const;
  long matrix_index(int row, int col) const;

  FluidGrid grid_;
  FluidProperties props_;
  SideWall side_wall_;
  PressureSolverKind solver_kind_;
  long step_count_ = 0;

  // State.
  std::vector<double> u_, v_, p_, eps_;
  // Per-step work (sized once).
  std::vector<double> eps_fx_old_, eps_fy_old_, eps_fx_new_, eps_fy_new_;
  std::vector<double> a_u_, a_v_;          // A_f
  std::vector<double> ustar_, vstar_;      // R_f / A_f
  std::vector<double> t_x_, t_y_;          // T_f
  std::vector<double> diag_;               // the pressure matrix's diagonal, per cell
  // Pressure equation.
  Eigen::SparseMatrix<double> matrix_;
  Eigen::VectorXd rhs_, solution_, residual_work_;
  std::vector<long> diag_index_;                 // per cell
  std::vector<long> x_off_lr_, x_off_rl_;        // per x-face (or -1)
  std::vector<long> y_off_lr_, y_off_rl_;        // per y-face (or -1)
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double>>
      cg_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> cholesky_;
  bool pattern_analysed_ = false;
  // lagged_cholesky: the matrix values the factor was computed from, its age in steps, the last
  // lagged solve's iterations and their sum since the factor (lagged_factor_policy.hpp).
  std::vector<double> factor_values_;
  std::int64_t factor_age_ = 0;
  std::int32_t last_pcg_iterations_ = 0;
  std::int64_t factor_iterations_ = 0;
  Eigen::VectorXd pcg_r_, pcg_z_, pcg_d_, pcg_q_;
  /// Narrow grids (nx <= max_row_block_cells) take the factor by rows of cells.
  bool row_blocks_ = false;
  RowBlockFactor row_factor_;
  bool factorise(const Eigen::SparseMatrix<double>& m);
  void factor_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, bool preconditioner = false) const;
  bool solve_lagged(double tol);
  void pressure_product(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  double iterative_tolerance(const FluidStepReport& rep, double rhs_norm) const;
  void factorise_and_solve();
};

}  // namespace fluidbed::cfd
