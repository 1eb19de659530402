#include "pipescan/io/ply/wall_ply.h"

#include <gtest/gtest.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/ply_io.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace pipescan::io {
namespace {

std::string ply_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line)) {
    header += line + "\n";
    if (line == "end_header") break;
  }
  return header;
}

std::vector<WallPoint> ring(int n) {
  std::vector<WallPoint> points;
  for (int k = 0; k < n; ++k) {
    const float a = static_cast<float>(2 * std::numbers::pi * k / n);
    points.push_back({0.23f * std::sin(a), 0.01f * k, 0.23f * std::cos(a), 100.0f + k, 0.23f, a, 0.01f * k,
                      0.001f * (k % 5)});
  }
  return points;
}

TEST(WallPly, BinaryCloudReadsBackExactlyWithStandardPropertyNames) {
  const auto file = std::filesystem::temp_directory_path() / "pipescan_cloud_test.ply";
  const auto points = ring(40);
  ASSERT_TRUE(write_wall_cloud(file, points));
  const std::string header = ply_header(file);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos) << header;
  EXPECT_NE(header.find("element vertex 40"), std::string::npos) << header;
  for (const char* p : {"property float x", "property float y", "property float z",
                        "property float intensity", "property float range", "property float angle",
                        "property float station", "property float deviation"}) {
    EXPECT_NE(header.find(p), std::string::npos) << p << "\n" << header;
  }
  EXPECT_EQ(header.find("camera"), std::string::npos);
  auto back = read_wall_cloud(file);
  ASSERT_TRUE(back) << to_string(back.error());
  ASSERT_EQ(back->size(), 40u);
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ((*back)[k].x_m, points[k].x_m);
    EXPECT_EQ((*back)[k].z_m, points[k].z_m);
    EXPECT_EQ((*back)[k].intensity, points[k].intensity);
    EXPECT_EQ((*back)[k].station_m, points[k].station_m);
    EXPECT_EQ((*back)[k].deviation_m, points[k].deviation_m);
  }
}

TEST(WallPly, AsciiCloudOnRequest) {
  const auto file = std::filesystem::temp_directory_path() / "pipescan_cloud_ascii_test.ply";
  ASSERT_TRUE(write_wall_cloud(file, ring(8), PlyEncoding::Ascii));
  EXPECT_NE(ply_header(file).find("format ascii 1.0"), std::string::npos);
  auto back = read_wall_cloud(file);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), 8u);
  EXPECT_NEAR((*back)[3].x_m, ring(8)[3].x_m, 1e-6);
}

TEST(WallPly, StreamedCloudChecksThePointCountOfItsHeader) {
  const auto file = std::filesystem::temp_directory_path() / "pipescan_cloud_stream_test.ply";
  const auto points = ring(5);
  auto writer = WallCloudWriter::open(file, 6);
  ASSERT_TRUE(writer);
  for (const auto& p : points) writer->add(p);
  const auto short_by_one = writer->finish();
  ASSERT_FALSE(short_by_one);
  EXPECT_NE(short_by_one.error().what.find("5 points written, the header says 6"), std::string::npos);
  auto exact = WallCloudWriter::open(file, 5, PlyEncoding::Ascii);
  ASSERT_TRUE(exact);
  for (const auto& p : points) exact->add(p);
  ASSERT_TRUE(exact->finish());
  auto back = read_wall_cloud(file);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->size(), 5u);
  for (std::size_t k = 0; k < points.size(); ++k)
    EXPECT_EQ((*back)[k].x_m, points[k].x_m) << "ASCII keeps every float bit";
}

TEST(WallPly, MeshJoinsTheGridAroundThePipeAndSkipsMissingVertices) {
  WallMesh mesh;
  mesh.rows = 3;
  mesh.columns = 8;
  for (int r = 0; r < mesh.rows; ++r) {
    for (int c = 0; c < mesh.columns; ++c) {
      const float a = static_cast<float>(2 * std::numbers::pi * c / mesh.columns);
      mesh.vertices_m.push_back({0.23f * std::sin(a), 0.5f * r, 0.23f * std::cos(a)});
      mesh.colours.push_back({255, static_cast<std::uint8_t>(30 * c), 0});
    }
  }
  // One vertex without data: the 4 triangles touching it go, the rest stay.
  mesh.vertices_m[8 + 3] = {NAN, NAN, NAN};
  const auto file = std::filesystem::temp_directory_path() / "pipescan_mesh_test.ply";
  ASSERT_TRUE(write_wall_mesh(file, mesh));
  const std::string header = ply_header(file);
  EXPECT_NE(header.find("element vertex 23"), std::string::npos) << header;
  // 2 row gaps x 8 columns x 2 triangles = 32, less the 6 that use the missing vertex.
  EXPECT_NE(header.find("element face 26"), std::string::npos) << header;
  EXPECT_NE(header.find("property uchar red"), std::string::npos) << header;

  // Read back with PCL (the mesh is written by hand), both encodings: counts, a vertex's position and
  // colour fields, and the first triangle's indices (vertex 0, its row neighbour below, the next column).
  for (const PlyEncoding encoding : {PlyEncoding::Binary, PlyEncoding::Ascii}) {
    ASSERT_TRUE(write_wall_mesh(file, mesh, encoding));
    pcl::PolygonMesh back;
    ASSERT_EQ(pcl::io::loadPLYFile(file.string(), back), 0);
    EXPECT_EQ(back.cloud.width * back.cloud.height, 23u);
    ASSERT_EQ(back.polygons.size(), 26u);
    EXPECT_EQ(back.polygons[0].vertices, (std::vector<pcl::index_t>{0, 8, 1}));
    std::vector<std::string> fields;
    for (const auto& f : back.cloud.fields) fields.push_back(f.name);
    EXPECT_EQ(fields, (std::vector<std::string>{"x", "y", "z", "rgba"}));
    float y = 0.0f;
    std::memcpy(&y, &back.cloud.data[17 * back.cloud.point_step + back.cloud.fields[1].offset], sizeof y);
    EXPECT_FLOAT_EQ(y, 1.0f);  // vertex 17 = grid 18 (the missing one skipped): row 2, y = 0.5 * 2
  }

  mesh.colours.pop_back();
  EXPECT_FALSE(write_wall_mesh(file, mesh));
}

}  // namespace
}  // namespace pipescan::io
