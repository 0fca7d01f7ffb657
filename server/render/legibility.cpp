#include "render/legibility.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "deform/palate_contact.hpp"
#include "render/camera.hpp"
#include "render/posed_head.hpp"
#include "stream/clip.hpp"
#include "stream/head_model.hpp"
#include "synth/sensors.hpp"

namespace fayin::render {
namespace {

// The mouth region in the head frame (mm): lips to pharynx, nasal floor to below the tongue, seen from the
// side at the midline; from the front, the lips and chin.
struct Region {
  Eigen::Vector3f lo, hi;
};
Region mouth_region(View view) {
  if (view == View::front) return {{12.0f, -35.0f, -30.0f}, {12.0f, 35.0f, 15.0f}};
  return {{-70.0f, 0.0f, -35.0f}, {15.0f, 0.0f, 30.0f}};
}

struct PixelBox {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};
PixelBox region_box(View view, int width, int height) {
  const Region r = mouth_region(view);
  float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f p((i & 1) ? r.hi.x() : r.lo.x(), (i & 2) ? r.hi.y() : r.lo.y(), (i & 4) ? r.hi.z() : r.lo.z());
    const Eigen::Vector2f q = project(camera_of(view), width, height, p);
    x0 = std::min(x0, q.x());
    y0 = std::min(y0, q.y());
    x1 = std::max(x1, q.x());
    y1 = std::max(y1, q.y());
  }
  auto clamp = [](float v, int hi) { return std::clamp(static_cast<int>(std::lround(v)), 0, hi); };
  return {clamp(x0, width), clamp(y0, height), clamp(x1, width), clamp(y1, height)};
}

// The articulator points of one frame: each landmark's vertex, the tongue tip's replaced by the apex, and the
// velum's lowest vertex at rest (the uvula's tip), which no sensor carries but which tells a nasal from an oral
// consonant at the same place (n / l: pair mode draws it then, web/js/articulator.js).
struct Articulator {
  std::string name;
  Eigen::Vector3f position_mm;
};

std::string sensor_name(synth::Sensor sensor) {
  std::string name(synth::articulatory_sensors()[static_cast<std::size_t>(sensor)].role);
  std::replace(name.begin(), name.end(), '_', ' ');
  return sensor == synth::Sensor::tongue_tip ? name + " (apex)" : name;
}

std::expected<std::vector<Articulator>, std::string> articulators_at(const stream::Clip& clip, double t_s) {
  auto frame = decode_frame(clip, frame_at(clip, t_s));
  if (!frame) return std::unexpected(frame.error());
  const mesh::Head& head = clip.head->head;
  const std::vector<PosedPart> posed = pose_head(*clip.head, *frame);
  auto part_index = [&](mesh::Part part) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < head.parts.size(); ++i)
      if (head.parts[i].part == part) return i;
    return std::nullopt;
  };
  auto vertex = [&](std::size_t part, Eigen::Index v) {
    const float* p = posed[part].positions_mm.data() + 3 * v;
    return Eigen::Vector3f(p[0], p[1], p[2]);
  };
  std::vector<Articulator> out;
  for (const mesh::Landmark& l : head.landmarks) {
    const std::optional<std::size_t> part = part_index(l.part);
    if (!part) continue;
    Eigen::Index v = l.vertex;
    if (l.sensor == synth::Sensor::tongue_tip) head.parts[*part].vertices_mm.col(0).maxCoeff(&v);  // the apex
    out.push_back({sensor_name(l.sensor), vertex(*part, v)});
  }
  if (const std::optional<std::size_t> velum = part_index(mesh::Part::velum)) {
    Eigen::Index v = 0;
    head.parts[*velum].vertices_mm.col(2).minCoeff(&v);
    out.push_back({"velum (uvula)", vertex(*velum, v)});
  }
  return out;
}

double changed_share(const Image& a, const Image& b, const PixelBox& box, int& pixels) {
  int changed = 0;
  pixels = 0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) {
      ++pixels;
      const std::size_t o = a.offset(x, y);
      for (int c = 0; c < 3; ++c)
        if (std::abs(int{a.rgba[o + c]} - int{b.rgba[o + c]}) > kPixelTolerance) {
          ++changed;
          break;
        }
    }
  return pixels > 0 ? static_cast<double>(changed) / pixels : 0.0;
}

}  // namespace

