#pragma once
// The simulated pipe: a flooded tube of nominal radius along the world y axis (station s = y, m),
// with deformations (oval section, inward dent, constriction ring, corrugation) and a centreline
// that bends and drifts. World frame: x starboard of the pipe's start direction, y along the pipe,
// z up (m). Cross-sections are the planes y = s; clock angles are measured in them from up (+z,
// 12 o'clock) towards +x (3 o'clock), in rad. Immutable after construction, thread-safe.
// Differs from a true bent tube: sections stay normal to y, not to the bent axis (the error is
// 1 - cos(slope), < 0.2 % for the gentle slopes the options allow).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::sim {

// An inward dent: a smooth (raised-cosine in both directions) push of the wall towards the axis.
struct DentOptions {
  double station_m = 10.0;         // centre of the dent along the pipe
  double depth_m = 0.05;           // largest radial intrusion, at the centre (0 < depth < radius)
  double axial_width_m = 0.6;      // full length along the pipe over which the wall is pushed in
  double angular_width_rad = 1.2;  // full angular extent in the section (0 < w <= 2*pi)
  double clock_h = 12.0;           // clock position of the deepest point (12 top, 3 starboard, 6 bottom)
};

// A constriction ring: the whole section shrinks by a fraction of the radius, with smooth ramps.
struct ConstrictionOptions {
  double start_m = 20.0;               // station where the ramp-in starts
  double end_m = 22.0;                 // station where the ramp-out ends
  double ramp_m = 0.5;                 // length of each smooth ramp (<= half the interval)
  double radius_loss_fraction = 0.15;  // fractional radius loss in the flat middle (0..0.9)
};

// An oval (elliptical) section over an interval; the area is kept (a = r*sqrt(k), b = r/sqrt(k)).
struct EllipseOptions {
  double start_m = 5.0;
  double end_m = 15.0;
  double ramp_m = 1.0;              // smooth transition from round to the full aspect ratio
  double aspect_ratio = 1.2;        // major / minor semi-axis (>= 1)
  double major_axis_clock_h = 3.0;  // clock direction of the major axis (3 = horizontal)
};

// Corrugation: a radial ripple r + A*sin(2*pi*s/pitch) over an interval (culvert corrugations).
struct CorrugationOptions {
  double start_m = 0.0;
  double end_m = 1e9;
  double amplitude_m = 0.01;  // half peak-to-peak radial ripple
  double pitch_m = 0.15;      // axial period of the ripple
};

// A gentle bend: the axis moves smoothly (smootherstep) by the offsets between start and end and
// stays shifted after it, like a pipe laid around an obstacle.
struct BendOptions {
  double start_m = 10.0;
  double end_m = 20.0;
  double lateral_offset_m = 0.3;   // +x shift of the axis reached at end_m
  double vertical_offset_m = 0.0;  // +z shift of the axis reached at end_m
};

// A settled deposit on the invert: the section below a level line (height_m above the lowest wall
// point) is solid, with smooth ramps of its height at both ends. Ping1D and Ping360 see its top.
struct DepositOptions {
  double start_m = 10.0;
  double end_m = 16.0;
  double ramp_m = 0.5;     // length of each ramp of the height (<= half the interval)
  double height_m = 0.09;  // in the flat middle, above the invert (0 < height < radius)
};

struct PipeOptions {
  // Nominal inner radius. Paper: 46 cm diameter pipe -> 0.23 m.
  double radius_m = 0.23;
  // Length of the pipe; beyond [0, length] the nominal section continues, unless open_far_end: then
  // past length_m is open water (a culvert's outlet), no wall in any direction.
  double length_m = 40.0;
  bool open_far_end = false;
  // Steady drift of the axis per metre of station (slopes; keep below ~0.05 for "gentle").
  double drift_lateral_m_per_m = 0.0;
  double drift_vertical_m_per_m = 0.0;
  std::vector<DentOptions> dent;
  std::vector<ConstrictionOptions> constriction;
  std::vector<EllipseOptions> ellipse;
  std::vector<CorrugationOptions> corrugation;
  std::vector<BendOptions> bend;
  std::vector<DepositOptions> deposit;
};
std::vector<std::string> validate(const PipeOptions& options);  // empty = valid

enum class DefectType { Dent, Constriction, Ellipse, Corrugation, Bend, Deposit };
std::string to_string(DefectType type);
bool parse(std::string_view text, DefectType& type);

// Ground truth of one deformation, as an inspection report would list it.
struct Defect {
  DefectType type = DefectType::Dent;
  double start_m = 0.0;
  double end_m = 0.0;
  // Dent: depth (m). Constriction: radius loss fraction. Ellipse: aspect ratio. Corrugation:
  // amplitude (m). Bend: axis displacement (m). Deposit: height above the invert (m).
  double magnitude = 0.0;
  std::optional<double> clock_h;  // dent deepest point, ellipse major axis, bend direction
};

struct RayHit {
  double range_m = 0.0;                               // distance from the ray origin along the unit direction
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, pointing out of the water
};

class PipeModel {
 public:
  explicit PipeModel(const PipeOptions& options);  // throws std::invalid_argument on invalid options

  // Wall distance from the axis at a station and clock angle (m): the pipe's, or a deposit's top.
  double wall_radius_m(double station_m, double clock_rad) const;
  // The pipe's own wall, deposits left out (m).
  double pipe_radius_m(double station_m, double clock_rad) const;
  // Height of the deposits' top above the invert at a station (m, 0 where there is none).
  double deposit_height_m(double station_m) const;
  // Axis position (x, z) at a station (m, world).
  Eigen::Vector2d centreline_m(double station_m) const;
  // Axis point at a station in world coordinates (x_c, s, z_c).
  Eigen::Vector3d centre_world_m(double station_m) const;
  // Implicit wall function: distance from the axis minus the wall radius (m); < 0 in the water.
  double implicit_m(const Eigen::Vector3d& point_world_m) const;
  bool inside(const Eigen::Vector3d& point_world_m) const { return implicit_m(point_world_m) < 0.0; }
  // Outward unit normal of the wall surface near a point (gradient of the implicit function).
  Eigen::Vector3d normal_at(const Eigen::Vector3d& point_world_m) const;

  // First wall crossing along origin + t*direction for t in [min_range_m, max_range_m]: adaptive
  // marching on the implicit function, then bisection to < 1 um. nullopt when the ray stays in the
  // water that far, or when the point at min_range_m is not in the water. direction need not be unit.
  std::optional<RayHit> intersect(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& direction,
                                  double max_range_m, double min_range_m = 0.0) const;

  const std::vector<Defect>& defects() const { return defects_; }
  const PipeOptions& options() const { return options_; }

 private:
  PipeOptions options_;
  std::vector<Defect> defects_;
};

// Clock position (hours, 12 = up, 3 = starboard) to the section angle in rad, and back (0..12).
double clock_to_rad(double clock_h);
double rad_to_clock(double clock_rad);

}  // namespace pipescan::sim
