-- A perception test's texts as they were typed, beside their tone-numbered pinyin, when they were typed in Hanzi
-- (docs/perception.md, as schema/013_typed_hanzi.sql keeps a drill's and a record's): a rater is shown "知道 zhī dào",
-- and the CSV exports carry them in columns of their own. a_hanzi: the item's a (a rating test's text), b_hanzi: a
-- pair's b; '' for a text typed in pinyin, and for every item stored before this migration (those read as pinyin
-- only, as before; nothing stored changes). The limit is the texts' own, 200 bytes (perception::kMaxTextLength).
ALTER TABLE perception_items ADD COLUMN a_hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(a_hanzi AS BLOB)) <= 200);
ALTER TABLE perception_items ADD COLUMN b_hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(b_hanzi AS BLOB)) <= 200);
