// The head_weights rows: what is saved under a key loads back byte for byte, a second save replaces the first,
// and an unknown key is a miss, not an error.
#include "store/head_weights.hpp"

#include <gtest/gtest.h>

#include "store/default_speaker.hpp"

namespace fayin::store {
namespace {

HeadWeights row_of(std::vector<unsigned char> blob, std::int64_t rows) {
  return HeadWeights{"tongue", rows, 3, rows - 1, 1, 0, std::move(blob)};
}

TEST(HeadWeightsStore, ASavedRowLoadsBackByteForByteAndASecondSaveReplacesIt) {
  auto db = open_store(":memory:");
  ASSERT_TRUE(db) << db.error().message;
  const std::string key = "0123456789abcdef";
  const HeadWeights first = row_of({0, 1, 2, 255, 0, 7}, 2);
  ASSERT_TRUE(save_head_weights(*db, key, first));
  auto loaded = load_head_weights(*db, key);
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_TRUE(loaded->has_value());
  EXPECT_EQ((*loaded)->part, "tongue");
  EXPECT_EQ((*loaded)->rows, 2);
  EXPECT_EQ((*loaded)->cols, 3);
  EXPECT_EQ((*loaded)->sibson, 1);
  EXPECT_EQ((*loaded)->barycentric, 1);
  EXPECT_EQ((*loaded)->nearest, 0);
  EXPECT_EQ((*loaded)->weights, first.weights);

  const HeadWeights second = row_of({}, 5);  // an empty blob is a blob, not NULL (the column refuses NULL)
  auto replaced = save_head_weights(*db, key, second);
  ASSERT_TRUE(replaced) << replaced.error().message;
  loaded = load_head_weights(*db, key);
  ASSERT_TRUE(loaded && loaded->has_value());
  EXPECT_EQ((*loaded)->rows, 5);
  EXPECT_TRUE((*loaded)->weights.empty());
}

TEST(HeadWeightsStore, AnUnknownKeyIsAMissAndAMalformedKeyAnErrorNamingTheTable) {
  auto db = open_store(":memory:");
  ASSERT_TRUE(db) << db.error().message;
  auto loaded = load_head_weights(*db, "fedcba9876543210");
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_FALSE(loaded->has_value());
  auto saved = save_head_weights(*db, "short", row_of({1}, 1));  // keys are 16 characters (CHECK)
  ASSERT_FALSE(saved);
  EXPECT_NE(saved.error().message.find("head_weights"), std::string::npos) << saved.error().message;
  EXPECT_FALSE(*load_head_weights(*db, "short"));
}

}  // namespace
}  // namespace fayin::store
