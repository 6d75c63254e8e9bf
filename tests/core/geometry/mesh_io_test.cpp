#include "blendmetric/geometry/mesh_io.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <thread>

#include "blendmetric/io/input_error.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_obj(text, "m.obj");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshIo, ReadsTrianglesQuadsAndNgonsKeepingPolygons) {
  const std::string obj =
      "# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0.5 0\nvt 0 0\nvn 0 0 1\n"
      "g part\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf 2//1 5//1 3//1\nf -5 -4 -3\n";
  const Mesh m = parse_obj(obj, "m.obj");
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(m.num_polygons(), 3);
  EXPECT_EQ(m.num_triangles(), 2 + 1 + 1);  // quad fans into two
  EXPECT_EQ(m.polygon_offsets, (std::vector<int>{0, 4, 7, 10}));
  EXPECT_EQ(m.triangles.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(m.triangles.row(3), Eigen::RowVector3i(0, 1, 2));  // relative indices
  EXPECT_DOUBLE_EQ(m.vertices(4, 1), 0.5);
}

TEST(MeshIo, MalformedInputNamesFileAndLine) {
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 x\n"), "m.obj:2: bad vertex coordinate 'x'");
  EXPECT_EQ(error_of("v 0 0\n"), "m.obj:1: vertex needs 3 coordinates");
  EXPECT_EQ(error_of("v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
            "m.obj:1: non-finite vertex coordinate");
  EXPECT_EQ(error_of("v 0 0 inf\n"), "m.obj:1: non-finite vertex coordinate");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
            "m.obj:4: face index 4 out of range (3 vertices)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"),
            "m.obj:4: face needs at least 3 vertices");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 two 3\n"), "m.obj:4: bad face index 'two'");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "m.obj:4: bad face index '0'");
  EXPECT_EQ(error_of("v 0 0 0\nf -2 -1 -3\n"), "m.obj:2: relative face index out of range");
  EXPECT_EQ(error_of(""), "m.obj: mesh has no vertices");
  EXPECT_EQ(error_of("v 0 0 0\n"), "m.obj: mesh has no faces");
}

TEST(MeshIo, WriteReadRoundTripIsExactToNineDigits) {
  testing::TempDir dir;
  const Mesh m = parse_obj("v 0.123456789 1 2\nv 3 4 5\nv 6 7 8.5\nv 1 1 1\nf 1 2 3 4\n", "in.obj");
  write_obj(dir / "out.obj", m);
  const Mesh r = read_mesh(dir / "out.obj");
  EXPECT_EQ(r.polygon_indices, m.polygon_indices);
  EXPECT_NEAR((r.vertices - m.vertices).cwiseAbs().maxCoeff(), 0.0, 1e-9);
  // Atomic write leaves no temporary files beside the output.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

// `--reference <(blendmetric blend ...)` hands the reader a pipe: no extension, no size.
TEST(MeshIo, APipeIsReadAsObjText) {
  testing::TempDir dir;
  const std::filesystem::path fifo = dir / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream out(fifo);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0.5 0.5 2\nf 1 2 3\nf 1 2 4\n";
  });
  // The writer is joined whatever the reader does (a thread destroyed unjoined would
  // terminate the test binary); a reader that failed before opening the pipe is
  // replaced by one that lets the writer finish.
  Mesh m;
  std::string error;
  try {
    m = read_mesh(fifo);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const int unblock = error.empty() ? -1 : ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  writer.join();
  if (unblock >= 0) ::close(unblock);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_polygons(), 2);
  EXPECT_DOUBLE_EQ(m.vertices(3, 2), 2.0);
}

TEST(MeshIo, MissingFileIsAnInputError) {
  EXPECT_THROW(read_mesh("/nonexistent/face.obj"), InputError);
  EXPECT_THROW(read_mesh("/nonexistent/face.ply"), InputError);
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

TEST(MeshIo, MaterialGroupsAreReadPerPolygonAndTriangleAndWrittenBack) {
  const Mesh m = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nusemtl eye\nf 1 2 3 4\nusemtl skin\nf 1 3 "
      "4\nusemtl eye\nf 2 3 4\n",
      "m.obj");
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[0].name, "eye");
  EXPECT_EQ(m.polygon_material, (std::vector<int>{-1, 0, 1, 0}));
  EXPECT_EQ(m.triangle_material, (std::vector<int>{-1, 0, 0, 1, 0}));  // the quad is two triangles
  testing::TempDir dir;
  write_obj(dir / "m.obj", m);
  const Mesh back = read_mesh(dir / "m.obj");
  EXPECT_EQ(back.polygon_material, m.polygon_material);
  EXPECT_EQ(back.materials[1].name, "skin");
}

TEST(MeshIo, MaterialColoursComeFromTheMtlBesideTheObjOnly) {
  testing::TempDir dir;
  testing::write_text(dir / "m.mtl",
                      "newmtl eye\nKd 0.9 0.8 2.0\nd 0.25\nnewmtl skin\nKd x y z\nTr 0.1\n");
  testing::write_text(
      dir / "m.obj",
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl eye\nf 1 2 3\nusemtl skin\nf 1 3 2\n");
  const Mesh m = read_mesh(dir / "m.obj");
  ASSERT_TRUE(m.materials[0].color);
  EXPECT_EQ(*m.materials[0].color, (std::array<double, 3>{0.9, 0.8, 1.0}));  // clamped
  EXPECT_EQ(m.materials[0].opacity, 0.25);
  EXPECT_FALSE(m.materials[1].color);  // malformed Kd skipped
  EXPECT_DOUBLE_EQ(m.materials[1].opacity, 0.9);
  // A library outside the OBJ's folder is not read.
  std::filesystem::create_directories(dir / "sub");
  testing::write_text(dir / "sub" / "m.obj",
                      "mtllib ../m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl eye\nf 1 2 3\n");
  EXPECT_FALSE(read_mesh(dir / "sub" / "m.obj").materials[0].color);
}

}  // namespace
}  // namespace blendmetric
