#pragma once
// Particle-to-cell weights: the voidage field and the kernel that interpolates fluid quantities to
// particles and spreads particle forces back to cells. The same weights w_ic are used for all of
// them, so the momentum handed to the particles equals the momentum taken from the fluid.
//
// Grid: nx x ny cells over [0, W] x [0, H], one cell deep (depth D >= the particle diameter, so
// every sphere lies inside the cell's z range: the paper's monolayers, spec README item 7).
//
// Methods (VoidageMethod):
//  - exact: w_ic = |sphere_i cut by cell c| / V_p, by inclusion-exclusion over quadrant volumes
//    Q(a, b) = |sphere and x > a and y > b|. A face cutting in one direction only gives a closed
//    form: the spherical segment pi h^2 (3R - h)/3. A corner cut is the integral over x of
//    A(x) = rho^2 [pi/2 - asin(t) - t sqrt(1 - t^2)], t = b/rho, the area of the slice disc of
//    radius rho(x) = sqrt(R^2 - x^2) above b, also in closed form (by parts: three arctangents,
//    sphere_quadrant_volume in voidage.cpp; exact to round-off). The weights sum to 1 to
//    round-off, so the solid volume is exact. With
//    nx = 1 (a 1D column) only segments occur. The result is a continuous
//    function of the particle position, so d(eps)/dt has no jumps when a particle crosses a
//    face. The paper's cells are only 2.5 to 4 diameters wide, where centroid binning is noisy.
//  - kernel: a separable linear hat ("cloud in cell") of one cell half-width around the centre,
//    w_ic = h(x_i - x_c)/dx * h(y_i - y_c)/dy. Weight that would fall outside a wall is folded
//    back into the boundary cell. It is smoother than exact and cheaper, and blurs the bed
//    surface over one more cell.
// Voidage eps_c = 1 - sum_i w_ic V_p,i / Omega_c, limited to [eps_floor, eps_ceiling].
#include <array>
#include <functional>
#include <span>
#include <string_view>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace fluidbed::coupling {

enum class VoidageMethod { exact, kernel };
std::string_view to_string(VoidageMethod m);
/// Throws std::invalid_argument naming the key `fluid.voidage_method` and the choices.
VoidageMethod parse_voidage_method(std::string_view name);

struct CellGrid {
  int nx = 1, ny = 1;
  double width = 0, height = 0, depth = 0;  ///< [m]
  bool periodic_x = false;
  double dx() const { return width / nx; }
  double dy() const { return height / ny; }
  double cell_volume() const { return dx() * dy() * depth; }
  int cells() const { return nx * ny; }
};

/// Sparse particle-to-cell weights: particle i owns slots [i*slots, (i+1)*slots).
class CellWeights {
 public:
  CellWeights(const CellGrid& grid, VoidageMethod method, double max_radius);

  /// Recomputes all weights from particle centres and radii.
  void update(std::span<const double> x, std::span<const double> y,
              std::span<const double> radius);

  /// eps_c from the weights, limited to [eps_floor, eps_ceiling]; returns the number of cells
  /// that were limited.
  int voidage(std::span<const double> radius, double eps_floor, double eps_ceiling,
              std::vector<double>& eps) const;

  /// sum_c w_ic field_c: a cell field at particle i.
  double at_particle(std::size_t i, std::span<const double> cell_field) const {
    double s = 0.0;
    const std::size_t base = i * slots_;
    for (std::size_t k = 0, n = slots_in_sums(i); k < n; ++k) s += weight_[base + k] * cell_field[cell_[base + k]];
    return s;
  }
  /// cell_field_c += w_ic value for every slot of particle i.
  void spread(std::size_t i, double value, std::span<double> cell_field) const {
    const std::size_t base = i * slots_;
    const std::size_t used = used_[i];
    double sink = 0.0;
    for (std::size_t k = 0, n = slots_in_sums(i); k < n; ++k) {
      double* t = k < used ? &cell_field[cell_[base + k]] : &sink;
      *t += weight_[base + k] * value;
    }
  }

