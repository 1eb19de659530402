#pragma once
// The pipe wall as PLY files that CloudCompare, MeshLab and Open3D open, streamed by hand in PCL's
// layout (PCL reads them back in the tests): PCL's writers want the whole cloud or mesh in memory
// (and a heap vector per face), which grows with the log; these hold one point or one row at a time.
// - the point cloud: one vertex per detected wall point, with x, y, z (m; pipe frame: x starboard,
//   y along the pipe, z up) and the scalar properties intensity, range, angle, station, deviation;
// - the surface mesh: a sections x angle-bins grid of vertices joined into triangles, each vertex
//   coloured (red, green, blue, alpha) by the caller for its radial deviation (the mesh keeps only
//   xyz and colour, as PCL's mesh writer would, so the deviation's value is in the cloud and in
//   sections.csv).
// Binary little-endian by default, ASCII on request. Errors name the file.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/output/output_file.h"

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
  int rows = 0;                                  // sections
  int columns = 0;                               // angle bins per section (the grid closes around the pipe)
  std::vector<std::array<float, 3>> vertices_m;  // rows * columns, row-major; NaN = no data there
  std::vector<std::array<std::uint8_t, 3>> colours;  // per vertex
};

// The cloud point by point: open with the number of points that will follow (the PLY header comes
// first), add() each, finish() checks the count and commits the file.
class WallCloudWriter {
 public:
  static Result<WallCloudWriter> open(const std::filesystem::path& file, std::size_t points,
                                      PlyEncoding encoding = PlyEncoding::Binary);
  void add(const WallPoint& p);
  Result<void> finish();

 private:
  WallCloudWriter(OutputFile out, std::size_t points, PlyEncoding encoding);
  OutputFile out_;
  std::size_t expected_ = 0, written_ = 0;
  PlyEncoding encoding_;
};

Result<void> write_wall_cloud(const std::filesystem::path& file, std::span<const WallPoint> points,
                              PlyEncoding encoding = PlyEncoding::Binary);
Result<std::vector<WallPoint>> read_wall_cloud(const std::filesystem::path& file);

// Triangles join neighbouring vertices that all have data; the last column joins the first.
Result<void> write_wall_mesh(const std::filesystem::path& file, const WallMesh& mesh,
                             PlyEncoding encoding = PlyEncoding::Binary);
// The same mesh row by row: row(r, vertices, colours) fills row r's `columns` vertices (NaN = no
// data) and colours. It is called three times per row (counts for the header, vertices, faces), so
// only two rows are ever held.
using WallMeshRow = std::function<void(int row, std::span<std::array<float, 3>> vertices_m,
                                       std::span<std::array<std::uint8_t, 3>> colours)>;
Result<void> write_wall_mesh(const std::filesystem::path& file, int rows, int columns, const WallMeshRow& row,
                             PlyEncoding encoding = PlyEncoding::Binary);

}  // namespace pipescan::io
