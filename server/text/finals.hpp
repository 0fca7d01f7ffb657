#pragma once
// The 21 initials and 39 finals of Mandarin (the paper's 36 finals plus the apical vowels -i[ɿ], -i[ʅ]
// and ê), each final as its phoneme segments after ../shared/reference/mandarin_finals.tsv, and the
// decomposition of a toneless pinyin syllable into initial + final.
//
// Spelling rules applied by decompose() (those of the Hanyu Pinyin scheme):
//  - the longest initial is taken first: zh ch sh before z c s;
//  - with no initial, y/w spellings name i/u/ü finals: yi→i ya→ia ye→ie yao→iao you→iou yan→ian yin→in
//    yang→iang ying→ing yong→iong yu→ü yue→üe yuan→üan yun→ün; wu→u wa→ua wo→uo wai→uai wei→uei
//    wan→uan wen→uen wang→uang weng→ueng;
//  - u after j q x (and y) is ü; after n l, ü is written v (lv, nve) or u: or ü in the input;
//  - the contractions iu→iou, ui→uei, un→uen are expanded (but jun qun xun yun are ün);
//  - i after z c s is the apical -i[ɿ] (phoneme ii), after zh ch sh r the retroflex -i[ʅ] (phoneme iii);
//  - o after b p m f is the final o: phonetically [uo], but kept as the single phoneme o, as the table has it;
//  - an initial and a final make a syllable only where Mandarin has one (Final::initials): "gi", "bua"
//    and "fong" are errors.
// A final's name may also be written alone with no initial ("i", "u", "ü", "ian"), as the paper's drills
// of Tables 2-3 do; it is then read as its y/w syllable (i = yi).
#include <expected>
#include <span>
#include <string>
#include <string_view>

namespace fayin::text {

struct Final {
  std::string_view name;        // canonical: "a" "iou" "üan" "-i[ɿ]" "-i[ʅ]" "ê" (first column of the table)
  std::string_view phonemes;    // phoneme ids separated by single spaces: "i A u"
  std::string_view spelled;     // ASCII spelling after an initial, v for ü ("iu", "van"); empty if none
  std::string_view standalone;  // ASCII spelling with no initial ("you", "yuan", "eh" for ê); empty if none
  std::string_view initials;    // the initials it follows in some syllable, space separated: "j q x"
};

// The 21 initials in phoneme-inventory order: b p m f d t n l g k h j q x zh ch sh r z c s.
std::span<const std::string_view> initials();

// The 39 finals in the order of mandarin_finals.tsv.
std::span<const Final> finals();

// The final with this canonical name, or nullptr.
const Final* find_final(std::string_view name);

struct Decomposition {
  std::string_view initial;  // empty for a zero initial
  const Final* final = nullptr;
  std::string pinyin;  // canonical toneless ASCII: "zhi", "yue", "jue", "lve", "weng"
};

// Decomposes a toneless syllable written in lower-case ASCII with v for ü and ê as itself (the form
// normalize_pinyin() gives). The error is a lower-case message without the token, e.g.
// "not a Mandarin syllable". The interjections m, n, hm, ng, hng and yo are rejected with a message
// that says so: they have no final among the 39, and fayin does not animate them. wong (one rare
// character in Unihan) is read as weng, final ueng.
std::expected<Decomposition, std::string> decompose(std::string_view letters);

}  // namespace fayin::text
