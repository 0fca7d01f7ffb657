// Writes PNG views of the default head into a directory (for looking at it; not a test).
#include <iostream>

#include "mesh/default_head.hpp"
#include "mesh/render.hpp"
#include "store/default_speaker.hpp"

int main(int argc, char** argv) {
  using namespace fayin;
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  const auto speaker = store::default_speaker();
  if (!speaker) return 1;
  const mesh::Head head = mesh::default_head(speaker->rest_mm);
  std::cout << "vertices " << head.vertex_count() << '\n';
  for (const auto& p : head.parts)
    std::cout << mesh::part_infos()[static_cast<std::size_t>(p.part)].name << ' ' << p.vertices_mm.rows() << '\n';
  const Eigen::Vector3d c(-40, 0, 50);
  testing::write_png(testing::render(head, -Eigen::Vector3d::UnitX(), c, 0.5, 520, 560), dir / "front.png");
  testing::write_png(testing::render(head, Eigen::Vector3d::UnitY(), c, 0.5, 560, 560), dir / "side.png");
  testing::write_png(testing::render(head, Eigen::Vector3d(-1, 0.7, -0.3), c, 0.5, 560, 560), dir / "oblique.png");
  using P = mesh::Part;
  const std::vector<P> inner = {P::upper_lip, P::lower_lip, P::upper_teeth, P::lower_teeth, P::jaw, P::tongue, P::hard_palate, P::velum};
  const Eigen::Vector3d m(-30, 0, 0);
  testing::write_png(testing::render(head, Eigen::Vector3d::UnitY(), m, 0.2, 600, 450, inner), dir / "side_inner.png");
  testing::write_png(
      testing::render(head, -Eigen::Vector3d::UnitZ(), m, 0.2, 600, 600, {P::upper_teeth, P::lower_teeth, P::tongue, P::jaw, P::upper_lip}),
      dir / "top_inner.png");
  testing::write_png(testing::render(head, Eigen::Vector3d(-1, 0.8, -0.5), m, 0.2, 600, 500, inner), dir / "oblique_inner.png");
  testing::write_png(testing::render(head, Eigen::Vector3d::UnitZ(), m, 0.2, 600, 600, {P::upper_teeth, P::hard_palate, P::velum}),
                     dir / "palate_from_below.png");
  return 0;
}
