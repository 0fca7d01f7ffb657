#include "http/static_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "http/mime.hpp"

namespace fayin::http {
namespace {
namespace fs = std::filesystem;

class StaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("fayin_static_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "web" / "sub");
    write("web/index.html", "<html></html>");
    write("web/app.js", "export {};");
    write("web/.env", "secret");
    write("outside.txt", "outside");
    fs::create_symlink(root_ / "outside.txt", root_ / "web" / "link.txt");
    web_ = fs::canonical(root_ / "web");
  }
  void TearDown() override { fs::remove_all(root_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(root_ / name) << text; }

  fs::path root_;
  fs::path web_;
};

TEST_F(StaticFiles, RootIsIndexHtmlWithNoCache) {
  const auto response = serve_static(web_, "/", "");
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(response->body, "<html></html>");
  EXPECT_EQ(response->content_type, "text/html; charset=utf-8");
  EXPECT_EQ(response->headers.at(0).second, "no-cache");
}

TEST_F(StaticFiles, MatchingEtagGives304WithoutBody) {
  const auto first = serve_static(web_, "/app.js", "");
  ASSERT_TRUE(first.has_value());
  const std::string etag = first->headers.at(1).second;
  EXPECT_EQ(first->headers.at(0).second, "public, max-age=3600");
  const auto second = serve_static(web_, "/app.js", "\"other\", " + etag);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->status, 304);
  EXPECT_TRUE(second->body.empty());
}

TEST_F(StaticFiles, DotfilesDirectoriesMissingAndEscapingSymlinksAreNotServed) {
  EXPECT_FALSE(serve_static(web_, "/.env", "").has_value());
  EXPECT_FALSE(serve_static(web_, "/sub", "").has_value());
  EXPECT_FALSE(serve_static(web_, "/sub/", "").has_value());
  EXPECT_FALSE(serve_static(web_, "/missing.js", "").has_value());
  EXPECT_FALSE(serve_static(web_, "/link.txt", "").has_value());
  EXPECT_FALSE(serve_static(web_, "/../outside.txt", "").has_value());
}

TEST(Mime, TableCoversTheWebAssets) {
  EXPECT_EQ(mime_type("a.mjs"), "text/javascript; charset=utf-8");
  EXPECT_EQ(mime_type("a.wasm"), "application/wasm");
  EXPECT_EQ(mime_type("head.GLB"), "model/gltf-binary");
  EXPECT_EQ(mime_type("a.wav"), "audio/wav");
  EXPECT_EQ(mime_type("README"), "application/octet-stream");
}

}  // namespace
}  // namespace fayin::http
