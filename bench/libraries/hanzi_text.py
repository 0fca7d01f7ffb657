#!/usr/bin/env python3
"""A ~10 MB Hanzi running text for utf8_compare (docs/libraries.md): every character with a kMandarin reading in
Debian's Unihan_Readings.txt.bz2 (unicode-data) in code point order, a full-width comma after every 7th and a full
stop and newline after every 23rd, repeated to 10 MB and cut at a line end.
  hanzi_text.py OUT [--basic]     --basic: only U+4E00-U+9FFF (all 3-byte; without it 36 % are 4-byte Ext. B-G)"""
import bz2
import sys

out, basic = sys.argv[1], "--basic" in sys.argv[2:]
with bz2.open("/usr/share/unicode/Unihan_Readings.txt.bz2", "rt", encoding="utf-8") as f:
    cps = [int(line.split("\t")[0][2:], 16) for line in f if "\tkMandarin\t" in line]
if basic:
    cps = [c for c in cps if 0x4E00 <= c <= 0x9FFF]
text = "".join(chr(c) + ("。\n" if i % 23 == 22 else "，" if i % 7 == 6 else "") for i, c in enumerate(cps)).encode()
data = text * (10_000_000 // len(text) + 1)
with open(out, "wb") as f:
    f.write(data[: data.rfind(b"\n", 0, 10_000_000) + 1])
