#include "mesh/obj.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <unordered_map>

#include "mesh/geometry.hpp"

namespace fayin::mesh {
namespace {

// A line longer than this is not a mesh line; refusing it bounds memory on hostile input.
constexpr std::size_t kMaxLineBytes = 1 << 16;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> fields(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t j = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > j) out.push_back(s.substr(j, i - j));
  }
  return out;
}

bool parse_double(std::string_view s, double& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

// One line (without its '\n') of at most max bytes, so that a hostile line is refused before it is held
// in memory; false at the end of the input. too_long is set when the line had more than max bytes.
bool read_line(std::istream& in, std::string& line, std::size_t max, bool& too_long) {
  line.clear();
  too_long = false;
  std::streambuf* sb = in.rdbuf();
  if (sb == nullptr) return false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    if (line.size() == max) {
      too_long = true;
      return true;
    }
    line.push_back(static_cast<char>(c));
  }
}

bool parse_int(std::string_view s, long& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

std::expected<ObjMesh, MeshError> read_obj(std::istream& in, std::string_view source) {
  std::vector<Eigen::Vector3d> v, vn;
  std::vector<std::array<int, 3>> tris, tri_normals;
  std::vector<int> tri_group;
  std::vector<std::string> groups;
  std::unordered_map<std::string, int> group_index;
  int current = -1;
  bool any_normal_ref = false;
  std::string line;
  long line_no = 0;
  auto fail = [&](const std::string& what) {
    return std::unexpected(MeshError{"mesh: " + std::string(source) + ":" + std::to_string(line_no) + ": " + what});
  };
  bool too_long = false;
  while (read_line(in, line, kMaxLineBytes, too_long)) {
    ++line_no;
    if (too_long) return fail("line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    const std::string_view s = trim(line);
    if (s.empty() || s.front() == '#') continue;
    const std::vector<std::string_view> f = fields(s);
    const std::string_view key = f.front();
    if (key == "v" || key == "vn") {
      if (f.size() < 4) return fail("'" + std::string(key) + "' needs 3 coordinates");
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(f[static_cast<std::size_t>(k) + 1], p[k]))
          return fail("bad number '" + std::string(f[static_cast<std::size_t>(k) + 1]) + "'");
      // from_chars accepts "nan" and "inf", which no coordinate or normal may be.
      if (!p.allFinite()) return fail("non-finite coordinate in '" + std::string(s) + "'");
      (key == "v" ? v : vn).push_back(p);
    } else if (key == "f") {
      if (f.size() < 4) return fail("a face needs at least 3 corners");
      std::vector<int> pi, ni;
      for (std::size_t c = 1; c < f.size(); ++c) {
        const std::string_view corner = f[c];
        const std::size_t s1 = corner.find('/');
        long idx = 0;
        if (!parse_int(corner.substr(0, s1), idx) || idx == 0) return fail("bad face corner '" + std::string(corner) + "'");
        const long n_v = static_cast<long>(v.size());
        const long resolved = idx > 0 ? idx - 1 : n_v + idx;
        if (resolved < 0 || resolved >= n_v)
          return fail("face index " + std::to_string(idx) + " out of range (" + std::to_string(n_v) + " vertices)");
        pi.push_back(static_cast<int>(resolved));
        int normal = -1;
        if (s1 != std::string_view::npos) {
          const std::size_t s2 = corner.find('/', s1 + 1);
          if (s2 != std::string_view::npos && s2 + 1 < corner.size()) {
            long n = 0;
            if (!parse_int(corner.substr(s2 + 1), n) || n == 0) return fail("bad normal index in '" + std::string(corner) + "'");
            const long n_n = static_cast<long>(vn.size());
            const long rn = n > 0 ? n - 1 : n_n + n;
            if (rn < 0 || rn >= n_n)
              return fail("normal index " + std::to_string(n) + " out of range (" + std::to_string(n_n) + " normals)");
            normal = static_cast<int>(rn);
            any_normal_ref = true;
          }
        }
        ni.push_back(normal);
      }
      if (current < 0) {
        current = static_cast<int>(groups.size());
        groups.emplace_back();
        group_index.emplace("", current);
      }
      for (std::size_t k = 1; k + 1 < pi.size(); ++k) {  // fan
        tris.push_back({pi[0], pi[k], pi[k + 1]});
        tri_normals.push_back({ni[0], ni[k], ni[k + 1]});
        tri_group.push_back(current);
      }
    } else if (key == "g" || key == "o") {
      const std::string name = f.size() > 1 ? std::string(f[1]) : std::string();
      const auto [it, inserted] = group_index.emplace(name, static_cast<int>(groups.size()));
      if (inserted) groups.push_back(name);
      current = it->second;
    } else if (key == "vt" || key == "s" || key == "usemtl" || key == "mtllib" || key == "l" || key == "vp") {
      continue;
    } else {
      return fail("unknown statement '" + std::string(key) + "'");
    }
  }
  if (in.bad()) return std::unexpected(MeshError{"mesh: " + std::string(source) + ": read failed"});
  ObjMesh out;
  out.positions.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) out.positions.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  out.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int k = 0; k < 3; ++k) out.triangles(static_cast<Eigen::Index>(i), k) = tris[i][static_cast<std::size_t>(k)];
  if (any_normal_ref) {
    out.normals = Vertices::Zero(out.positions.rows(), 3);
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const int n = tri_normals[i][static_cast<std::size_t>(k)];
        if (n >= 0) out.normals.row(tris[i][static_cast<std::size_t>(k)]) += vn[static_cast<std::size_t>(n)].transpose();
      }
    for (Eigen::Index i = 0; i < out.normals.rows(); ++i) {
      const double len = out.normals.row(i).norm();
      if (len > 0) out.normals.row(i) /= len;
    }
  }
  out.triangle_group = std::move(tri_group);
  out.groups = std::move(groups);
  return out;
}

