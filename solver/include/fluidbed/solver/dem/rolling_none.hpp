#pragma once
// Contact sub-model 5/5: rolling resistance, none. Smooth spheres roll freely; the paper
// (Tables 1 and 2) specifies no rolling friction, and Di Renzo & Di Maio (2004) model none.
// Kept as an explicit sub-model so the fixed call order matches LAMMPS granular_model.h
// (normal, damping, tangential, rolling, twisting) and a model can be slotted in later.
namespace fluidbed::dem {

/// Rolling-resistance torque magnitude [N m]: identically zero for this model.
inline constexpr double rolling_torque_none() { return 0.0; }

/// The sub-model as a policy of ContactLaw (contact_model.hpp).
struct NoRolling {
  static constexpr bool active = false;
  static constexpr double torque() { return rolling_torque_none(); }
};

}  // namespace fluidbed::dem
