// The token key (auth/token_key.hpp): a file beside the database, made once with mode 0600 and 32 random bytes,
// read again at the next start; hashes made with it differ from the unkeyed BLAKE2b a stolen copy of the store
// could be searched with. Its own executable: the key is process-wide once set.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "auth/token.hpp"
#include "auth/token_key.hpp"

namespace fayin::auth {
namespace {
namespace fs = std::filesystem;

class TokenKeyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fayin_token_key_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(TokenKeyTest, IsMadeOnceWithMode0600AndKeysEveryHash) {
  const std::string unkeyed = token_hash("K7QMX2PD");
  const auto made = load_token_key(dir_ / "fayin.db");
  ASSERT_TRUE(made.has_value()) << made.error();
  EXPECT_TRUE(made->created);
  EXPECT_EQ(made->path, dir_ / "fayin.db.key");
  struct stat st {};
  ASSERT_EQ(::stat(made->path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(fs::file_size(made->path), kTokenKeyBytes);
  const std::string keyed = token_hash("K7QMX2PD");
  EXPECT_NE(keyed, unkeyed) << "a copy of the store alone must not verify a guessed code";
  EXPECT_EQ(keyed.size(), kTokenHashLength);

  const auto again = load_token_key(dir_ / "fayin.db");
  ASSERT_TRUE(again.has_value()) << again.error();
  EXPECT_FALSE(again->created);
  EXPECT_EQ(token_hash("K7QMX2PD"), keyed) << "the next start reads the same key";
}

TEST_F(TokenKeyTest, AKeyFileOthersMayReadOrOfTheWrongSizeIsRefused) {
  const fs::path db = dir_ / "fayin.db";
  std::ofstream(dir_ / "fayin.db.key", std::ios::binary) << std::string(kTokenKeyBytes, 'k');
  fs::permissions(dir_ / "fayin.db.key", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const auto open = load_token_key(db);
  ASSERT_FALSE(open.has_value());
  EXPECT_NE(open.error().find("fayin.db.key"), std::string::npos) << open.error();
  EXPECT_NE(open.error().find("0600"), std::string::npos) << open.error();
  fs::permissions(dir_ / "fayin.db.key", fs::perms::owner_read | fs::perms::owner_write);
  std::ofstream(dir_ / "fayin.db.key", std::ios::binary | std::ios::app) << "x";
  const auto longer = load_token_key(db);
  ASSERT_FALSE(longer.has_value());
  EXPECT_NE(longer.error().find("exactly 32 bytes"), std::string::npos) << longer.error();
}

}  // namespace
}  // namespace fayin::auth
