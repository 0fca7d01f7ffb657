#include "render/airway.hpp"

#include <Eigen/Geometry>
#include <array>

namespace fayin::render {
namespace {

struct AirwayPoint {
  float x_mm, z_mm;
  bool with_jaw;
};

// Measured against the default head's rest pose: the lips' sections (upper x 2.4–12, z −1.6–10.6; lower x 1–11,
// z −13.6 to −2.4), the hard palate's oral surface at the midline (z 10.5 at x = −7 to 19.5 at x = −30, 4 mm
// thick), the velum hanging from x = −47 to its tip at (−65.5, −8.5), the tongue's rest outline (x −58 to −10,
// z −32 to +2), the jaw's symphysis (x −12 to 1, z −39 to −9). A point inside a part is covered by its cap.
constexpr std::array<AirwayPoint, 39> kAirway = {{
    // Between the lips (the lip gap) and inside the upper lip, the upper vestibule in front of the incisor.
    {8.0f, -1.2f, false},
    {6.0f, 6.0f, false},
    {1.5f, 12.5f, false},
    // The oral roof, 1.5 mm inside the hard palate, to its back end.
    {-6.0f, 12.8f, false},
    {-12.0f, 15.5f, false},
    {-20.0f, 19.5f, false},
    {-30.0f, 21.0f, false},
    {-40.0f, 20.3f, false},
    {-45.5f, 19.6f, false},
    // Around the palate's back end (where the velum hangs) to the nasal floor, 2.5 mm inside it, forward.
    {-45.5f, 20.6f, false},
    {-40.0f, 21.3f, false},
    {-30.0f, 22.0f, false},
    {-20.0f, 20.5f, false},
    {-12.0f, 16.5f, false},
    {-6.0f, 13.8f, false},
    // The nasal floor ahead of the palate, above the incisors' roots, and the nasal cavity inside the nose.
    {-2.0f, 17.0f, false},
    {6.0f, 20.0f, false},
    {12.0f, 27.0f, false},
    {8.0f, 33.0f, false},
    // Its roof and the nasopharynx.
    {-10.0f, 36.0f, false},
    {-30.0f, 36.0f, false},
    {-50.0f, 33.0f, false},
    {-62.0f, 27.0f, false},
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
}};

}  // namespace

std::vector<Eigen::Vector2f> airway_outline_mm(double jaw_angle_rad, const Eigen::Vector3d& hinge_mm, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(jaw_angle_rad, axis.normalized()).toRotationMatrix();
  std::vector<Eigen::Vector2f> out;
  out.reserve(kAirway.size());
  for (const AirwayPoint& p : kAirway) {
    Eigen::Vector3d q(p.x_mm, 0.0, p.z_mm);
    if (p.with_jaw) q = rotation * (q - hinge_mm) + hinge_mm;
    out.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.z()));
  }
  return out;
}

}  // namespace fayin::render
