// The pair's distinguishing articulator (web/js/articulator.js), read by node without a browser: for the paper's
// Table 2 pairs and nǐ / lǐ, as the server's clips list their phonemes (silence first and last).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { distinguishingArticulator } from '../../web/js/articulator.js';

const clip = (...names) => ['sil', ...names, 'sil'].map((phoneme) => ({ phoneme }));

test('the coronal pairs are told by the tongue tip, at the consonant', () => {
  for (const [a, b] of [['z', 'zh'], ['c', 'ch'], ['s', 'sh'], ['r', 'l'], ['r', 'ch'], ['g', 'd']]) {
    const found = distinguishingArticulator(clip(a, 'ii'), clip(b, 'iii'));
    assert.deepEqual(found, { articulator: 'tip', parts: ['tongue'], around: 'apex', index: 0, a, b }, `${a} / ${b}`);
  }
});

test('a nasal against an oral consonant at its place is told by the velum: n / l, n / d, m / b', () => {
  for (const [a, b] of [['l', 'n'], ['n', 'l'], ['n', 'd'], ['t', 'n'], ['m', 'b'], ['p', 'm']]) {
    const found = distinguishingArticulator(clip(a, 'i'), clip(b, 'i'));
    assert.deepEqual(found, { articulator: 'velum', parts: ['velum'], around: null, index: 0, a, b }, `${a} / ${b}`);
  }
  // At different places the place tells them: m / n by the lips, n / g by the tongue tip.
  assert.equal(distinguishingArticulator(clip('m', 'a'), clip('n', 'a')).articulator, 'lips');
  assert.equal(distinguishingArticulator(clip('n', 'e'), clip('g', 'e')).articulator, 'tip');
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
