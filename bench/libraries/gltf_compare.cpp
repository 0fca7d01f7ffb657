// Today's .glb reader/writer (fayin::mesh, server/mesh/gltf.cpp) against the same on Debian's tinygltf 2.7 (tg_glb.cpp).
//   gltf_compare time [REPS]          load and write time of the default head's .glb, both ways, median of REPS
//   gltf_compare strict [FILE...]     every bad-input case of tests/mesh/gltf_test.cpp, some more, and FILEs,
//                                     each read by both in its own child process (a crash is a result)
// Built by hand against fayin's static libraries and -ltinygltf (docs/libraries.md); not part of the CMake build.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include "mesh/default_head.hpp"
#include "mesh/gltf.hpp"
#include "store/default_speaker.hpp"
#include "tg_glb.hpp"

namespace {

using fayin::mesh::Head;

const Head& head() {
  static const Head h = fayin::mesh::default_head(fayin::store::default_speaker().value().rest_mm);
  return h;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename F>
std::vector<double> times_ms(int reps, F&& f) {
  std::vector<double> out;
  f();  // warm-up
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    out.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return out;
}

void row(const char* what, const std::vector<double>& t) {
  std::printf("  %-34s median %7.2f ms  min %7.2f ms  (%zu runs)\n", what, median(t), *std::min_element(t.begin(), t.end()), t.size());
}

bool same_head(const Head& a, const Head& b) {
  if (a.parts.size() != b.parts.size() || a.landmarks.size() != b.landmarks.size() || a.name != b.name) return false;
  for (std::size_t i = 0; i < a.parts.size(); ++i)
    if (a.parts[i].part != b.parts[i].part || a.parts[i].triangles != b.parts[i].triangles ||
        a.parts[i].vertices_mm != b.parts[i].vertices_mm || a.parts[i].normals != b.parts[i].normals)
      return false;
  for (std::size_t i = 0; i < a.landmarks.size(); ++i)
    if (a.landmarks[i].vertex != b.landmarks[i].vertex || a.landmarks[i].part != b.landmarks[i].part) return false;
  return a.jaw_hinge_mm == b.jaw_hinge_mm && a.jaw_axis == b.jaw_axis;
}

int run_time(int reps) {
  const std::string ours = fayin::mesh::write_glb(head());
  const std::string theirs = tg::write_glb(head());
  std::printf("default head: %zu vertices; glb by fayin %zu bytes, by tinygltf %zu bytes (%s)\n", head().vertex_count(), ours.size(),
              theirs.size(), ours == theirs ? "identical" : "different bytes");
  auto a = fayin::mesh::read_glb(ours, "ours.glb"), b = tg::read_glb(ours, "ours.glb");
  auto c = fayin::mesh::read_glb(theirs, "theirs.glb"), d = tg::read_glb(theirs, "theirs.glb");
  std::printf("cross-reads: fayin(fayin's)=%s tinygltf(fayin's)=%s fayin(tinygltf's)=%s tinygltf(tinygltf's)=%s\n",
              a ? "ok" : a.error().message.c_str(), b ? "ok" : b.error().message.c_str(), c ? "ok" : c.error().message.c_str(),
              d ? "ok" : d.error().message.c_str());
  if (a && b && c && d)
    std::printf("same head from every read: %s\n", same_head(*a, *b) && same_head(*a, *c) && same_head(*a, *d) ? "yes" : "NO");
  std::size_t sink = 0;
  row("write: fayin::mesh::write_glb", times_ms(reps, [&] { sink += fayin::mesh::write_glb(head()).size(); }));
  row("write: tinygltf", times_ms(reps, [&] { sink += tg::write_glb(head()).size(); }));
  row("load:  fayin::mesh::read_glb", times_ms(reps, [&] { sink += fayin::mesh::read_glb(ours, "h.glb")->parts.size(); }));
  row("load:  tinygltf", times_ms(reps, [&] { sink += tg::read_glb(ours, "h.glb")->parts.size(); }));
  return sink == 0;
}

// --- strictness --------------------------------------------------------------------------------------------------

std::string u32le(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

// As gltf_test.cpp's glb_with_json: JSON padded with spaces, then a BIN chunk; bin_declared overrides the BIN
// chunk's length field, file_declared the header's length field.
std::string glb_with_json(std::string text, const std::string& bin = std::string(16, '\0'), long bin_declared = -1,
                          long file_declared = -1) {
  while (text.size() % 4 != 0) text.push_back(' ');
  const auto total = static_cast<std::uint32_t>(28 + text.size() + bin.size());
  std::string out =
      u32le(fayin::mesh::kGlbMagic) + u32le(2) + u32le(file_declared >= 0 ? static_cast<std::uint32_t>(file_declared) : total);
  out += u32le(static_cast<std::uint32_t>(text.size())) + u32le(fayin::mesh::kGlbChunkJson) + text;
  out += u32le(bin_declared >= 0 ? static_cast<std::uint32_t>(bin_declared) : static_cast<std::uint32_t>(bin.size()));
  out += u32le(fayin::mesh::kGlbChunkBin) + bin;
  return out;
}

std::string one_tongue(const std::string& accessor, const std::string& view = R"({"buffer":0,"byteOffset":0,"byteLength":16})") {
  return R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":16}],"bufferViews":[)" + view + R"(],"accessors":[)" + accessor +
         R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":0}]}],"nodes":[{"name":"tongue","mesh":0}]})";
}

// A valid one-triangle tongue: 3 float32 VEC3 positions (36 bytes) and 3 uint32 indices (12 bytes).
const std::string kTriangleBin = [] {
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint32_t i[3] = {0, 1, 2};
  return std::string(reinterpret_cast<const char*>(p), 36) + std::string(reinterpret_cast<const char*>(i), 12);
}();

nlohmann::json triangle_doc() {
  return nlohmann::json::parse(
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":48}],
          "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],
          "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},
                       {"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}],
          "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
          "nodes":[{"name":"tongue","mesh":0}],"scenes":[{"nodes":[0]}]})");
}

// A file "on the server" that a glb's buffer uri names: run_strict writes a valid triangle's BIN data there.
std::string outside_path() { return (std::filesystem::temp_directory_path() / "gltf_compare_outside.bin").string(); }

struct Case {
  std::string name;
  std::string bytes;
};

// The default head's glb with its JSON changed by edit (and its own BIN chunk).
std::string head_with(const std::function<void(nlohmann::json&)>& edit) {
  const std::string bytes = fayin::mesh::write_glb(head());
  std::uint32_t json_len = 0, bin_len = 0;
  std::memcpy(&json_len, bytes.data() + 12, 4);
  std::memcpy(&bin_len, bytes.data() + 20 + json_len, 4);
  nlohmann::json doc = nlohmann::json::parse(bytes.substr(20, json_len));
  edit(doc);
  return glb_with_json(doc.dump(), bytes.substr(28 + json_len, bin_len));
}

std::vector<Case> builtin_cases() {
  std::vector<Case> cases;
  const std::string good = fayin::mesh::write_glb(head());
  cases.push_back({"(valid) default head", good});
  cases.push_back({"(valid) one-triangle tongue", glb_with_json(triangle_doc().dump(), kTriangleBin)});
  // tests/mesh/gltf_test.cpp
  cases.push_back({"test: 10 bytes", good.substr(0, 10)});
  std::string bad = good;
  bad[0] = 'x';
  cases.push_back({"test: bad magic", bad});
  bad = good;
  bad[4] = 3;
  cases.push_back({"test: version 3", bad});
  bad = good;
  bad.resize(bad.size() - 4);
  cases.push_back({"test: BIN cut by 4 bytes", bad});
  cases.push_back({"test: JSON nested 100000 deep", glb_with_json(std::string(100000, '[') + std::string(100000, ']'))});
  for (const std::string count : {"1537228672809129302", "16777217", "2", "-1"})
    cases.push_back({"test: accessor count " + count,
                     glb_with_json(one_tongue(R"({"bufferView":0,"componentType":5126,"count":)" + count + R"(,"type":"VEC3"})"))});
  cases.push_back(
      {"test: view byteOffset 2^64-4", glb_with_json(one_tongue(R"({"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"})",
                                                                R"({"buffer":0,"byteOffset":18446744073709551612,"byteLength":16})"))});
  for (const std::string ref : {"0.5", "1e300", "\"0\"", "-3"}) {
    std::string text = one_tongue(R"({"bufferView":0,"componentType":5126,"count":1,"type":"VEC3"})");
    text.replace(text.find(R"("POSITION":0)"), 12, R"("POSITION":)" + ref);
    cases.push_back({"test: POSITION index " + ref, glb_with_json(text)});
  }
  cases.push_back(
      {"test: landmark vertex 3.5", head_with([](nlohmann::json& d) { d["scenes"][0]["extras"]["landmarks"][0]["vertex"] = 3.5; })});
  // More hostile inputs, each aimed at a place where the two differ or could.
  const std::string tri = triangle_doc().dump();
  cases.push_back({"BIN chunk length 8 past the file", glb_with_json(
                                                           [] {
                                                             auto d = triangle_doc();
                                                             d["buffers"][0]["byteLength"] = 56;
                                                             return d.dump();
                                                           }(),
                                                           kTriangleBin, 56)});
  cases.push_back({"header length < file size (4 junk bytes after)", glb_with_json(tri, kTriangleBin) + std::string(4, '\0')});
  {
    std::string with_junk = glb_with_json(tri, kTriangleBin) + std::string(4, '\0');
    const auto n = static_cast<std::uint32_t>(with_junk.size());
    std::memcpy(with_junk.data() + 8, &n, 4);
    cases.push_back({"4 junk bytes after BIN, counted in the header", with_junk});
  }
  for (const int depth : {100000, 1000000}) {
    std::string text = tri;
    const std::string scenes = R"("scenes":[{"nodes":[0]}])";
    text.replace(text.find(scenes), scenes.size(),
                 R"("scenes":[{"nodes":[0],"extras":)" + std::string(static_cast<std::size_t>(depth), '[') +
                     std::string(static_cast<std::size_t>(depth), ']') + "}]");
    cases.push_back({"scene extras nested " + std::to_string(depth) + " deep", glb_with_json(text, kTriangleBin)});
  }
  {
    auto d = triangle_doc();
    d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 4294967296ULL;
    cases.push_back({"POSITION index 2^32 (int truncation)", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["meshes"][0]["primitives"][0]["indices"] = 4294967297ULL;
    cases.push_back({"indices index 2^32+1", glb_with_json(d.dump(), kTriangleBin)});
  }
  cases.push_back({"landmark vertex 2^32 (int truncation)",
                   head_with([](nlohmann::json& d) { d["scenes"][0]["extras"]["landmarks"][0]["vertex"] = 4294967296ULL; })});
  cases.push_back(
      {"a null among the landmarks", head_with([](nlohmann::json& d) { d["scenes"][0]["extras"]["landmarks"].push_back(nullptr); })});
  cases.push_back({"a null in jaw_hinge_mm [x, null, y, z]", head_with([](nlohmann::json& d) {
                     auto& h = d["scenes"][0]["extras"]["jaw_hinge_mm"];
                     h.insert(h.begin() + 1, nullptr);
                   })});
  {
    auto d = triangle_doc();
    d["nodes"].push_back({{"name", "velum"}, {"mesh", 0.5}});
    cases.push_back({"second part node with \"mesh\": 0.5", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["meshes"][0]["primitives"][0]["mode"] = "4";
    cases.push_back({"primitive \"mode\": \"4\" (a string)", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["meshes"][0]["primitives"][0]["mode"] = 0;
    cases.push_back({"primitive mode 0 (points)", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["buffers"][0]["byteLength"] = 0;
    cases.push_back({"buffer byteLength 0", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["buffers"][0]["byteLength"] = 40;
    cases.push_back({"buffer byteLength 40 < what the views use", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["bufferViews"][0]["byteStride"] = 13;
    cases.push_back({"byteStride 13", glb_with_json(d.dump(), kTriangleBin)});
    d = triangle_doc();
    d["buffers"][0]["uri"] = outside_path();
    std::string no_bin = d.dump();
    while (no_bin.size() % 4 != 0) no_bin.push_back(' ');
    cases.push_back({"no BIN chunk, buffer uri = a file on the server",
                     u32le(fayin::mesh::kGlbMagic) + u32le(2) + u32le(static_cast<std::uint32_t>(20 + no_bin.size())) +
                         u32le(static_cast<std::uint32_t>(no_bin.size())) + u32le(fayin::mesh::kGlbChunkJson) + no_bin});
  }
  return cases;
}

using Reader = std::function<std::string(std::string_view)>;

// Runs reader in a child on an exactly sized heap copy of bytes (so that ASan sees any over-read): "accept",
// "reject: why", or how the child died.
std::string in_child(const Reader& reader, const std::string& bytes) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::unique_ptr<char[]> copy(new char[bytes.size() == 0 ? 1 : bytes.size()]);
    std::memcpy(copy.get(), bytes.data(), bytes.size());
    const std::string result = reader(std::string_view(copy.get(), bytes.size()));
    (void)!write(fds[1], result.data(), result.size());
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return "CRASH (signal " + std::to_string(WTERMSIG(status)) + ")";
  if (WEXITSTATUS(status) != 0) return "CRASH (exit " + std::to_string(WEXITSTATUS(status)) + ", sanitizer report on stderr)";
  return out;
}

template <typename R>
std::string verdict(const R& r) {
  if (!r) {
    std::string m = r.error().message;
    std::replace(m.begin(), m.end(), '\n', ' ');
    if (m.size() > 110) m = m.substr(0, 107) + "...";
    return "reject: " + m;
  }
  return "accept (" + std::to_string(r->parts.size()) + " parts, " + std::to_string(r->landmarks.size()) + " landmarks)";
}

int run_strict(const std::vector<std::string>& files) {
  {
    std::ofstream outside(outside_path(), std::ios::binary);
    outside << kTriangleBin;
  }
  std::vector<Case> cases = builtin_cases();
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    cases.push_back({"file: " + f.substr(f.rfind('/') + 1), ss.str()});
  }
  const Reader ours = [](std::string_view b) { return verdict(fayin::mesh::read_glb(b, "x.glb")); };
  const Reader theirs = [](std::string_view b) { return verdict(tg::read_glb(b, "x.glb")); };
  const Reader plain = [](std::string_view b) {
    // Debian's tinygltf as it comes: default file callbacks and image loader.
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(b.data()),
                                                static_cast<unsigned int>(b.size()));
    return ok ? "loads (buffer 0: " + std::to_string(model.buffers.empty() ? 0 : model.buffers[0].data.size()) + " bytes)"
              : "refuses: " + err.substr(0, err.find('\n'));
  };
  int differ = 0, accepted = 0;
  for (const Case& c : cases) {
    const std::string a = in_child(ours, c.bytes), b = in_child(theirs, c.bytes);
    const bool same = a.substr(0, 6) == b.substr(0, 6);
    differ += !same;
    accepted += a.starts_with("accept");
    std::printf("%s %-48s\n      fayin:    %s\n      tinygltf: %s\n", same ? "  " : "!!", c.name.c_str(), a.c_str(), b.c_str());
    if (c.name.starts_with("no BIN chunk"))
      std::printf("      tinygltf with its default callbacks: %s\n", in_child(plain, c.bytes).c_str());
  }
  std::printf("%zu inputs, %d where accept/reject/crash differ; fayin accepts %d\n", cases.size(), differ, accepted);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "time";
  if (mode == "time") return run_time(argc > 2 ? std::atoi(argv[2]) : 20);
  if (mode == "strict") return run_strict(std::vector<std::string>(argv + 2, argv + argc));
  std::fprintf(stderr, "usage: gltf_compare time [REPS] | strict [FILE...]\n");
  return 2;
}
