#pragma once
// Where the two sonars sit on the vehicle and how their readings become wall points (paper: "Geometric
// Centers from Two Sonar Points", the extrinsic step). Frames: body x starboard, y forward, z up (m);
// the cross-section frame is the body (x, z) plane seen from behind. Clock angles are measured from up
// (12 o'clock) growing clockwise seen from behind, i.e. towards starboard. Out: a wall point, or
// nullopt for a non-finite or negative range/angle. Pure, allocation-free, thread-safe. The paper gives
// no extrinsics (paper-code.md 1.4): every offset and the Ping360's zero and sense are options here.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace pipescan::core {

struct Ping360MountingOptions {
  // Position of the Ping360 head (its rotation axis) in the body frame, m. x and z shift every swept wall
  // point; y is recorded for 3-D tools and does not enter the cross-section maths. Any finite value.
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  // Clock hour (seen from behind) that head angle 0 points at: 12 = up (Blue Robotics' default when
  // the head is mounted upright on the nose), 3 = starboard, 6 = down, 9 = port. Fractions allowed.
  // [0, 12]; 0 and 12 are the same direction.
  double zero_clock_hour = 12.0;
  // false: head angles grow clockwise seen from behind (up -> starboard -> down); true: counter-clockwise
  // (a head mounted upside down, or a log written with the other sense).
  bool counter_clockwise = false;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, Ping360MountingOptions& o) {
  v("x_m", o.x_m);
  v("y_m", o.y_m);
  v("z_m", o.z_m);
  v("zero_clock_hour", o.zero_clock_hour);
  v("counter_clockwise", o.counter_clockwise);
}

struct Ping1dMountingOptions {
  // Position of the Ping1D transducer in the body frame, m. It looks straight down (-z), so its wall
  // point is (x_m, z_m - range). y as for the Ping360. Any finite value.
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

template <class V>
void visit_fields(V& v, Ping1dMountingOptions& o) {
  v("x_m", o.x_m);
  v("y_m", o.y_m);
  v("z_m", o.z_m);
}

struct SensorMountingOptions {
  Ping360MountingOptions ping360;
  Ping1dMountingOptions ping1d;
};

// Empty when valid; otherwise one "SensorMountingOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const SensorMountingOptions& options);

// Clock angle (rad, [0, 2 pi), clockwise from up seen from behind) of the Ping360 beam at head_angle_rad.
double ping360_beam_clock_angle_rad(const Ping360MountingOptions& mounting, double head_angle_rad);

// Unit direction (x, z) of a clock angle: (sin a, cos a).
Eigen::Vector2d clock_direction(double clock_angle_rad);

// Clock angle of a point in the cross-section frame, [0, 2 pi); the origin maps to 0.
double clock_angle_of(const Eigen::Vector2d& point_m);

// Ping360 (head angle rad, one-way range m) -> wall point (x, z) in the body cross-section frame.
std::optional<Eigen::Vector2d> ping360_wall_point(const Ping360MountingOptions& mounting,
                                                  double head_angle_rad, double range_m);

// Ping1D range (m) -> wall point (x, z) straight below the transducer.
std::optional<Eigen::Vector2d> ping1d_wall_point(const Ping1dMountingOptions& mounting, double range_m);

}  // namespace pipescan::core
