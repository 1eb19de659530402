#include "pipescan/io/ply/wall_ply.h"

#define PCL_NO_PRECOMPILE
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>

// The cloud's point type: xyz plus our scalar fields, named as the PLY properties. PCL's point
// macros declare anonymous structs in unions, which clang's -Wpedantic reports as extensions.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wgnu-anonymous-struct"
#pragma clang diagnostic ignored "-Wnested-anon-types"
#endif
namespace pipescan::io::detail {
struct EIGEN_ALIGN16 PlyWallPoint {
  PCL_ADD_POINT4D;
  float intensity;
  float range;
  float angle;
  float station;
  float deviation;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
}  // namespace pipescan::io::detail
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

POINT_CLOUD_REGISTER_POINT_STRUCT(pipescan::io::detail::PlyWallPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, intensity, intensity)(
                                      float, range, range)(float, angle, angle)(float, station,
                                                                                station)(float, deviation, deviation))

namespace pipescan::io {

Result<void> write_wall_cloud(const std::filesystem::path& file, std::span<const WallPoint> points,
                              PlyEncoding encoding) {
  pcl::PointCloud<detail::PlyWallPoint> cloud;
  cloud.reserve(points.size());
  for (const WallPoint& p : points) {
    detail::PlyWallPoint q;
    q.x = p.x_m;
    q.y = p.y_m;
    q.z = p.z_m;
    q.intensity = p.intensity;
    q.range = p.range_m;
    q.angle = p.angle_rad;
    q.station = p.station_m;
    q.deviation = p.deviation_m;
    cloud.push_back(q);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  pcl::PLYWriter writer;
  // No "camera" element: PCL's reader complains about the one savePLYFile writes (build notes).
  const int rc = writer.write(file.string(), cloud, encoding == PlyEncoding::Binary, /*use_camera=*/false);
  if (rc != 0) return tl::unexpected(IoError{file, 0, std::nullopt, "ply", "PCL could not write the cloud"});
  return {};
}

Result<std::vector<WallPoint>> read_wall_cloud(const std::filesystem::path& file) {
  pcl::PointCloud<detail::PlyWallPoint> cloud;
  pcl::PLYReader reader;
  if (reader.read(file.string(), cloud) != 0) {
    return tl::unexpected(IoError{file, 0, std::nullopt, "ply", "PCL could not read the cloud"});
  }
  std::vector<WallPoint> points;
  points.reserve(cloud.size());
  for (const auto& q : cloud) {
    points.push_back({q.x, q.y, q.z, q.intensity, q.range, q.angle, q.station, q.deviation});
  }
  return points;
}

// The mesh is written by hand, streaming: PCL's writer wants a pcl::PolygonMesh, whose faces are one
// std::vector each (about 780 000 heap blocks an hour, 40 MB) besides a byte copy of the vertices. The
// output is what PCL writes for the same mesh (same header and properties; PCL reads it back in the test).
Result<void> write_wall_mesh(const std::filesystem::path& file, const WallMesh& mesh, PlyEncoding encoding) {
  const std::size_t n = static_cast<std::size_t>(mesh.rows) * static_cast<std::size_t>(mesh.columns);
  if (mesh.rows < 0 || mesh.columns < 0 || mesh.vertices_m.size() != n || mesh.colours.size() != n) {
    return tl::unexpected(IoError{file, 0, std::nullopt, "ply.mesh", "vertices and colours must be rows x columns"});
  }
  // Only vertices with data are written; triangles are re-indexed onto them.
  std::vector<std::int32_t> index(n, -1);
  std::int32_t vertices = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& v = mesh.vertices_m[k];
    if (std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])) index[k] = vertices++;
  }
  auto at = [&](int r, int c) { return index[static_cast<std::size_t>(r) * mesh.columns + (c % mesh.columns)]; };
  // Each grid cell (r, c)-(r + 1, c + 1) gives up to two triangles, (a, d, b) and (b, d, e).
  auto for_each_triangle = [&](auto&& emit) {
    for (int r = 0; r + 1 < mesh.rows; ++r) {
      for (int c = 0; c < mesh.columns; ++c) {
        const std::int32_t a = at(r, c), b = at(r, c + 1), d = at(r + 1, c), e = at(r + 1, c + 1);
        if (a >= 0 && b >= 0 && d >= 0) emit(a, d, b);
        if (b >= 0 && d >= 0 && e >= 0) emit(b, d, e);
      }
    }
  };
  std::size_t faces = 0;
  for_each_triangle([&](std::int32_t, std::int32_t, std::int32_t) { ++faces; });

  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return tl::unexpected(IoError{file, 0, std::nullopt, "ply.mesh", "cannot open for writing"});
  const bool binary = encoding == PlyEncoding::Binary;
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment pipescan wall mesh\n"
      << "element vertex " << vertices << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      << "element face " << faces << "\nproperty list uchar int vertex_indices\nend_header\n";
  static_assert(std::endian::native == std::endian::little, "the binary PLY is written as little-endian");
  auto put = [&](const auto& value) { out.write(reinterpret_cast<const char*>(&value), sizeof value); };
  constexpr std::uint8_t kOpaque = 255, kTriangle = 3;
  for (std::size_t k = 0; k < n; ++k) {
    if (index[k] < 0) continue;
    const auto& v = mesh.vertices_m[k];
    const auto& rgb = mesh.colours[k];
    if (binary) {
      for (const float x : v) put(x);
      for (const std::uint8_t x : rgb) put(x);
      put(kOpaque);
    } else {
      out << v[0] << ' ' << v[1] << ' ' << v[2] << ' ' << int{rgb[0]} << ' ' << int{rgb[1]} << ' ' << int{rgb[2]}
          << ' ' << int{kOpaque} << '\n';
    }
  }
  for_each_triangle([&](std::int32_t a, std::int32_t b, std::int32_t c) {
    if (binary) {
      put(kTriangle);
      put(a);
      put(b);
      put(c);
    } else {
      out << int{kTriangle} << ' ' << a << ' ' << b << ' ' << c << '\n';
    }
  });
  out.flush();
  if (!out) return tl::unexpected(IoError{file, 0, std::nullopt, "ply.mesh", "write failed (disk full?)"});
  return {};
}

}  // namespace pipescan::io
