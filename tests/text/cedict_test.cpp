#include "text/cedict.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace fayin::text {
namespace {

std::vector<CedictWord> parsed_ok(std::string_view text) {
  auto words = parse_cedict(text);
  EXPECT_TRUE(words) << words.error();
  return words ? *words : std::vector<CedictWord>{};
}

TEST(Cedict, ReadsEachWordsReadingsInTheFilesOrder) {
  const auto words = parsed_ok(
      "export default {\"行业\":{\"hang2 ye4\":[[1],[]]},"
      "\"大夫\":{\"da4 fu1\":[[2],[]],\"dai4 fu5\":[[3],[]]}}");
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[0].hanzi, U"行业");
  EXPECT_EQ(words[0].readings, (std::vector<std::string>{"hang2 ye4"}));
  EXPECT_EQ(words[1].hanzi, U"大夫");
  EXPECT_EQ(words[1].readings, (std::vector<std::string>{"da4 fu1", "dai4 fu5"}));
}

TEST(Cedict, SkipsSingleCharactersOtherHeadwordsAndVariantOnlyReadings) {
  const auto words = parsed_ok(
      "export default {\"88\":{\"ba1 ba1\":[[4],[]]},\"3D打印\":{\"san1 D da3 yin4\":[[8],[]]},\"长\":{\"chang2\":[[1],[]]},"
      "\"我的\":{\"wo3 de5\":[[],[7]]},\"关系\":{\"guan1 xi5\":[[5,6],[6]],\"guan1 xi4\":[[],[8]]}}");
  ASSERT_EQ(words.size(), 1u);
  EXPECT_EQ(words[0].hanzi, U"关系");
  EXPECT_EQ(words[0].readings, (std::vector<std::string>{"guan1 xi5"})) << "xi4 is only named by another line";
}

TEST(Cedict, UnescapesStringsWhiteSpaceAndATrailingSemicolon) {
  // \u884c\u4e1a is 行业; \ud840\udc00 is U+20000, an extension B ideograph.
  const auto words = parsed_ok(
      "export default {\n \"\\u884c\\u4e1a\" : { \"hang2 ye4\" : [ [ 1 ] , [ ] ] } ,\n"
      "\"\\ud840\\udc00\\u4e00\":{\"he1 yi1\":[[2],[]]}\n};\n");
  ASSERT_EQ(words.size(), 2u);
  EXPECT_EQ(words[0].hanzi, U"行业");
  EXPECT_EQ(words[1].hanzi, U"\U00020000一");
}

TEST(Cedict, EmptyObjectHasNoWords) { EXPECT_TRUE(parsed_ok("export default {}").empty()); }

TEST(Cedict, MalformedModuleIsAnErrorSayingWhere) {
  EXPECT_EQ(parse_cedict("{}").error(), "byte 1: expected \"export default\"");
  EXPECT_EQ(parse_cedict("export default {\"行业\" {").error(), "byte 26: expected ':'");
  EXPECT_EQ(parse_cedict("export default {\"行业\":{\"hang2 ye4\":[[1],[]]}").error(), "byte 48: expected ',' or '}'");
  EXPECT_EQ(parse_cedict("export default {\"a\":{\"b\":[[[1]]]}}").error(), "byte 28: expected a number");
  EXPECT_EQ(parse_cedict("export default {\"a\":{\"b\":[[x]]}}").error(), "byte 28: expected a number");
  EXPECT_EQ(parse_cedict("export default {\"\\ud840\":{}}").error(), "byte 24: expected a low surrogate");
  EXPECT_EQ(parse_cedict("export default {\"abc").error(), "byte 21: expected the string's closing '\"'");
  EXPECT_EQ(parse_cedict("export default {} x").error(), "byte 19: expected the end after the module's object");
}

TEST(Cedict, MissingFileIsAnErrorNamingIt) {
  const auto words = read_cedict("/nonexistent/simplified.js");
  ASSERT_FALSE(words);
  EXPECT_EQ(words.error(), "cedict: /nonexistent/simplified.js: No such file or directory");
}

}  // namespace
}  // namespace fayin::text