  /// at_particle of several cell fields in one pass over the particle's slots (the same sums,
  /// term by term, as one at_particle per field): out[f] = sum_c w_ic fields[f]_c. Slots > 0:
  /// the sums' slot count fixed at compile time, which must be uniform_slots_in_sums() (see
  /// with_uniform_slots); 0: read per particle.
  template <std::size_t N, std::size_t Slots = 0>
  std::array<double, N> at_particle(std::size_t i,
                                    const std::array<std::span<const double>, N>& fields) const {
    std::array<double, N> out{};
    const std::size_t base = i * slots_;
    for (std::size_t k = 0, n = Slots > 0 ? Slots : slots_in_sums(i); k < n; ++k) {
      const double w = weight_[base + k];
      const int c = cell_[base + k];
      for (std::size_t f = 0; f < N; ++f) out[f] += w * fields[f][c];
    }
    return out;
  }
  /// spread of several values in one pass (the same additions as one spread per field).
  template <std::size_t N>
  void spread(std::size_t i, const std::array<double, N>& values,
              const std::array<std::span<double>, N>& fields) const {
    spread_where(i, values, fields, [](int) { return true; });
  }

  /// The spread of one value per particle, values(i) -> std::array<double, N>, over all the
  /// particles at once, in parallel over the particle ranges of update(), with the bits of
  /// spread(i, values(i), fields) for i = 0, 1, ... in turn. A cell's sum is a chain of
  /// additions in particle order, so each range adds into the cells whose first contribution is
  /// its own (the cell's owner: the lowest range with a used slot on it), and the slots on a
  /// cell owned by an earlier range (deferred_) are added after a barrier, range by range, in
  /// order. With particles roughly in spatial order (the packing's layers) few slots are
  /// deferred; with none in order the deferred pass is the serial spread.
  template <std::size_t N, class Values>
  void spread_all(const Values& values, const std::array<std::span<double>, N>& fields) const {
    const auto add = [&](std::size_t i, std::size_t slot) {
      const std::array<double, N> v = values(i);
      const double w = weight_[slot];
      const int c = cell_[slot];
      for (std::size_t f = 0; f < N; ++f) fields[f][c] += w * v[f];
    };
    const bool one_range = ranges() == 1;
    for_ranges(
        [&](int r, std::size_t i0, std::size_t i1) {
          with_uniform_slots([&](auto slots) {
            if (one_range) {  // no cell is deferred: the serial spread itself
              for (std::size_t i = i0; i < i1; ++i) spread_where<N, slots>(i, values(i), fields, [](int) { return true; });
              return;
            }
            // the slots on an earlier range's cell are deferred
            const auto owned = [&](int c) { return owner_[static_cast<std::size_t>(c)] == r; };
            for (std::size_t i = i0; i < i1; ++i) spread_where<N, slots>(i, values(i), fields, owned);
          });
        },
        [&] {
          for (const auto& slots : deferred_)
            for (const std::size_t slot : slots) add(slot / slots_, slot);
        });
  }

  /// Particle ranges of the parallel passes, fixed by update(): range r holds particles
  /// [range_begin(r), range_begin(r + 1)), whole blocks of `block` particles.
  int ranges() const { return static_cast<int>(range_begin_.size()) - 1; }
  std::size_t range_begin(int r) const { return range_begin_[static_cast<std::size_t>(r)]; }
  /// Slots whose cell an earlier range owns, over all ranges: the serial part of spread_all.
  std::size_t deferred_slots() const {
    std::size_t s = 0;
    for (const auto& d : deferred_) s += d.size();
    return s;
  }
  /// Particles per block of the ranges (a multiple of any block a caller sweeps in).
  static constexpr std::size_t block = 256;
  /// Runs body(r, i0, i1) for every range r, in parallel (a thread per range where the
  /// runtime gives as many; else each thread takes every nt-th range), then, where `after` is
  /// set, after(): on one thread, once every range's body has returned. A thread's body reads
  /// the particles its update() body wrote (after() and spread_all's deferred slots read across
  /// ranges). The ranges are those of the last update(), whatever the thread count since.
  void for_ranges(const std::function<void(int, std::size_t, std::size_t)>& body,
                  const std::function<void()>& after = {}) const;

  /// spread() of the used slots whose cell c has where(c): a fixed trip count where the slots
  /// are few, the others adding into a sink. Slots: as at_particle's.
  template <std::size_t N, std::size_t Slots = 0, class Where>
  void spread_where(std::size_t i, const std::array<double, N>& values,
                    const std::array<std::span<double>, N>& fields, const Where& where) const {
    const std::size_t base = i * slots_;
    const std::size_t used = used_[i];
    std::array<double, N> sink{};
    for (std::size_t k = 0, n = Slots > 0 ? Slots : slots_in_sums(i); k < n; ++k) {
      const double w = weight_[base + k];
      const int c = cell_[base + k];
      const bool real = k < used && where(c);
      for (std::size_t f = 0; f < N; ++f) {
        double* t = real ? &fields[f][c] : &sink[f];
        *t += w * values[f];
      }
    }
  }

