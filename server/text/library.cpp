#include "text/library.hpp"

#include <array>

namespace fayin::text {
namespace {

// Table 2, in the paper's column order.
constexpr std::array kPairs = {
    ConfusablePair{"u-v", "u", "ü", "rounded back vs rounded front vowel", 0.90},
    ConfusablePair{"a-o", "a", "o", "open vowel vs rounded mid vowel", 1.00},
    ConfusablePair{"e-i", "e", "i", "mid unrounded vs close front vowel", 0.90},
    ConfusablePair{"ge-de", "gē", "dē", "velar vs alveolar stop", 0.85},
    ConfusablePair{"le-ne", "lē", "nē", "lateral vs nasal", 0.80},
    ConfusablePair{"xi-qi", "xī", "qī", "fricative vs aspirated affricate", 0.80},
    ConfusablePair{"ri-chi", "rī", "chī", "retroflex approximant vs aspirated affricate", 0.85},
    ConfusablePair{"zi-zhi", "zī", "zhī", "flat vs retroflex affricate", 1.00},
    ConfusablePair{"ci-chi", "cī", "chī", "flat vs retroflex aspirated affricate", 1.00},
    ConfusablePair{"si-shi", "sī", "shī", "flat vs retroflex fricative", 0.90},
};

// Table 3's texts (which include Table 1's), grouped as §2 names them. Table 3 prints "u" twice; the second,
// in the initials' column, is read as ü, the pair u/ü of Table 2.
constexpr std::array<std::string_view, 6> kFinals = {"a", "o", "e", "i", "u", "ü"};
constexpr std::array<std::string_view, 7> kInitials = {"gē", "dē", "lē", "nē", "qī", "xī", "hē"};
constexpr std::array<std::string_view, 7> kRetroflex = {"zī", "cī", "sī", "rī", "zhī", "chī", "shī"};

constexpr std::array kGroups = {
    TextGroup{"finals", "Finals", "韵母", kFinals},
    TextGroup{"initials", "Initials", "声母", kInitials},
    TextGroup{"retroflex", "Retroflex and flat initials", "卷舌音", kRetroflex},
};

// Common words a young child knows, each holding at least one fallible text; together they hold all twenty.
// The paper's own examples come first.
template <std::size_t N>
using Holds = std::array<std::string_view, N>;
constexpr Holds<2> kAyi = {"a", "i"};
constexpr Holds<1> kDidi = {"i"};
constexpr Holds<2> kXiyiji = {"xī", "i"};
constexpr Holds<1> kMama = {"a"};
constexpr Holds<1> kBobo = {"o"};
constexpr Holds<1> kMo = {"o"};
constexpr Holds<1> kE = {"e"};
constexpr Holds<2> kYifu = {"i", "u"};
constexpr Holds<1> kWuya = {"u"};
constexpr Holds<1> kYu = {"ü"};
constexpr Holds<2> kYuyi = {"ü", "i"};
constexpr Holds<1> kGege = {"gē"};
constexpr Holds<1> kDeguo = {"dē"};
constexpr Holds<1> kKuaile = {"lē"};
constexpr Holds<2> kNine = {"i", "nē"};
constexpr Holds<1> kQiche = {"qī"};
constexpr Holds<1> kXigua = {"xī"};
constexpr Holds<1> kHeshui = {"hē"};
constexpr Holds<1> kZiji = {"zī"};
constexpr Holds<2> kTuzi = {"u", "zī"};
constexpr Holds<2> kCiyu = {"cī", "ü"};
constexpr Holds<1> kGongsi = {"sī"};
constexpr Holds<2> kRizi = {"rī", "zī"};
constexpr Holds<1> kShengri = {"rī"};
constexpr Holds<1> kZhidao = {"zhī"};
constexpr Holds<1> kChifan = {"chī"};
constexpr Holds<1> kLaoshi = {"shī"};
constexpr Holds<2> kShizi = {"shī", "zī"};
constexpr Holds<2> kShisi = {"shī", "sī"};

constexpr std::array kWords = {
    CommonWord{"ā yí", "阿姨", "auntie", kAyi},
    CommonWord{"dì di", "弟弟", "little brother", kDidi},
    CommonWord{"xǐ yī jī", "洗衣机", "washing machine", kXiyiji},
    CommonWord{"mā ma", "妈妈", "mum", kMama},
    CommonWord{"bó bo", "伯伯", "uncle", kBobo},
    CommonWord{"mō", "摸", "to touch", kMo},
    CommonWord{"é", "鹅", "goose", kE},
    CommonWord{"yī fu", "衣服", "clothes", kYifu},
    CommonWord{"wū yā", "乌鸦", "crow", kWuya},
    CommonWord{"yú", "鱼", "fish", kYu},
    CommonWord{"yǔ yī", "雨衣", "raincoat", kYuyi},
    CommonWord{"gē ge", "哥哥", "big brother", kGege},
    CommonWord{"dé guó", "德国", "Germany", kDeguo},
    CommonWord{"kuài lè", "快乐", "happy", kKuaile},
    CommonWord{"nǐ ne", "你呢", "and you?", kNine},
    CommonWord{"qì chē", "汽车", "car", kQiche},
    CommonWord{"xī guā", "西瓜", "watermelon", kXigua},
    CommonWord{"hē shuǐ", "喝水", "to drink water", kHeshui},
    CommonWord{"zì jǐ", "自己", "oneself", kZiji},
    CommonWord{"tù zi", "兔子", "rabbit", kTuzi},
    CommonWord{"cí yǔ", "词语", "words", kCiyu},
    CommonWord{"gōng sī", "公司", "company", kGongsi},
    CommonWord{"rì zi", "日子", "day", kRizi},
    CommonWord{"shēng rì", "生日", "birthday", kShengri},
    CommonWord{"zhī dào", "知道", "to know", kZhidao},
    CommonWord{"chī fàn", "吃饭", "to eat", kChifan},
    CommonWord{"lǎo shī", "老师", "teacher", kLaoshi},
    CommonWord{"shī zi", "狮子", "lion", kShizi},
    CommonWord{"shí sì", "十四", "fourteen", kShisi},
};

}  // namespace

std::span<const ConfusablePair> confusable_pairs() { return kPairs; }
std::span<const CommonWord> common_words() { return kWords; }
std::span<const TextGroup> fallible_text_groups() { return kGroups; }

}  // namespace fayin::text
