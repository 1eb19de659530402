#pragma once
// One Blue Robotics T200 on a 16 V supply: thrust from the ESC's pulse width (the published 2019 curve,
// linear between its points, zero in the dead band), reached through a first-order motor lag.
// docs/simulator.md, "Vehicle dynamics", has the points and where they come from.
#include <string>
#include <vector>

namespace pipescan::sim {

struct T200Options {
  double lag_time_constant_s = 0.05;  // spin-up of the motor and the prop: tens of ms
};
std::vector<std::string> validate(const T200Options& options);  // empty = valid

inline constexpr double kPwmNeutral_us = 1500.0, kPwmMin_us = 1100.0, kPwmMax_us = 1900.0;

// Steady thrust (N, + along the thruster's axis) at a pulse width, clamped to [1100, 1900] us.
double t200_thrust_16v_n(double pwm_us);

class T200Thruster {
 public:
  explicit T200Thruster(const T200Options& options = {});  // throws std::invalid_argument
  // Advances the lag by dt_s towards the pulse width's steady thrust; returns the thrust now.
  double step(double pwm_us, double dt_s);
  double thrust_n() const { return thrust_n_; }

 private:
  T200Options options_;
  double thrust_n_ = 0.0;
};

}  // namespace pipescan::sim
