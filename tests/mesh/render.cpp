#include "mesh/render.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>

namespace fayin::testing {

std::array<std::uint8_t, 3> Image::at(int x, int y) const {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Image render(const mesh::Head& head, const Eigen::Vector3d& view_dir, const Eigen::Vector3d& centre, double mm_per_px, int w, int h,
             const std::vector<mesh::Part>& only) {
  const Eigen::Vector3d fwd = view_dir.normalized();
  // Looking along z (from above or below) anterior is up in the image.
  Eigen::Vector3d up = std::abs(fwd.z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  up = (up - up.dot(fwd) * fwd).normalized();
  const Eigen::Vector3d right = fwd.cross(up).normalized();
  const Eigen::Vector3d light = (-fwd + 0.5 * up + 0.3 * right).normalized();
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<double> depth(n, std::numeric_limits<double>::infinity()), face_depth(n, std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3d> colour(n, Eigen::Vector3d(0.12, 0.14, 0.18)), face_colour(n, Eigen::Vector3d::Zero());
  for (const mesh::PartMesh& m : head.parts) {
    if (!only.empty() && std::find(only.begin(), only.end(), m.part) == only.end()) continue;
    const auto& info = mesh::part_infos()[static_cast<std::size_t>(m.part)];
    const Eigen::Vector3d base(info.rgba[0], info.rgba[1], info.rgba[2]);
    const bool is_face = m.part == mesh::Part::face;
    std::vector<double>& zb = is_face ? face_depth : depth;
    std::vector<Eigen::Vector3d>& cb = is_face ? face_colour : colour;
    for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
      std::array<Eigen::Vector3d, 3> p, nn;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v = Eigen::Vector3d(m.vertices_mm.row(m.triangles(f, k))) - centre;
        p[static_cast<std::size_t>(k)] = Eigen::Vector3d(w / 2.0 + v.dot(right) / mm_per_px, h / 2.0 - v.dot(up) / mm_per_px, v.dot(fwd));
        nn[static_cast<std::size_t>(k)] = m.normals.row(m.triangles(f, k));
      }
      const double area = (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) - (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
      if (std::abs(area) < 1e-12) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
      const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
      const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          const double b0 = ((p[1].x() - px) * (p[2].y() - py) - (p[2].x() - px) * (p[1].y() - py)) / area;
          const double b1 = ((p[2].x() - px) * (p[0].y() - py) - (p[0].x() - px) * (p[2].y() - py)) / area;
          const double b2 = 1.0 - b0 - b1;
          if (b0 < 0 || b1 < 0 || b2 < 0) continue;
          const double z = b0 * p[0].z() + b1 * p[1].z() + b2 * p[2].z();
          const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
          if (z >= zb[i]) continue;
          zb[i] = z;
          const Eigen::Vector3d normal = (b0 * nn[0] + b1 * nn[1] + b2 * nn[2]).normalized();
          const double lambert = std::abs(normal.dot(light));  // two-sided: the inside of the mouth shows too
          cb[i] = base * (0.25 + 0.75 * lambert);
        }
    }
  }
  Image img{w, h, std::vector<std::uint8_t>(3 * n)};
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d c = colour[i];
    if (face_depth[i] < depth[i]) {
      const double a = mesh::part_infos()[0].rgba[3];
      c = (1.0 - a) * c + a * face_colour[i];
    }
    for (int k = 0; k < 3; ++k)
      img.rgb[3 * i + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::clamp(c[k] * 255.0, 0.0, 255.0));
  }
  return img;
}

namespace {

std::uint32_t crc32(const std::uint8_t* data, std::size_t len, std::uint32_t crc = 0xffffffffu) {
  for (std::size_t i = 0; i < len; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc;
}

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

void chunk(std::ofstream& f, const char* type, const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> buf;
  put32(buf, static_cast<std::uint32_t>(data.size()));
  buf.insert(buf.end(), type, type + 4);
  buf.insert(buf.end(), data.begin(), data.end());
  put32(buf, crc32(buf.data() + 4, buf.size() - 4) ^ 0xffffffffu);
  f.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
}

}  // namespace

void write_png(const Image& img, const std::filesystem::path& path) {
  std::vector<std::uint8_t> raw;
  for (int y = 0; y < img.height; ++y) {
    raw.push_back(0);
    const auto row = img.rgb.begin() + 3L * y * img.width;
    raw.insert(raw.end(), row, row + 3L * img.width);
  }
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (std::size_t off = 0; off < raw.size(); off += 65535) {
    const std::size_t len = std::min<std::size_t>(65535, raw.size() - off);
    z.push_back(off + len == raw.size() ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(len & 0xff));
    z.push_back(static_cast<std::uint8_t>(len >> 8));
    z.push_back(static_cast<std::uint8_t>(~len & 0xff));
    z.push_back(static_cast<std::uint8_t>((~len >> 8) & 0xff));
    z.insert(z.end(), raw.begin() + static_cast<long>(off), raw.begin() + static_cast<long>(off + len));
  }
  put32(z, (b << 16) | a);
  std::ofstream f(path, std::ios::binary);
  const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  f.write(reinterpret_cast<const char*>(sig), 8);
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(img.width));
  put32(ihdr, static_cast<std::uint32_t>(img.height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  chunk(f, "IHDR", ihdr);
  chunk(f, "IDAT", z);
  chunk(f, "IEND", {});
}

}  // namespace fayin::testing
