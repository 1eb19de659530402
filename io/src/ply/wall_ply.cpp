#include "pipescan/io/ply/wall_ply.h"

#define PCL_NO_PRECOMPILE
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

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
                                                                                station)(float, deviation,
                                                                                         deviation))

namespace pipescan::io {

WallCloudWriter::WallCloudWriter(OutputFile out, std::size_t points, PlyEncoding encoding)
    : out_(std::move(out)), expected_(points), encoding_(encoding) {}

Result<WallCloudWriter> WallCloudWriter::open(const std::filesystem::path& file, std::size_t points,
                                              PlyEncoding encoding) {
  auto out = OutputFile::create(file);
  if (!out) return tl::unexpected(out.error());
  WallCloudWriter w(std::move(*out), points, encoding);
  std::ostream& o = w.out_.stream();
  // PCL's header for a cloud of this point type, less its obj_info lines (PCL-only metadata).
  o << "ply\nformat " << (encoding == PlyEncoding::Binary ? "binary_little_endian" : "ascii")
    << " 1.0\ncomment pipescan wall cloud\nelement vertex " << points << "\n";
  for (const char* name : {"x", "y", "z", "intensity", "range", "angle", "station", "deviation"})
    o << "property float " << name << "\n";
  o << "end_header\n";
  o.precision(9);  // float round trip in ASCII
  return w;
}

void WallCloudWriter::add(const WallPoint& p) {
  ++written_;
  const std::array<float, 8> v{p.x_m,     p.y_m,       p.z_m,       p.intensity,
                               p.range_m, p.angle_rad, p.station_m, p.deviation_m};
  if (encoding_ == PlyEncoding::Binary) {
    static_assert(std::endian::native == std::endian::little, "the binary PLY is written as little-endian");
    out_.stream().write(reinterpret_cast<const char*>(v.data()), sizeof v);
  } else {
    for (std::size_t k = 0; k < v.size(); ++k) out_.stream() << (k ? " " : "") << v[k];
    out_.stream() << '\n';
  }
}

Result<void> WallCloudWriter::finish() {
  if (written_ != expected_) {
    return tl::unexpected(file_error(
        out_.path(), "ply.cloud",
        std::to_string(written_) + " points written, the header says " + std::to_string(expected_)));
  }
  return out_.commit();
}

Result<void> write_wall_cloud(const std::filesystem::path& file, std::span<const WallPoint> points,
                              PlyEncoding encoding) {
  auto writer = WallCloudWriter::open(file, points.size(), encoding);
  if (!writer) return tl::unexpected(writer.error());
  for (const WallPoint& p : points) writer->add(p);
  return writer->finish();
}

Result<std::vector<WallPoint>> read_wall_cloud(const std::filesystem::path& file) {
  pcl::PointCloud<detail::PlyWallPoint> cloud;
  pcl::PLYReader reader;
  if (reader.read(file.string(), cloud) != 0) {
    return tl::unexpected(file_error(file, "ply", "PCL could not read the cloud"));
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
Result<void> write_wall_mesh(const std::filesystem::path& file, int rows, int columns, const WallMeshRow& row,
                             PlyEncoding encoding) {
  if (rows < 0 || columns < 0)
    return tl::unexpected(file_error(file, "ply.mesh", "rows and columns must be >= 0"));
  const auto cols = static_cast<std::size_t>(columns);
  std::vector<std::array<float, 3>> vertices(cols);
  std::vector<std::array<std::uint8_t, 3>> colours(cols);
  // Index of each vertex among those written (-1: no data) for the previous and the current row.
  std::vector<std::int32_t> above(cols, -1), here(cols, -1);
  std::int32_t next_index = 0;
  auto load = [&](int r) {
    row(r, vertices, colours);
    for (std::size_t c = 0; c < cols; ++c) {
      const auto& v = vertices[c];
      here[c] = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) ? next_index++ : -1;
    }
  };
  // Each grid cell (r, c)-(r + 1, c + 1) gives up to two triangles, (a, d, b) and (b, d, e).
  auto for_each_triangle = [&](auto&& emit) {
    next_index = 0;
    for (int r = 0; r < rows; ++r) {
      std::swap(above, here);
      load(r);
      if (r == 0) continue;
      for (std::size_t c = 0; c < cols; ++c) {
        const std::size_t c1 = (c + 1) % cols;
        const std::int32_t a = above[c], b = above[c1], d = here[c], e = here[c1];
        if (a >= 0 && b >= 0 && d >= 0) emit(a, d, b);
        if (b >= 0 && d >= 0 && e >= 0) emit(b, d, e);
      }
    }
    return next_index;
  };
  std::size_t faces = 0;
  const std::int32_t vertex_count =
      for_each_triangle([&](std::int32_t, std::int32_t, std::int32_t) { ++faces; });

  auto file_out = OutputFile::create(file);
  if (!file_out) return tl::unexpected(file_out.error());
  std::ostream& out = file_out->stream();
  const bool binary = encoding == PlyEncoding::Binary;
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment pipescan wall mesh\n"
      << "element vertex " << vertex_count << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      << "element face " << faces << "\nproperty list uchar int vertex_indices\nend_header\n";
  static_assert(std::endian::native == std::endian::little, "the binary PLY is written as little-endian");
  constexpr std::size_t kFlushBytes = 64 * 1024;
  // Binary values are gathered in a buffer written in 64 KiB blocks (a stream write per value cost
  // more than the rest of the mesh).
  std::vector<char> buffer;
  buffer.reserve(kFlushBytes + 64);
  auto put = [&](const auto& value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    buffer.insert(buffer.end(), bytes, bytes + sizeof value);
  };
  auto flush = [&] {
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    buffer.clear();
  };
  constexpr std::uint8_t kOpaque = 255, kTriangle = 3;
  next_index = 0;
  for (int r = 0; r < rows; ++r) {
    if (buffer.size() >= kFlushBytes) flush();
    load(r);
    for (std::size_t c = 0; c < cols; ++c) {
      if (here[c] < 0) continue;
      const auto& v = vertices[c];
      const auto& rgb = colours[c];
      if (binary) {
        for (const float x : v) put(x);
        for (const std::uint8_t x : rgb) put(x);
        put(kOpaque);
      } else {
        out << v[0] << ' ' << v[1] << ' ' << v[2] << ' ' << int{rgb[0]} << ' ' << int{rgb[1]} << ' '
            << int{rgb[2]} << ' ' << int{kOpaque} << '\n';
      }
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
    if (buffer.size() >= kFlushBytes) flush();
  });
  flush();
  return file_out->commit();
}

Result<void> write_wall_mesh(const std::filesystem::path& file, const WallMesh& mesh, PlyEncoding encoding) {
  const std::size_t n = static_cast<std::size_t>(mesh.rows) * static_cast<std::size_t>(mesh.columns);
  if (mesh.rows < 0 || mesh.columns < 0 || mesh.vertices_m.size() != n || mesh.colours.size() != n) {
    return tl::unexpected(file_error(file, "ply.mesh", "vertices and colours must be rows x columns"));
  }
  const auto cols = static_cast<std::size_t>(mesh.columns);
  return write_wall_mesh(
      file, mesh.rows, mesh.columns,
      [&](int r, std::span<std::array<float, 3>> v, std::span<std::array<std::uint8_t, 3>> c) {
        const std::size_t first = static_cast<std::size_t>(r) * cols;
        std::copy_n(mesh.vertices_m.begin() + static_cast<std::ptrdiff_t>(first), cols, v.begin());
        std::copy_n(mesh.colours.begin() + static_cast<std::ptrdiff_t>(first), cols, c.begin());
      },
      encoding);
}

}  // namespace pipescan::io
