#pragma once
// Scoring of DEM-CFD results against the Particle Bed Model: pure functions on time series,
// voidage fields and particle positions (no solver state, no I/O; sphere-slab volumes come from
// the solver's coupling geometry). Every function is unit-tested on synthetic inputs with a
// known answer (verification/verify_tests). SI units throughout.
//
//   fit_line               least squares y = a + b t, with R^2 and the slope's standard error
//   surface_slope          initial slope of H(t) after a velocity step (Eq. 7 measurement)
//   steady_stats           mean voidage, spatial and temporal spread over a time window
//   find_bubbles           connected high-voidage regions of one voidage field
//   classify_regime        bubbles tracked over snapshots: homogeneous or bubbling
//   plug_members           the particles connected to the top grid (rain-down plug)
//   plug_state             the plug's interior solid fraction and equivalent thickness
//   rain_down_interface    the interface speed two ways (paper's and tracked)
//   score_relative / score_absolute   a measured value against theory with a tolerance
//   score_below            a measured value against a one-sided bound
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace fluidbed::verification {

// ---------------------------------------------------------------------------- fits

struct LinearFit {
  double intercept = 0;   ///< a
  double slope = 0;       ///< b
  double r2 = 0;          ///< coefficient of determination (1 for a perfect line)
  double slope_stderr = 0;///< standard error of b (0 with fewer than 3 points)
  int n = 0;
};

/// Ordinary least squares y = a + b x. Throws std::invalid_argument for fewer than 2 points,
/// mismatched sizes or all x equal.
LinearFit fit_line(std::span<const double> x, std::span<const double> y);

// ---------------------------------------------------------------------------- Eq. (7)

struct SlopeWindowOptions {
  /// The window ends when the (smoothed) height change reaches this fraction of the predicted
  /// change |H_final - H_0| [-]. 0.4 measures the initial, linear part of the rise.
  double fraction = 0.4;
  /// Skip this long after the step before the window opens [s] (fluid start-up transient).
  double skip = 0.0;
  /// Width of the centred moving average used only to find the window's end [samples].
  int smooth = 5;
  /// Fewest samples in the window; throws when fewer are available.
  int min_points = 5;
};

struct SurfaceSlope {
  LinearFit fit;          ///< H = a + b t over the window; b is the measured dH/dt [m/s]
  double t_begin = 0;     ///< window [s]
  double t_end = 0;
  double H0 = 0;          ///< height at the step (mean of the samples in [t_step - smooth, t_step]) [m]
  bool reached = false;   ///< whether the height change reached `fraction` of the predicted one
};

/// Initial slope of the bed surface H(t) after a step at t_step: linear least squares from
/// t_step + skip until |H - H0| first reaches fraction * |dH_predicted| (smoothed), or the
/// end of the series (reached = false). dH_predicted = H_final - H0 from the theory.
SurfaceSlope surface_slope(std::span<const double> t, std::span<const double> H, double t_step,
                           double dH_predicted, const SlopeWindowOptions& options = {});

/// Bed height of a monolayer of n spheres of volume V_p in a box W x D at voidage eps:
/// H = n V_p / (W D (1 - eps)) [m]. Used for the predicted height change.
double bed_height_at(double eps, double n_particles, double particle_volume, double width,
                     double depth);

// ---------------------------------------------------------------------------- steady state

struct SteadyStats {
  double eps_mean = 0;        ///< time mean of the bed-mean voidage [-]
  double eps_time_std = 0;    ///< standard deviation over time of the bed-mean voidage [-]
  double eps_space_std = 0;   ///< time mean of the spatial (cell) standard deviation [-]
  double H_drift = 0;         ///< slope of H over the window [m/s] (steadiness check)
  int n = 0;
};

/// Statistics over the samples with t in [t_begin, t_end].
SteadyStats steady_stats(std::span<const double> t, std::span<const double> eps_bed,
                         std::span<const double> eps_std, std::span<const double> H,
                         double t_begin, double t_end);

// ---------------------------------------------------------------------------- regime

/// A voidage field on nx x ny cells, c = j * nx + i (j upward), at time t.
struct VoidageField {
  int nx = 0, ny = 0;
  double dx = 0, dy = 0;  ///< cell size [m]
  double t = 0;           ///< [s]
  std::vector<double> eps;
};

struct BubbleOptions {
  double above_mean = 0.15;   ///< a cell is void if eps > eps_mean(bed) + above_mean ...
  double absolute = 0.8;      ///< ... or eps > absolute,
  /// ... and eps > median + noise_sigmas x sigma, sigma = 1.4826 x the median absolute
  /// deviation of the bed cells: a void stands out of the cell-to-cell noise of a uniform bed
  /// of few particles per cell (robust: the bubbles' own cells do not widen it). Without it a
  /// uniform field at eps 0.71 +- 0.085 (a 2D glass bed at 4 mm/s, 4-5 particles per cell)
  /// reads "bubbling" in 20 of 20 realisations (test_scoring.cpp). 2 sigma is about where
  /// eps_mean + above_mean sits in the dense beds the offset was set for (alumina at 0.58 +-
  /// 0.076: the floor leaves its bubbles found), and it clears the glass beds at 0.70-0.74 of
  /// the Ergun, Gidaspow, Rong and Beetstra closures (3 sigma also loses half the alumina
  /// tracks).
  double noise_sigmas = 2.0;
  int min_cells = 2;          ///< a bubble has at least this many connected cells
  /// Rows counted as inside the bed: below `bed_top_fraction` of the bed-height row (the
  /// surface region, where the voidage rises to 1 anyway, is excluded).
  double bed_top_fraction = 0.9;
  double occupied_phi = 0.05; ///< row solid fraction above which a row holds bed [-]
  /// Tracking: a bubble continues in the next snapshot if a bubble's centroid lies within
  /// jitter_cells + max_rise_speed x (t_k - t_(k-1)) / dy cells (Euclidean, in cell units) and
  /// not below by more than one cell. The jitter is the centroid's wander as edge cells cross
  /// the threshold; the speed bounds a bubble's rise: the paper beds' tracks rise at 31-74 mm/s
  /// (alumina at 7-12 mm/s), and a 2D bubble as wide as the 5 mm bed rises at about
  /// 0.5 sqrt(g D) = 0.11 m/s. At 2 ms between snapshots on 0.3 mm cells the bound is 2 cells.
  /// A fixed 4 cells per snapshot (600 mm/s there) matched unrelated voids: the 12 mm/s paper
  /// bed with its snapshots in random order gave 24-34 "rising tracks", as many as in order.
  /// The bound is capped at max_jump_cells (sparse snapshots: the water beds' 20-50 ms on
  /// 0.6-0.8 mm cells would allow 6-10 cells).
  double jitter_cells = 1.0;
  double max_rise_speed = 0.15;  ///< [m/s]
  double max_jump_cells = 4.0;
  /// A track counts as a rising bubble when it lives >= min_track_snapshots snapshots and its
  /// centroid rises by >= min_rise_cells cells.
  int min_track_snapshots = 3;
  double min_rise_cells = 3.0;
  /// Bubbling when the rising tracks exceed the chance level (chance_tracks, when
  /// subtract_chance) by at least this many.
  int min_rising_tracks = 2;
  bool subtract_chance = true;
};

struct Bubble {
  int cells = 0;
  double x = 0, y = 0;    ///< centroid [m]
  double eps_max = 0;
};

/// Bubbles of one field (4-connected void cells inside the bed) and the bed's mean voidage and
/// spread; `bed_rows` returns the number of rows counted as bed.
struct FieldAnalysis {
  std::vector<Bubble> bubbles;
  double eps_mean = 0, eps_std = 0;  ///< over the bed cells [-]
  double threshold = 1;              ///< a void cell's voidage exceeds this [-]
  int bed_rows = 0;
};
FieldAnalysis find_bubbles(const VoidageField& field, const BubbleOptions& options = {});

struct RegimeResult {
  bool bubbling = false;
  int rising_tracks = 0;        ///< bubbles that rose through the bed
  int bubble_detections = 0;    ///< bubbles summed over snapshots
  double snapshots_with_bubbles = 0;  ///< fraction [-]
  double eps_mean = 0;          ///< mean over snapshots [-]
  double eps_std = 0;           ///< mean spatial std over snapshots [-]
  double mean_rise_speed = 0;   ///< mean centroid rise speed of the rising tracks [m/s]
  /// Rising tracks of the same snapshots in reversed time (voids that sink): the chance level
  /// of matching voids that come and go at random places.
  int chance_tracks = 0;
  int snapshots = 0;
};
/// Tracks bubbles over time-ordered snapshots and classifies the regime: bubbling when the
/// rising tracks exceed their chance level by min_rising_tracks.
RegimeResult classify_regime(std::span<const VoidageField> snapshots,
                             const BubbleOptions& options = {});

// ---------------------------------------------------------------------------- rain-down

/// Row solid fraction phi_j = 1 - mean_i eps(i, j) of a field.
std::vector<double> row_solid_fraction(const VoidageField& field);

/// The particles of a plug held against the top grid at y = top (rain-down): those connected
/// to the grid through chains of near-contacts, a pair being near when its centre distance is
/// at most (R_i + R_j)(1 + gap); the chains start at the particles with y + R >= top - 2 R gap.
/// A particle that has left the plug (falling, or resting on nothing) is not a member, however
/// close its row. x in [0, width), periodic across the width when periodic_x. 1 = member.
std::vector<char> plug_members(std::span<const double> x, std::span<const double> y,
                               std::span<const double> R, double width, bool periodic_x,
                               double top, double gap = 0.05);

struct PlugState {
  int members = 0;           ///< particles in the plug
  double volume = 0;         ///< their solid volume [m^3]
  double phi_interior = 0;   ///< solid fraction of the plug interior [-] (0: no interior)
  int interior_slabs = 0;    ///< slabs averaged for phi_interior
  double thickness = 0;      ///< volume / (width depth phi_interior) [m] (0 without interior)
};
/// The plug of `members` (plug_members) in slabs `slab` high from the top down: each slab's
/// solid fraction is the members' exact sphere-slab volume over width x depth x slab. The plug
/// reaches down to the first slab below half of the densest slab; its interior leaves out the
/// top slab (the ordered row at the grid) and the lowest slab above that edge (part-filled),
/// and phi_interior is the mean over the slabs in between (all slabs above the edge when
/// fewer than three).
PlugState plug_state(std::span<const double> y, std::span<const double> R,
                     std::span<const char> members, double width, double depth, double top,
                     double slab);

struct RainDownMeasure {
  double H_plug0 = 0;       ///< initial plug thickness [m] (box top - edge at the drop)
  double t_detach = 0;      ///< time from the drop until the top row leaves the plug [s]
  double speed_paper = 0;   ///< H_plug0 / t_detach [m/s]
  LinearFit tracked;        ///< edge(t) over the tracking window; slope = interface speed
  bool detached = false;    ///< whether the top layer detached within the series
  int points = 0;
};
/// From edge(t) samples (nullopt where there is no plug) after the drop at t_drop, with the box
/// top at `top`: the paper's speed (plug thickness / time until detachment) and a linear fit of
/// the edge over the part where the plug is between `lo` and `hi` fractions of its initial
/// thickness consumed (default 10 % to 90 %).
RainDownMeasure rain_down_interface(std::span<const double> t,
                                    std::span<const std::optional<double>> edge, double t_drop,
                                    double top, double lo = 0.1, double hi = 0.9);

// --------------------------------------------------------------- fluidization curve

/// One level of a staircase ramp of the inlet (a fluidization curve): the samples where the
/// inlet held one velocity, averaged over the last part of the hold.
struct CurveLevel {
  double U = 0;              ///< superficial inlet velocity of the level [m/s]
  double t_begin = 0, t_end = 0;  ///< first and last sample of the level [s]
  double dp = 0;             ///< mean pressure drop over the window [Pa]
  double eps_bed = 0;        ///< mean bed voidage over the window [-]
  /// (mean dp over the window's second half - over its first half) / mean dp: how far the
  /// level still moves when it is read; a settled level is ~0 [-]
  double drift = 0;
  int samples = 0;           ///< samples in the window
  bool up = true;            ///< on the rising branch (before the top level, the top included)
};
/// Groups a time series into levels of constant U_in (a change of more than 1e-9 relative
/// starts a level) and averages the last `window_fraction` of each; the rising branch runs up
/// to the first level of the largest U.
std::vector<CurveLevel> curve_levels(std::span<const double> t, std::span<const double> U_in,
                                     std::span<const double> dp, std::span<const double> eps_bed,
                                     double window_fraction);

/// A branch of a fluidization curve read as a laboratory reads it: the packed line through
/// the levels at U <= packed_max, the plateau over the levels at U >= fluidized_min, and u_mf
/// where the two meet. The packed line has the closure's shape `shape(U)` (the fixed bed's
/// dp/W, ParticleBed::packed_drop_over_weight) times a fitted scale s (least squares);
/// `inverse(r)` is the U where shape(U) = r, so u_mf = inverse(plateau / (s W)).
struct CurveReading {
  double scale = 0;          ///< s: measured packed line over the closure's [-]
  int packed_points = 0;
  double packed_r2 = 0;      ///< of dp against s W shape(U) over the packed levels
  double plateau = 0;        ///< mean dp over the fluidized levels [Pa]
  double plateau_spread = 0; ///< max |dp - plateau| over them [Pa]
  int plateau_points = 0;
  double u_mf = 0;           ///< where the packed line meets the plateau [m/s]; 0: unread
};
CurveReading read_curve(std::span<const CurveLevel> levels, bool up, double W, double packed_max,
                        double fluidized_min, const std::function<double(double)>& shape,
                        const std::function<double(double)>& inverse);

// ---------------------------------------------------------------------------- scores

struct Score {
  double measured = 0, theory = 0;
  double error = 0;        ///< relative |m - t| / |t| or absolute |m - t|, see `relative`
  double tolerance = 0;
  bool relative = true;
  bool upper_bound = false;  ///< score_below: passes when measured < theory (the bound)
  bool pass = false;
};
Score score_relative(double measured, double theory, double tolerance);
Score score_absolute(double measured, double theory, double tolerance);
/// A one-sided bound: passes when measured < bound (finite). theory = bound, tolerance = 0,
/// error = max(0, measured - bound) (how far beyond the bound), relative = false,
/// upper_bound = true (results.json error_kind "upper-bound").
Score score_below(double measured, double bound);

}  // namespace fluidbed::verification
