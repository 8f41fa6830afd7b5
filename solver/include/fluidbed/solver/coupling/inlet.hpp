#pragma once
// The inlet schedule: superficial inlet velocity U_in(t) from (time, velocity) points.
#include <string_view>
#include <vector>

namespace fluidbed::coupling {

class InletSchedule {
 public:
  enum class Profile { step, ramp };
  /// Throws std::invalid_argument naming inlet.times / inlet.velocities when the arrays differ
  /// in length, are empty, do not start at 0 or are not increasing, or a velocity is negative.
  InletSchedule(std::vector<double> times, std::vector<double> velocities, Profile profile);
  static Profile parse_profile(std::string_view name);

  /// step: the velocity of the last point at or before t; ramp: linear between points, held
  /// after the last.
  double at(double t) const;
  double max_velocity() const;
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& velocities() const { return velocities_; }
  Profile profile() const { return profile_; }

 private:
  std::vector<double> times_, velocities_;
  Profile profile_;
};

}  // namespace fluidbed::coupling
