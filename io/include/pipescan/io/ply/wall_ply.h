#pragma once
// The pipe wall as PLY files that CloudCompare, MeshLab and Open3D open (the cloud written with PCL,
// the mesh streamed by hand in the same layout, without PCL's per-face allocations):
// - the point cloud: one vertex per detected wall point, with x, y, z (m; pipe frame: x starboard,
//   y along the pipe, z up) and the scalar properties intensity, range, angle, station, deviation;
// - the surface mesh: a sections x angle-bins grid of vertices joined into triangles, each vertex
//   coloured (red, green, blue, alpha) by the caller for its radial deviation (the mesh keeps only
//   xyz and colour, as PCL's mesh writer would, so the deviation's value is in the cloud and in sections.csv).
// Binary little-endian by default, ASCII on request. Errors name the file.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

enum class PlyEncoding { Binary, Ascii };

struct WallPoint {
  float x_m = 0, y_m = 0, z_m = 0;
  float intensity = 0;    // echo strength of the detection (0..255)
  float range_m = 0;      // sonar range of the detection
  float angle_rad = 0;    // head angle of the ping
  float station_m = 0;    // along-pipe distance
  float deviation_m = 0;  // radial deviation from the base circle (+ outward)
};

struct WallMesh {
  int rows = 0;     // sections
  int columns = 0;  // angle bins per section (the grid closes around the pipe)
  std::vector<std::array<float, 3>> vertices_m;  // rows * columns, row-major; NaN = no data there
  std::vector<std::array<std::uint8_t, 3>> colours;  // per vertex
};

Result<void> write_wall_cloud(const std::filesystem::path& file, std::span<const WallPoint> points,
                              PlyEncoding encoding = PlyEncoding::Binary);
Result<std::vector<WallPoint>> read_wall_cloud(const std::filesystem::path& file);

// Triangles join neighbouring vertices that all have data; the last column joins the first.
Result<void> write_wall_mesh(const std::filesystem::path& file, const WallMesh& mesh,
                             PlyEncoding encoding = PlyEncoding::Binary);

}  // namespace pipescan::io
