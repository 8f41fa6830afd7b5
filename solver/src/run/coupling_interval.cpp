// The coupled run's coupling interval after each fluid step: the automatic interval's bounds,
// the drag's stop, and what a run says once about its closure and its coupling.
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/instability.hpp"

#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/format.hpp"

#include "run_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace fluidbed {

using namespace run_limits;

namespace {
std::string num(double x) { return theory::format_number(x, 6); }
}  // namespace

std::string CoupledRun::coupling_remedy(double limit_dt) const {
  const double dt = dem_->config().dt;
  const long allowed = static_cast<long>(limit_dt / dt);
  if (allowed >= 1)
    return "allowed range coupling.interval <= " + std::to_string(allowed) +
           " (coupling.interval = 0 follows it)";
  return "no coupling interval is within it at dem.dt = " + num(dt) +
         " s: a dem.dt <= " + num(limit_dt) + " s would be (softer particles.E where the "
         "contacts need it), or smoother cell voidage (fluid.voidage_method = \"kernel\", or "
         "coarser fluid cells) where the least limit sits in a dense cell";
}

void CoupledRun::adapt_interval(double explicit_stable_dt, double min_coupling_limit) {
  // The automatic interval follows the state of the run: never beyond the nominal value set
  // at the start, and below the two bounds measured on the last fluid step (the fluid's
  // explicit number, the coupling's stability limit, coupling_stability.hpp).
  const double dt = dem_->config().dt;
  double bound = nominal_interval_;
  if (std::isfinite(explicit_stable_dt)) bound = std::min(bound, adaptive_fluid_safety * explicit_stable_dt / dt);
  if (std::isfinite(min_coupling_limit))
    bound = std::min(bound, scene_.config().coupling.stability_fraction * min_coupling_limit / dt);
  const int target = std::max(1, static_cast<int>(bound));
  const int next = target < interval_
                       ? target
                       : std::min(target, std::max(interval_ + 1,
                                                   static_cast<int>(adaptive_growth * interval_)));
  if (next != interval_) ++summary_.coupling_interval_changes;
  interval_ = next;
  summary_.coupling_interval_min = std::min(summary_.coupling_interval_min, interval_);
  summary_.coupling_interval_max = std::max(summary_.coupling_interval_max, interval_);
}

void CoupledRun::check_coupling(const coupling::ExchangeLedger& ledger) {
  summary_.min_relaxation_time = std::min(summary_.min_relaxation_time, ledger.min_relaxation_time);
  summary_.min_coupling_limit = std::min(summary_.min_coupling_limit, ledger.min_coupling_limit);
  summary_.min_particle_voidage = std::min(summary_.min_particle_voidage, ledger.min_eps);
  summary_.max_particle_Re = std::max(summary_.max_particle_Re, ledger.max_Re);
  // The closure beyond its stated validity: said once (the registry looked up until then).
  if (!closure_noted_) {
    const auto& info = theory::closure_info(scene_.config().fluid.closure);
    if (ledger.min_eps < info.eps_min || ledger.max_Re > info.Re_max) {
      closure_noted_ = true;
      if (verbose_)
        std::printf("[run] note: closure %s evaluated beyond its validity (eps in [%g, %g], "
                    "Re <= %g) at t = %s s: least particle voidage %s, largest particle Re %s "
                    "(summary.json: min_particle_voidage, max_particle_Re)\n",
                    std::string(info.name).c_str(), info.eps_min, info.eps_max, info.Re_max,
                    num(t_).c_str(), num(ledger.min_eps).c_str(), num(ledger.max_Re).c_str());
    }
  }
  if (adaptive_interval_) adapt_interval(last_fluid_.explicit_stable_dt, ledger.min_coupling_limit);
  summary_.max_coupling_number =
      std::max(summary_.max_coupling_number, dt_cfd() / ledger.min_coupling_limit);
  if (adaptive_interval_ && interval_ == 1 && dt_cfd() > ledger.min_coupling_limit &&
      !coupling_noted_) {
    coupling_noted_ = true;
    if (verbose_)
      std::printf("[run] note: at t = %s s one DEM step is beyond the coupling's stability limit "
                  "a* m/K' = %s s (least particle voidage %s, largest Re %s); %s\n",
                  num(t_).c_str(), num(ledger.min_coupling_limit).c_str(),
                  num(ledger.min_eps).c_str(), num(ledger.max_Re).c_str(),
                  coupling_remedy(ledger.min_coupling_limit).c_str());
  }
  if (dt_cfd() > explicit_drag_limit * ledger.min_relaxation_time) {
    // The drag is held over the N DEM steps of a fluid step: a particle whose relaxation
    // time m/K is below dt_cfd/2 overshoots the fluid velocity and the pair diverges.
    std::ostringstream os;
    os << "coupling: unstable run at t = " << num(t_) << " s (fluid step "
       << summary_.fluid_steps + 1 << "): dt_cfd = " << num(dt_cfd()) << " s (coupling.interval "
       << interval_ << " x dem.dt) exceeds " << num(explicit_drag_limit)
       << " x the smallest particle relaxation time m/K = " << num(ledger.min_relaxation_time)
       << " s (drag held explicit over a fluid step diverges beyond it; least particle voidage "
       << num(ledger.min_eps) << ", largest Re " << num(ledger.max_Re)
       << "); the coupling's stability limit a* m/K' is " << num(ledger.min_coupling_limit)
       << " s: " << coupling_remedy(ledger.min_coupling_limit);
    throw Instability(os.str());
  }
}

}  // namespace fluidbed
