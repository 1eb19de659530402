#pragma once
// The one list of every simulator option's config key, shared by the TOML loader and the
// scenario.json writer so the two can never disagree. Keys are the field names (STYLE.md).
// visit(v, options) calls v(key, field) for each scalar field in declaration order.
#include "pipescan/sim/simulation.h"

namespace pipescan::sim::detail {

template <class V>
void visit(V&& v, DentOptions& o) {
  v("station_m", o.station_m);
  v("depth_m", o.depth_m);
  v("axial_width_m", o.axial_width_m);
  v("angular_width_rad", o.angular_width_rad);
  v("clock_h", o.clock_h);
}

template <class V>
void visit(V&& v, ConstrictionOptions& o) {
  v("start_m", o.start_m);
  v("end_m", o.end_m);
  v("ramp_m", o.ramp_m);
  v("radius_loss_fraction", o.radius_loss_fraction);
}

template <class V>
void visit(V&& v, EllipseOptions& o) {
  v("start_m", o.start_m);
  v("end_m", o.end_m);
  v("ramp_m", o.ramp_m);
  v("aspect_ratio", o.aspect_ratio);
  v("major_axis_clock_h", o.major_axis_clock_h);
}

template <class V>
void visit(V&& v, CorrugationOptions& o) {
  v("start_m", o.start_m);
  v("end_m", o.end_m);
  v("amplitude_m", o.amplitude_m);
  v("pitch_m", o.pitch_m);
}

template <class V>
void visit(V&& v, BendOptions& o) {
  v("start_m", o.start_m);
  v("end_m", o.end_m);
  v("lateral_offset_m", o.lateral_offset_m);
  v("vertical_offset_m", o.vertical_offset_m);
}

template <class V>
void visit(V&& v, DepositOptions& o) {
  v("start_m", o.start_m);
  v("end_m", o.end_m);
  v("ramp_m", o.ramp_m);
  v("height_m", o.height_m);
}

// Scalars only; the deformation arrays are visited by the callers (they are arrays of tables).
template <class V>
void visit(V&& v, PipeOptions& o) {
  v("radius_m", o.radius_m);
  v("length_m", o.length_m);
  v("open_far_end", o.open_far_end);
  v("drift_lateral_m_per_m", o.drift_lateral_m_per_m);
  v("drift_vertical_m_per_m", o.drift_vertical_m_per_m);
}

template <class V>
void visit(V&& v, TrajectoryOptions& o) {
  v("start_station_m", o.start_station_m);
  v("forward_speed_m_s", o.forward_speed_m_s);
  v("speed_wander_m_s", o.speed_wander_m_s);
  v("start_offset_x_m", o.start_offset_x_m);
  v("start_offset_z_m", o.start_offset_z_m);
  v("lateral_wander_m", o.lateral_wander_m);
  v("vertical_wander_m", o.vertical_wander_m);
  v("max_offset_m", o.max_offset_m);
  v("wander_min_period_s", o.wander_min_period_s);
  v("wander_max_period_s", o.wander_max_period_s);
  v("wander_components", o.wander_components);
  v("roll_wander_rad", o.roll_wander_rad);
  v("pitch_wander_rad", o.pitch_wander_rad);
  v("yaw_wander_rad", o.yaw_wander_rad);
  v("attitude_min_period_s", o.attitude_min_period_s);
  v("attitude_max_period_s", o.attitude_max_period_s);
  v("follow_time_constant_s", o.follow_time_constant_s);
  v("align_with_axis", o.align_with_axis);
  v("grid_step_s", o.grid_step_s);
}

template <class V>
void visit(V&& v, Ping360Options& o) {
  v("range_m", o.range_m);
  v("number_of_samples", o.number_of_samples);
  v("sample_period_ticks", o.sample_period_ticks);
  v("transmit_duration_us", o.transmit_duration_us);
  v("gain_setting", o.gain_setting);
  v("transmit_frequency_khz", o.transmit_frequency_khz);
  v("assumed_speed_of_sound_m_s", o.assumed_speed_of_sound_m_s);
  v("step_grad", o.step_grad);
  v("start_angle_grad", o.start_angle_grad);
  v("stop_angle_grad", o.stop_angle_grad);
  v("ping_rate_hz", o.ping_rate_hz);
  v("mount_x_m", o.mount_x_m);
  v("mount_y_m", o.mount_y_m);
  v("mount_z_m", o.mount_z_m);
  v("head_zero_clock_h", o.head_zero_clock_h);
  v("head_clockwise", o.head_clockwise);
  v("beam_width_in_plane_rad", o.beam_width_in_plane_rad);
  v("beam_width_out_of_plane_rad", o.beam_width_out_of_plane_rad);
  v("rays_in_plane", o.rays_in_plane);
  v("rays_out_of_plane", o.rays_out_of_plane);
  v("max_ray_range_m", o.max_ray_range_m);
  v("echo_level", o.echo_level);
  v("spreading_exponent", o.spreading_exponent);
  v("absorption_db_per_m", o.absorption_db_per_m);
  v("lambert_weight", o.lambert_weight);
  v("specular_weight", o.specular_weight);
  v("specular_width_rad", o.specular_width_rad);
  v("receiver_sigma_s", o.receiver_sigma_s);
  v("vehicle_multipath_gain", o.vehicle_multipath_gain);
  v("wall_reflection_coefficient", o.wall_reflection_coefficient);
  v("ringdown_amplitude", o.ringdown_amplitude);
  v("ringdown_tau_s", o.ringdown_tau_s);
  v("ringdown_rise_s", o.ringdown_rise_s);
  v("noise_sigma", o.noise_sigma);
  v("baseline_offset", o.baseline_offset);
  v("gain_1_scale", o.gain_1_scale);
  v("gain_2_scale", o.gain_2_scale);
  v("speckle", o.speckle);
  v("speckle_correlation_samples", o.speckle_correlation_samples);
  v("dropout_rate", o.dropout_rate);
  v("interference_rate", o.interference_rate);
  v("interference_spikes", o.interference_spikes);
}

template <class V>
void visit(V&& v, Ping1dOptions& o) {
  v("ping_rate_hz", o.ping_rate_hz);
  v("scan_start_m", o.scan_start_m);
  v("scan_length_m", o.scan_length_m);
  v("profile_samples", o.profile_samples);
  v("transmit_duration_us", o.transmit_duration_us);
  v("gain_setting", o.gain_setting);
  v("device_speed_of_sound_m_s", o.device_speed_of_sound_m_s);
  v("mount_x_m", o.mount_x_m);
  v("mount_y_m", o.mount_y_m);
  v("mount_z_m", o.mount_z_m);
  v("distance_noise_m", o.distance_noise_m);
  v("zero_confidence_rate", o.zero_confidence_rate);
  v("min_confidence", o.min_confidence);
  v("echo_peak", o.echo_peak);
  v("noise_floor", o.noise_floor);
  v("ringdown_m", o.ringdown_m);
  v("max_ray_range_m", o.max_ray_range_m);
}

template <class V>
void visit(V&& v, NavOptions& o) {
  v("rate_hz", o.rate_hz);
  v("axis_depth_m", o.axis_depth_m);
  v("fluid_density_kg_m3", o.fluid_density_kg_m3);
  v("atmospheric_pressure_pa", o.atmospheric_pressure_pa);
  v("gravity_m_s2", o.gravity_m_s2);
  v("depth_noise_m", o.depth_noise_m);
  v("attitude_noise_rad", o.attitude_noise_rad);
  v("gyro_noise_rad_s", o.gyro_noise_rad_s);
  v("gyro_bias_rad_s", o.gyro_bias_rad_s);
  v("yaw_drift_rad_s", o.yaw_drift_rad_s);
  v("accel_noise_m_s2", o.accel_noise_m_s2);
  v("accel_bias_m_s2", o.accel_bias_m_s2);
  v("attitude_bias_rad", o.attitude_bias_rad);
}

// [sim] itself.
template <class V>
void visit_top(V&& v, SimulationOptions& o) {
  v("seed", o.seed);
  v("duration_s", o.duration_s);
  v("speed_of_sound_m_s", o.speed_of_sound_m_s);
}

// Calls f(name, vector) for each deformation array of tables under [sim.pipe].
template <class F>
void visit_deformations(F&& f, PipeOptions& o) {
  f("dent", o.dent);
  f("constriction", o.constriction);
  f("ellipse", o.ellipse);
  f("corrugation", o.corrugation);
  f("bend", o.bend);
  f("deposit", o.deposit);
}

}  // namespace pipescan::sim::detail
