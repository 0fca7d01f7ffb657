#include "render/airway.hpp"

#include <Eigen/Geometry>
#include <iterator>

namespace fayin::render {
namespace {

struct AirwayPoint {
  float x_mm, z_mm;
  bool with_jaw;
};

// Measured against the default head's rest pose: the lips' sections (upper x 2.4–12, z −1.6–10.6; lower x 1–11,
// z −13.6 to −2.4), the hard palate's oral surface at the midline (JD3's, mesh/default_head.cpp: z 8 at x = −7.5,
// 15 at −13, 24 at −26.5, 20.5 at −47; 11 mm thick behind the incisors, 4 mm under the vault), the velum hanging from x = −47 to its tip at
// (−65.5, −8.5), the tongue's rest outline (x −58 to −8, z −32 to +2), the jaw's symphysis (x −12 to 1, z −39 to −9). A point inside a part
// is covered by its cap.
constexpr AirwayPoint kAirway[] = {
    // Between the lips (the lip gap) and inside the upper lip, the upper vestibule in front of the incisor.
    {8.0f, -1.2f, false},
    {6.0f, 6.0f, false},
    {1.5f, 12.5f, false},
    // The oral roof, 1.3 mm inside the hard palate, to its back end.
    {-7.5f, 9.3f, false},
    {-9.0f, 10.8f, false},
    {-13.0f, 16.3f, false},
    {-19.5f, 23.3f, false},
    {-26.5f, 25.3f, false},
    {-36.5f, 23.6f, false},
    {-45.5f, 22.2f, false},
    // Around the palate's back end (where the velum hangs) to the nasal floor, 1.3 mm inside it, forward.
    {-45.5f, 23.6f, false},
    {-36.5f, 25.0f, false},
    {-26.5f, 26.7f, false},
    {-19.5f, 24.7f, false},
    {-13.0f, 19.7f, false},
    {-7.5f, 17.7f, false},
    // The nasal floor ahead of the palate, above the incisors' roots, and the nasal cavity inside the nose.
    {-2.0f, 19.0f, false},
    {6.0f, 21.0f, false},
    {12.0f, 27.0f, false},
    {8.0f, 33.0f, false},
    // Its roof and the nasopharynx.
    {-10.0f, 39.0f, false},
    {-30.0f, 39.0f, false},
    {-50.0f, 35.0f, false},
    {-62.0f, 28.0f, false},
    // The posterior pharyngeal wall down to the glottis' level (the head has no larynx).
    {-70.0f, 17.0f, false},
    {-74.0f, 0.0f, false},
    {-77.0f, -20.0f, false},
    {-79.0f, -40.0f, false},
    {-70.0f, -45.0f, false},
    {-60.0f, -42.0f, false},
    // The front of the laryngopharynx, below the tongue root, then into it.
    {-57.0f, -33.0f, false},
    {-53.0f, -26.0f, false},
    {-48.0f, -16.0f, false},
    // The floor, inside the tongue, then with the jaw: behind the lower incisors, inside the jaw's symphysis and
    // the lower lip, back to the lip gap.
    {-35.0f, -17.0f, false},
    {-22.0f, -14.0f, false},
    {-15.0f, -12.0f, true},
    {-10.0f, -12.5f, true},
    {0.5f, -12.0f, true},
    {5.0f, -8.0f, true},
    {8.0f, -2.8f, true},
};

}  // namespace

std::vector<Eigen::Vector2f> airway_outline_mm(double jaw_angle_rad, const Eigen::Vector3d& hinge_mm, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(jaw_angle_rad, axis.normalized()).toRotationMatrix();
  std::vector<Eigen::Vector2f> out;
  out.reserve(std::size(kAirway));
  for (const AirwayPoint& p : kAirway) {
    Eigen::Vector3d q(p.x_mm, 0.0, p.z_mm);
    if (p.with_jaw) q = rotation * (q - hinge_mm) + hinge_mm;
    out.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.z()));
  }
  return out;
}

}  // namespace fayin::render
