#include "pipescan/io/ply/wall_ply.h"

#define PCL_NO_PRECOMPILE
#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <cmath>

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
struct EIGEN_ALIGN16 PlyMeshVertex {
  PCL_ADD_POINT4D;
  PCL_ADD_RGB;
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
POINT_CLOUD_REGISTER_POINT_STRUCT(pipescan::io::detail::PlyMeshVertex,
                                  (float, x, x)(float, y, y)(float, z, z)(std::uint32_t, rgba, rgba))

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

Result<void> write_wall_mesh(const std::filesystem::path& file, const WallMesh& mesh, PlyEncoding encoding) {
  const std::size_t n = static_cast<std::size_t>(mesh.rows) * static_cast<std::size_t>(mesh.columns);
  if (mesh.rows < 0 || mesh.columns < 0 || mesh.vertices_m.size() != n || mesh.colours.size() != n) {
    return tl::unexpected(IoError{file, 0, std::nullopt, "ply.mesh", "vertices and colours must be rows x columns"});
  }
  // Only vertices with data are written; triangles are re-indexed onto them.
  pcl::PointCloud<detail::PlyMeshVertex> cloud;
  std::vector<int> index(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& v = mesh.vertices_m[k];
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
    detail::PlyMeshVertex q;
    q.x = v[0];
    q.y = v[1];
    q.z = v[2];
    q.r = mesh.colours[k][0];
    q.g = mesh.colours[k][1];
    q.b = mesh.colours[k][2];
    q.a = 255;
    index[k] = static_cast<int>(cloud.size());
    cloud.push_back(q);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  pcl::PolygonMesh polygons;
  pcl::toPCLPointCloud2(cloud, polygons.cloud);
  auto at = [&](int r, int c) { return index[static_cast<std::size_t>(r) * mesh.columns + (c % mesh.columns)]; };
  for (int r = 0; r + 1 < mesh.rows; ++r) {
    for (int c = 0; c < mesh.columns; ++c) {
      const int a = at(r, c), b = at(r, c + 1), d = at(r + 1, c), e = at(r + 1, c + 1);
      if (a >= 0 && b >= 0 && d >= 0) {
        pcl::Vertices t;
        t.vertices = {a, d, b};
        polygons.polygons.push_back(t);
      }
      if (b >= 0 && d >= 0 && e >= 0) {
        pcl::Vertices t;
        t.vertices = {b, d, e};
        polygons.polygons.push_back(t);
      }
    }
  }
  const int rc = encoding == PlyEncoding::Binary ? pcl::io::savePLYFileBinary(file.string(), polygons)
                                                 : pcl::io::savePLYFile(file.string(), polygons);
  if (rc != 0) return tl::unexpected(IoError{file, 0, std::nullopt, "ply.mesh", "PCL could not write the mesh"});
  return {};
}

}  // namespace pipescan::io
