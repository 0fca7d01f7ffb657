// The characters of a text as a teacher typed it, without the pinyin typed among them, as the server's
// text::typed_hanzi (server/text/tone_marks.hpp; docs/records.md, "Texts typed in Hanzi"): each run of pinyin
// (letters, digits, tone marks, ' and :) and white space between two characters becomes one space, and is dropped
// at either end. "你好 ma5" → "你好", so that a mixed text reads "你好 nǐ hǎo ma", the whole reading once.

const kPinyinOrBlank = /[\sA-Za-z0-9\u00C0-\u024F\u1E00-\u1EFF\u0300-\u036F':\u2019]+/gu;

export function typedHanzi(typed) {
  return String(typed || '').replace(kPinyinOrBlank, ' ').trim();
}
