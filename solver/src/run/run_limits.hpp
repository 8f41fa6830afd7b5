#pragma once
// Limits of the coupled run that coupled_run.cpp and coupling_interval.cpp share.

namespace fluidbed::run_limits {

/// A linear relaxation dv/dt = (u - v)/tau held explicit over dt has the amplification
/// |1 - dt/tau|: it diverges beyond dt = 2 tau [-].
constexpr double explicit_drag_limit = 2.0;
/// The loosest voidage a packed bed of spheres reaches (random loose packing is about 0.44,
/// Onoda & Liniger 1990; 0.5 bounds it): the checks before packing use the relaxation time
/// there, the largest a packed bed can have [-].
constexpr double loosest_packed_voidage = 0.5;
/// During a run, the automatic interval keeps the next dt_cfd at this fraction of the dt at
/// which the last fluid step's explicit number would have reached 1. The margin covers the
/// change of the state over one fluid step (the bound is measured one step behind) [-].
constexpr double adaptive_fluid_safety = 0.8;
/// The automatic interval grows back towards its nominal value by at most this factor per
/// fluid step (it drops at once where the bounds require) [-].
constexpr double adaptive_growth = 1.25;

}  // namespace fluidbed::run_limits