  /// Slots a sum (at_particle, spread) runs over for particle i: all of them where there are
  /// few (a fixed trip count, no mispredicted loop exit), else the used ones. An unused slot
  /// adds w = 0 times a finite value, to or from one of the particle's own cells (the exact
  /// weights) or cell 0 (the kernel): a sum that starts at +0 is never -0, so adding +-0
  /// changes no bit.
  std::size_t slots_in_sums(std::size_t i) const { return all_slots_in_sums_ ? slots_ : used_[i]; }
  /// slots_in_sums(i) where it is the same for every particle, else 0.
  std::size_t uniform_slots_in_sums() const { return all_slots_in_sums_ ? slots_ : 0; }
  /// f(std::integral_constant<std::size_t, S>{}) with S = uniform_slots_in_sums() where that is
  /// one of the common counts (2: a column of cells; 4: a 2 x 2 span, the kernel's hat), else
  /// S = 0: a pass over particles then takes at_particle<N, S> with a loop the compiler unrolls
  /// (the same additions in the same order: the same bits).
  template <class F>
  decltype(auto) with_uniform_slots(F&& f) const {
    switch (uniform_slots_in_sums()) {
      case 2: return f(std::integral_constant<std::size_t, 2>{});
      case 4: return f(std::integral_constant<std::size_t, 4>{});
      default: return f(std::integral_constant<std::size_t, 0>{});
    }
  }

  const CellGrid& grid() const { return grid_; }
  VoidageMethod method() const { return method_; }
  std::size_t slots() const { return slots_; }

 private:
  void weights_block(std::size_t i0, std::size_t i1, std::span<const double> x,
                     std::span<const double> y, std::span<const double> radius);
  /// floor of (x - R)/dx, (x + R)/dx, (y - R)/dy, (y + R)/dy: a sphere's extent in cells; and
  /// the cell size dx, dy.
  struct Extent {
    double lo_x, hi_x, lo_y, hi_y, dx, dy;
  };
  /// Particles per weights_block.
  static constexpr std::size_t weights_block_size = block;
  /// touched[c] = 1 for every cell c a used slot of particles [i0, i1) lies on, else 0 (the
  /// owners of spread_all are the lowest range that touched each cell).
  void mark_touched(std::size_t i0, std::size_t i1, std::uint8_t* touched) const;
  /// The exact weights of particle i, but for a sphere inside one cell or cut by one face only:
  /// then its cells and `face`, the distance of that face from the centre (R: none), and true.
  bool exact_weights(std::size_t i, double xi, double yi, double R, const Extent& e, double& face);
  void kernel_weights(std::size_t i, double xi, double yi);

  CellGrid grid_;
  VoidageMethod method_;
  static constexpr std::size_t kernel_slots = 4;  ///< the linear hat's 2 x 2 cells
  std::size_t slots_;
  int span_x_, span_y_;  ///< cells a sphere can touch per direction
  std::vector<int> cell_;
  std::vector<double> weight_;
  /// Slots in use per particle: the slots after them hold weight 0 (on a cell of the particle
  /// for the exact weights, cell 0 for the kernel's), which changes no sum (slots_in_sums).
  std::vector<std::uint32_t> used_;
  bool all_slots_in_sums_ = false;
  std::vector<std::size_t> range_begin_{0, 0};  ///< ranges() + 1 particle indices
  std::vector<int> owner_;                        ///< per cell: the lowest range adding to it
  std::vector<std::vector<std::size_t>> deferred_;  ///< per range: slots on earlier ranges' cells
  std::vector<std::uint8_t> touched_;             ///< ranges() x cells: a used slot of r on c
};

/// Volume of the part of a sphere (centre height y_c, radius R) between the planes y = a and
/// y = b, a <= b: the integral of pi (R^2 - (y - y_c)^2) over [a, b] clipped to the sphere
/// [m^3]. Row solid fractions of a bed (CoupledRun::bed_height, the rain-down plug).
double sphere_slab_volume(double y_c, double R, double a, double b);

/// Volume of a sphere of radius R centred at the origin with x > a and y > b (z unbounded).
double sphere_quadrant_volume(double R, double a, double b);
/// Volume of that sphere inside x0 <= x <= x1, y0 <= y <= y1: the exact method's kernel.
double sphere_box_volume(double R, double x0, double x1, double y0, double y1);

}  // namespace fluidbed::coupling
