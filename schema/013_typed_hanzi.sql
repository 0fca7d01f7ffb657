-- The texts as they were typed, beside their tone-numbered pinyin, when they were typed in Hanzi (docs/records.md):
-- the numbers alone do not say which characters a teacher meant (zhi1 dao4 is 知道; shi4 is 是, 事 or 市), so a text
-- typed 知道 reads "知道 zhī dào" on every page, and the child sees the characters. '' for a text typed in pinyin, and
-- for every row stored before this migration (those read as pinyin only, as before); nothing stored changes. The
-- limit is the texts' own, 200 bytes (records::kMaxTextLength). An attempt copies its item's, as it copies the text.
ALTER TABLE drill_items ADD COLUMN hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(hanzi AS BLOB)) <= 200);
ALTER TABLE drill_items ADD COLUMN pair_hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(pair_hanzi AS BLOB)) <= 200);
ALTER TABLE error_records ADD COLUMN target_hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(target_hanzi AS BLOB)) <= 200);
ALTER TABLE error_records ADD COLUMN produced_hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(produced_hanzi AS BLOB)) <= 200);
ALTER TABLE attempts ADD COLUMN hanzi TEXT NOT NULL DEFAULT '' CHECK (length(CAST(hanzi AS BLOB)) <= 200);
