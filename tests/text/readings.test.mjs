// How fayin reads common words, against an independent reader (npm pinyin-pro, a test oracle only):
// the 3,000 most frequent words of two to four characters in jieba's word list (Debian's python3-jieba),
// read by `fayin parse --pinyin -` in one process and by pinyin-pro, syllable by syllable with tones.
// Every difference must be listed in docs/readings.md's table, and every word listed there must still differ:
// the table is exactly what fayin and pinyin-pro disagree on today.
//   node tests/text/readings.test.mjs            the check (ctest readings_agreement)
//   node tests/text/readings.test.mjs --write    rewrites the table in docs/readings.md from this run
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const kWords = 3000;
const kJiebaDictionary = '/usr/lib/python3/dist-packages/jieba/dict.txt';
const kTableBegin = '<!-- readings-table: begin (node tests/text/readings.test.mjs --write) -->';
const kTableEnd = '<!-- readings-table: end -->';

const here = path.dirname(fileURLToPath(import.meta.url));
const source = process.env.FAYIN_SOURCE_DIR ?? path.resolve(here, '../..');
const binary = process.env.FAYIN_BINARY ?? path.join(source, 'build/ci/fayin');
const docs = path.join(source, 'docs/readings.md');
const write = process.argv.includes('--write');

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(77);
}

if (!existsSync(kJiebaDictionary)) skip(`needs ${kJiebaDictionary} (Debian package python3-jieba; run deploy/install.sh)`);
const require = createRequire(path.join(source, 'tests/web/package.json'));
let pinyin;
try {
  ({ pinyin } = require('pinyin-pro'));
} catch {
  skip('needs npm pinyin-pro in tests/web/node_modules (npm ci in tests/web; deploy/install.sh does it)');
}

// The most frequent words of two to four characters of the unified ideographs block.
const words = readFileSync(kJiebaDictionary, 'utf8').split('\n')
  .map((line) => line.split(' '))
  .filter(([word, count]) => count && /^[\u4e00-\u9fff]{2,4}$/u.test(word))
  .map(([word, count]) => ({ word, count: Number(count) }))
  .sort((a, b) => b.count - a.count)
  .slice(0, kWords)
  .map(({ word }) => word);

const parsed = spawnSync(binary, ['parse', '--pinyin', '-'], { input: words.join('\n') + '\n', encoding: 'utf8', maxBuffer: 1 << 24 });
if (parsed.status !== 0) {
  console.error(`fayin parse failed (${parsed.status}): ${parsed.stderr}`);
  process.exit(1);
}
const ours = parsed.stdout.trimEnd().split('\n');
if (ours.length !== words.length) {
  console.error(`fayin parse wrote ${ours.length} lines for ${words.length} words`);
  process.exit(1);
}

// pinyin-pro writes the neutral tone 0 and ü as ü; fayin writes 5 and v.
const oracle = (word) => pinyin(word, { toneType: 'num', type: 'array' }).map((s) => s.replace(/0$/, '5').replace('ü', 'v'));

function kind(mine, theirs) {
  const letters = (s) => s.slice(0, -1);
  if (mine.some((s, i) => letters(s) !== letters(theirs[i]))) return 'syllable';
  if (mine.every((s, i) => s === theirs[i] || s.endsWith('5') || theirs[i].endsWith('5'))) return 'neutral tone';
  return 'tone';
}

const differences = [];
words.forEach((word, i) => {
  const mine = ours[i].split(' ');
  const theirs = oracle(word);
  if (mine.join(' ') !== theirs.join(' ')) differences.push({ word, mine: mine.join(' '), theirs: theirs.join(' '), kind: kind(mine, theirs) });
});
const agree = words.length - differences.length;
const share = (100 * agree / words.length).toFixed(1);
const counts = ['syllable', 'tone', 'neutral tone'].map((k) => `${differences.filter((d) => d.kind === k).length} ${k}`).join(', ');
console.log(`${words.length} common words: fayin and pinyin-pro agree on ${agree} (${share} %); ${differences.length} differ (${counts})`);

const text = readFileSync(docs, 'utf8');
const begin = text.indexOf(kTableBegin);
const end = text.indexOf(kTableEnd);
if (begin < 0 || end < begin) {
  console.error(`${docs}: no table between "${kTableBegin}" and "${kTableEnd}"`);
  process.exit(1);
}

if (write) {
  const order = { syllable: 0, tone: 1, 'neutral tone': 2 };
  const rows = [...differences].sort((a, b) => order[a.kind] - order[b.kind]);
  const table = [
    kTableBegin,
    `${words.length} common words: fayin and pinyin-pro agree on ${agree} (${share} %); ${differences.length} differ (${counts}).`,
    '',
    '| word | fayin | pinyin-pro | differs in |',
    '|---|---|---|---|',
    ...rows.map((d) => `| ${d.word} | ${d.mine} | ${d.theirs} | ${d.kind} |`),
    kTableEnd,
  ].join('\n');
  writeFileSync(docs, text.slice(0, begin) + table + text.slice(end + kTableEnd.length));
  console.log(`wrote ${rows.length} rows to ${docs}`);
  process.exit(0);
}

// The table's rows as documented: word -> "fayin / pinyin-pro".
const listed = new Map();
for (const line of text.slice(begin, end).split('\n')) {
  const cells = line.split('|').map((c) => c.trim());
  if (cells.length >= 5 && /^[\u4e00-\u9fff]+$/u.test(cells[1])) listed.set(cells[1], `${cells[2]} / ${cells[3]}`);
}
const problems = [];
for (const d of differences) {
  const documented = listed.get(d.word);
  if (documented === undefined) problems.push(`${d.word}: fayin ${d.mine}, pinyin-pro ${d.theirs}, not listed in docs/readings.md`);
  else if (documented !== `${d.mine} / ${d.theirs}`) problems.push(`${d.word}: fayin ${d.mine}, pinyin-pro ${d.theirs}; docs/readings.md says ${documented}`);
  listed.delete(d.word);
}
for (const word of listed.keys()) problems.push(`${word}: listed in docs/readings.md but fayin and pinyin-pro now agree`);
if (problems.length > 0) {
  console.error(problems.join('\n'));
  console.error(`${problems.length} rows of docs/readings.md are out of date: node tests/text/readings.test.mjs --write, then explain them`);
  process.exit(1);
}
console.log('docs/readings.md lists every difference');
