// The pair's distinguishing articulator (web/js/articulator.js), read by node without a browser: for the paper's
// Table 2 pairs and nǐ / lǐ, as the server's clips list their phonemes (silence first and last).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { distinguishingArticulator } from '../../web/js/articulator.js';

const clip = (...names) => ['sil', ...names, 'sil'].map((phoneme) => ({ phoneme }));

test('the coronal pairs are told by the tongue tip, at the consonant', () => {
  for (const [a, b] of [['z', 'zh'], ['c', 'ch'], ['s', 'sh'], ['l', 'n'], ['r', 'ch'], ['g', 'd']]) {
    const found = distinguishingArticulator(clip(a, 'ii'), clip(b, 'iii'));
    assert.deepEqual(found, { articulator: 'tip', parts: ['tongue'], around: 'apex', index: 0, a, b }, `${a} / ${b}`);
  }
});

test('a rounding contrast and the labials are told by the lips, the other vowels by the tongue body', () => {
  assert.equal(distinguishingArticulator(clip('a'), clip('o')).articulator, 'lips');
  assert.deepEqual(distinguishingArticulator(clip('b', 'a'), clip('p', 'a')).parts, ['upper_lip', 'lower_lip']);
  assert.equal(distinguishingArticulator(clip('u'), clip('v')).articulator, 'body');
  assert.equal(distinguishingArticulator(clip('e'), clip('i')).articulator, 'body');
  assert.equal(distinguishingArticulator(clip('x', 'i'), clip('q', 'i')).articulator, 'body');
});

test('the first difference decides, counted without silence; the same phonemes have none', () => {
  const found = distinguishingArticulator(clip('n', 'i'), ['l', 'i']);
  assert.equal(found.index, 0);
  assert.equal(distinguishingArticulator(clip('m', 'a', 'n'), clip('m', 'a', 'ng')).index, 2);
  assert.equal(distinguishingArticulator(clip('z', 'ii'), clip('z', 'ii')), null);
  assert.equal(distinguishingArticulator(clip('a'), clip('a', 'n')).b, 'n');
});
