#include <gtest/gtest.h>

#include <sstream>

#include "mesh/geometry.hpp"
#include "mesh/obj.hpp"

namespace fayin::mesh {
namespace {

// A unit cube: quads, v/vt/vn and v//vn corners, a negative index, two groups.
constexpr const char* kCube = R"(# cube
mtllib cube.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
vt 0 0
vn 0 0 -1
vn 0 0 1
g bottom
usemtl skin
s off
f 1/1/1 4/1/1 3/1/1 2/1/1
g rest
f 5//2 6//2 7//2 8//2
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 -1
)";

TEST(Obj, ParsesHandWrittenCube) {
  std::istringstream in(kCube);
  auto obj = read_obj(in, "cube.obj");
  ASSERT_TRUE(obj.has_value()) << obj.error().message;
  EXPECT_EQ(obj->positions.rows(), 8);
  EXPECT_EQ(obj->triangles.rows(), 12);  // 6 quads, fan-triangulated
  ASSERT_EQ(obj->groups.size(), 2u);
  EXPECT_EQ(obj->groups[0], "bottom");
  EXPECT_EQ(std::count(obj->triangle_group.begin(), obj->triangle_group.end(), 0), 2);
  EXPECT_EQ(obj->normals.rows(), 8);
  EXPECT_NEAR(obj->normals(0, 2), -1.0, 1e-12);
  // Outward winding: the cube's volume is +1.
  EXPECT_NEAR(signed_volume_mm3(obj->positions, obj->triangles), 1.0, 1e-12);
  EXPECT_EQ(boundary_edge_count(obj->triangles), 0);
  auto bottom = obj_part(*obj, Part::jaw, "bottom", "cube.obj");
  ASSERT_TRUE(bottom.has_value());
  EXPECT_EQ(bottom->vertices_mm.rows(), 4);
  EXPECT_EQ(bottom->triangles.rows(), 2);
  EXPECT_FALSE(obj_part(*obj, Part::jaw, "missing", "cube.obj").has_value());
}

struct Malformed {
  const char* text;
  const char* expected;  // a fragment of the error, which names file and line
};

class ObjRejects : public ::testing::TestWithParam<Malformed> {};

TEST_P(ObjRejects, MalformedLineNamingTheLine) {
  std::istringstream in(GetParam().text);
  auto obj = read_obj(in, "bad.obj");
  ASSERT_FALSE(obj.has_value());
  EXPECT_NE(obj.error().message.find(GetParam().expected), std::string::npos) << obj.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Obj, ObjRejects,
    ::testing::Values(Malformed{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj:4: face index 4 out of range (3 vertices)"},
                      Malformed{"v 0 0\n", "bad.obj:1: 'v' needs 3 coordinates"},
                      Malformed{"# c\nv 0 zero 0\n", "bad.obj:2: bad number 'zero'"},
                      Malformed{"v 0 0 0\nv 1 0 0\nf 1 2\n", "bad.obj:3: a face needs at least 3 corners"},
                      Malformed{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2 3\n", "bad.obj:4: normal index 1 out of range (0 normals)"},
                      Malformed{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "bad.obj:4: bad face corner '0'"},
                      Malformed{"\n\nbogus 1 2\n", "bad.obj:3: unknown statement 'bogus'"},
                      Malformed{"v 0 0 0\nv 1 nan 0\n", "bad.obj:2: non-finite coordinate"},
                      Malformed{"v inf 0 0\n", "bad.obj:1: non-finite coordinate"},
                      Malformed{"v 0 0 0\nvn 0 -inf 0\n", "bad.obj:2: non-finite coordinate"}));

TEST(Obj, RejectsAnOverlongLineWithoutHoldingIt) {
  // 1 MiB without a newline: refused at the 64 KiB limit, naming the line.
  std::istringstream in("v 0 0 0\nv " + std::string(std::size_t{1} << 20, '1'));
  auto obj = read_obj(in, "long.obj");
  ASSERT_FALSE(obj.has_value());
  EXPECT_NE(obj.error().message.find("long.obj:2: line longer than 65536 bytes"), std::string::npos) << obj.error().message;
}

TEST(Obj, ReadsTheLastLineWithoutANewline) {
  std::istringstream in("v 0 0 0\r\nv 1 0 0\nv 0 1 0\nf 1 2 3");
  auto obj = read_obj(in, "t.obj");
  ASSERT_TRUE(obj.has_value()) << obj.error().message;
  EXPECT_EQ(obj->positions.rows(), 3);
  EXPECT_EQ(obj->triangles.rows(), 1);
}

TEST(Obj, WriteThenReadKeepsTheMesh) {
  std::istringstream in(kCube);
  auto obj = read_obj(in, "cube.obj");
  ASSERT_TRUE(obj.has_value());
  auto part = obj_part(*obj, Part::jaw, "", "cube.obj");
  ASSERT_TRUE(part.has_value());
  std::ostringstream out;
  write_obj(out, *part);
  std::istringstream back(out.str());
  auto again = read_obj(back, "again.obj");
  ASSERT_TRUE(again.has_value()) << again.error().message;
  EXPECT_TRUE(again->positions.isApprox(part->vertices_mm, 1e-9));
  EXPECT_EQ(again->triangles, part->triangles);
}

}  // namespace
}  // namespace fayin::mesh