std::expected<ObjMesh, MeshError> read_obj_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::unexpected(MeshError{"mesh: " + path.string() + ": cannot open"});
  return read_obj(f, path.string());
}

std::expected<PartMesh, MeshError> obj_part(const ObjMesh& obj, Part part, std::string_view group, std::string_view source) {
  int gi = -1;
  if (!group.empty()) {
    for (std::size_t i = 0; i < obj.groups.size(); ++i)
      if (obj.groups[i] == group) gi = static_cast<int>(i);
    if (gi < 0) return std::unexpected(MeshError{"mesh: " + std::string(source) + ": no group '" + std::string(group) + "'"});
  }
  // A whole file keeps the file's vertex numbering (manifests refer to it); a group is renumbered.
  std::vector<int> remap(static_cast<std::size_t>(obj.positions.rows()), -1);
  std::vector<int> used;
  if (group.empty())
    for (int i = 0; i < static_cast<int>(obj.positions.rows()); ++i) {
      remap[static_cast<std::size_t>(i)] = i;
      used.push_back(i);
    }
  std::vector<std::array<int, 3>> tris;
  for (Eigen::Index f = 0; f < obj.triangles.rows(); ++f) {
    if (gi >= 0 && obj.triangle_group[static_cast<std::size_t>(f)] != gi) continue;
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      int& r = remap[static_cast<std::size_t>(obj.triangles(f, k))];
      if (r < 0) {
        r = static_cast<int>(used.size());
        used.push_back(obj.triangles(f, k));
      }
      t[static_cast<std::size_t>(k)] = r;
    }
    tris.push_back(t);
  }
  if (tris.empty())
    return std::unexpected(
        MeshError{"mesh: " + std::string(source) + ": no faces" + (group.empty() ? "" : " in group '" + std::string(group) + "'")});
  PartMesh m;
  m.part = part;
  m.vertices_mm.resize(static_cast<Eigen::Index>(used.size()), 3);
  for (std::size_t i = 0; i < used.size(); ++i) m.vertices_mm.row(static_cast<Eigen::Index>(i)) = obj.positions.row(used[i]);
  m.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int k = 0; k < 3; ++k) m.triangles(static_cast<Eigen::Index>(i), k) = tris[i][static_cast<std::size_t>(k)];
  update_normals(m);
  if (obj.normals.rows() == obj.positions.rows())
    for (std::size_t i = 0; i < used.size(); ++i)
      if (obj.normals.row(used[i]).squaredNorm() > 0.5) m.normals.row(static_cast<Eigen::Index>(i)) = obj.normals.row(used[i]);
  return m;
}

void write_obj(std::ostream& out, const PartMesh& m) {
  for (Eigen::Index i = 0; i < m.vertices_mm.rows(); ++i)
    out << "v " << m.vertices_mm(i, 0) << ' ' << m.vertices_mm(i, 1) << ' ' << m.vertices_mm(i, 2) << '\n';
  for (Eigen::Index i = 0; i < m.normals.rows(); ++i)
    out << "vn " << m.normals(i, 0) << ' ' << m.normals(i, 1) << ' ' << m.normals(i, 2) << '\n';
  const bool with_normals = m.normals.rows() == m.vertices_mm.rows();
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    out << 'f';
    for (int k = 0; k < 3; ++k) {
      const int i = m.triangles(f, k) + 1;
      out << ' ' << i;
      if (with_normals) out << "//" << i;
    }
    out << '\n';
  }
}

}  // namespace fayin::mesh