const std::vector<TextPair>& legibility_pairs() {
  static const std::vector<TextPair> pairs = {
      {"u", "ü"},    {"a", "o"},    {"e", "i"},    {"gē", "dē"},  {"lē", "nē"}, {"xī", "qī"},
      {"rī", "chī"}, {"zī", "zhī"}, {"cī", "chī"}, {"sī", "shī"}, {"nǐ", "lǐ"}, {"rī", "lī"},
  };
  return pairs;
}

std::expected<PairLegibility, std::string> measure_legibility(Renderer& renderer, const stream::Clip& a, const stream::Clip& b) {
  PairLegibility out;
  out.a = a.text;
  out.b = b.text;
  const auto& pa = a.timeline.phonemes;
  const auto& pb = b.timeline.phonemes;
  std::size_t i = 0;
  while (i < pa.size() && i < pb.size() && pa[i].phoneme == pb[i].phoneme) ++i;
  if (i >= pa.size() || i >= pb.size()) return std::unexpected(fmt::format("{} / {}: the texts' phonemes do not differ", a.text, b.text));
  out.phoneme_a = pa[i].phoneme;
  out.phoneme_b = pb[i].phoneme;
  out.key_a_s = pa[i].key_s;
  out.key_b_s = pb[i].key_s;

  auto at_a = articulators_at(a, out.key_a_s);
  if (!at_a) return std::unexpected(a.text + ": " + at_a.error());
  auto at_b = articulators_at(b, out.key_b_s);
  if (!at_b) return std::unexpected(b.text + ": " + at_b.error());
  std::size_t best = 0;
  for (std::size_t k = 0; k < at_a->size() && k < at_b->size(); ++k) {
    const double d = ((*at_a)[k].position_mm - (*at_b)[k].position_mm).norm();
    if (d > out.articulator_mm) {
      out.articulator_mm = d;
      best = k;
    }
  }
  if (at_a->empty() || at_b->empty()) return std::unexpected(a.text + ": the head has no landmarks");
  out.articulator = (*at_a)[best].name;
  const Camera mid = camera_of(View::mid);
  for (std::size_t k = 0; k < at_a->size() && k < at_b->size(); ++k)
    if ((*at_a)[k].name == sensor_name(synth::Sensor::tongue_tip)) {
      out.apex_mm = ((*at_a)[k].position_mm - (*at_b)[k].position_mm).norm();
      out.apex_px_mid = (project(mid, kLegibilityWidth, kLegibilityHeight, (*at_a)[k].position_mm) -
                         project(mid, kLegibilityWidth, kLegibilityHeight, (*at_b)[k].position_mm))
                            .norm();
    }

  for (std::size_t v = 0; v < kLegibilityViews.size(); ++v) {
    const View view = kLegibilityViews[v];
    const Camera camera = camera_of(view);
    out.views[v].articulator_px = (project(camera, kLegibilityWidth, kLegibilityHeight, (*at_a)[best].position_mm) -
                                   project(camera, kLegibilityWidth, kLegibilityHeight, (*at_b)[best].position_mm))
                                      .norm();
    auto image_a = renderer.render_frame(a, out.key_a_s, view, kLegibilityWidth, kLegibilityHeight);
    if (!image_a) return std::unexpected(a.text + ": " + image_a.error().message);
    auto image_b = renderer.render_frame(b, out.key_b_s, view, kLegibilityWidth, kLegibilityHeight);
    if (!image_b) return std::unexpected(b.text + ": " + image_b.error().message);
    out.views[v].changed_share =
        changed_share(*image_a, *image_b, region_box(view, kLegibilityWidth, kLegibilityHeight), out.views[v].region_pixels);
  }

  auto contacts = [](const stream::Clip& c, double t) {
    const std::size_t f = frame_at(c, t);
    return f < c.palate_contacts.size() ? c.palate_contacts[f] : std::uint64_t{0};
  };
  out.contacts_a = contacts(a, out.key_a_s);
  out.contacts_b = contacts(b, out.key_b_s);
  out.contacts_differing = deform::contact_count(out.contacts_a ^ out.contacts_b);
  return out;
}

}  // namespace fayin::render
