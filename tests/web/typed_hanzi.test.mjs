// The characters of a text as typed (web/js/ui/typed_hanzi.js), read by node without a browser: the cases of the
// server's ToneMarks.AMixedTextReadsAsItsCharactersThenTheWholeReadingOnce (tests/text/tone_marks_test.cpp), so
// that the pages and the server's report, sheets and CSVs read a mixed text alike.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { typedHanzi } from '../../web/js/ui/typed_hanzi.js';

test('pinyin typed among the characters is left out, once between two of them as a space', () => {
  const cases = [
    ['你好 ma5', '你好'], ['你好ma5', '你好'], ['ma5 你好', '你好'], ['我 ài 你', '我 你'], ['我\u3000xi\'an\u3000你', '我 你'],
    ['知道', '知道'], ['你好，世界', '你好，世界'], ['zhi1 dao4', ''], ['', ''], ['  知道\u3000', '知道'], ['nǚ 儿', '儿'],
  ];
  for (const [typed, characters] of cases) assert.equal(typedHanzi(typed), characters, typed);
  assert.equal(typedHanzi(undefined), '');
});
