// The weights cache: a second bind of the same head is a cache hit with bit-identical weights and frames; a
// changed mesh misses, and so does a blob whose values are not weights.
#include "deform/weights_cache.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <tuple>

#include "deform/head_fixture.hpp"
#include "deform/head_frame.hpp"
#include "store/default_speaker.hpp"

namespace fayin::deform {
namespace {

TEST(WeightsCache, ASecondBindAfterARestartIsACacheHitWithIdenticalResults) {
  const auto path = std::filesystem::temp_directory_path() / ("fayin_weights_cache_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  const mesh::Head head = testing::ellipsoid_head(testing::test_speaker().rest_mm);
  std::size_t progress_calls = 0;
  HeadBinding first;
  {
    auto db = store::open_store(path);
    ASSERT_TRUE(db) << db.error().message;
    WeightsCache cache(*db);
    auto b = bind_head(head, {&cache, [&](std::string_view, std::size_t, std::size_t) { ++progress_calls; }});
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(b->cache_hits(), 0u);
    first = std::move(*b);
  }
  EXPECT_GT(progress_calls, 0u);
  {
    auto db = store::open_store(path);  // a restart: a new connection to the same file
    ASSERT_TRUE(db);
    WeightsCache cache(*db);
    progress_calls = 0;
    auto second = bind_head(head, {&cache, [&](std::string_view, std::size_t, std::size_t) { ++progress_calls; }});
    ASSERT_TRUE(second);
    EXPECT_EQ(second->cache_hits(), 4u);  // face, both lips, tongue
    EXPECT_EQ(progress_calls, 0u);
    for (std::size_t i = 0; i < head.parts.size(); ++i) {
      const Weights& a = first.parts[i].weights.weights;
      const Weights& b = second->parts[i].weights.weights;
      ASSERT_EQ(a.nonZeros(), b.nonZeros());
      EXPECT_TRUE(Eigen::MatrixXd(a) == Eigen::MatrixXd(b)) << part_name(head.parts[i].part);
      EXPECT_EQ(first.parts[i].weights.nearest_count, second->parts[i].weights.nearest_count);
    }
    FrameInput in;
    in.displacement_mm.setConstant(1.25);
    in.velum_elevation = 0.5;
    HeadFrame fa, fb;
    deform_head(head, first, in, fa);
    deform_head(head, *second, in, fb);
    for (std::size_t i = 0; i < head.parts.size(); ++i) EXPECT_TRUE(fa.parts[i] == fb.parts[i]);

    mesh::Head changed = head;
    changed.parts[6].vertices_mm(0, 0) += 0.001;  // the tongue
    auto third = bind_head(changed, {&cache, {}});
    ASSERT_TRUE(third);
    EXPECT_EQ(third->cache_hits(), 3u);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
}

TEST(WeightsCache, ABlobWhoseValuesAreNotWeightsIsAMiss) {
  const auto path = std::filesystem::temp_directory_path() / ("fayin_weights_bad_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  {
    auto db = store::open_store(path);
    ASSERT_TRUE(db) << db.error().message;
    WeightsCache cache(*db);
    // Row 0 sums to 1 in every case; row 1 is broken in each way the loader must refuse.
    for (const auto& [name, a, b] : {std::tuple{"good", 0.25, 0.75}, std::tuple{"negative", -0.25, 1.25},
                                     std::tuple{"not a partition", 0.5, 0.75}, std::tuple{"nan", std::nan(""), 0.5}}) {
      SibsonWeights w;
      w.weights.resize(2, 2);
      w.weights.insert(0, 0) = 1.0;
      w.weights.insert(1, 0) = a;
      w.weights.insert(1, 1) = b;
      w.weights.makeCompressed();
      const std::string key(16, name[0]);  // keys are 16 characters; the cases' first letters differ
      auto saved = cache.save(key, mesh::Part::tongue, w);
      ASSERT_TRUE(saved) << saved.error().message;
      auto loaded = cache.load(key, 2, 2);
      ASSERT_TRUE(loaded) << name;
      EXPECT_EQ(loaded->has_value(), std::string(name) == "good") << name;
    }
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + "-wal");
  std::filesystem::remove(path.string() + "-shm");
}

}  // namespace
}  // namespace fayin::deform
