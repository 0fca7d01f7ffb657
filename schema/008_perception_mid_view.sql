-- Perception tests may show the midsagittal cutaway (view 'mid', docs/render.md), the view where the tongue
-- shows: perception_answers' CHECK on view gains it. SQLite cannot change a CHECK in place, so the table is
-- made anew with the same columns, keys, index and trigger, and the answers copied into it in id order (ids
-- kept). Nothing references perception_answers.
CREATE TABLE perception_answers_008 (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  test_id      INTEGER NOT NULL,
  rater_id     INTEGER NOT NULL,
  trial        INTEGER NOT NULL CHECK (trial BETWEEN 0 AND 1999),
  item_id      INTEGER NOT NULL,
  repetition   INTEGER NOT NULL CHECK (repetition BETWEEN 0 AND 9),
  view         TEXT NOT NULL CHECK (view IN ('front', 'side', 'both', 'mid')),
  model        TEXT NOT NULL CHECK (model IN ('paper', 'cm', 'fitted')),
  shown_first  TEXT,
  first        TEXT,
  correct      INTEGER CHECK (correct IS NULL OR correct IN (0, 1)),
  score        INTEGER CHECK (score IS NULL OR score BETWEEN 1 AND 5),
  response_ms  INTEGER NOT NULL CHECK (response_ms BETWEEN 0 AND 3600000),
  answered_s   INTEGER NOT NULL,
  FOREIGN KEY (test_id, rater_id) REFERENCES perception_raters(test_id, user_id) ON DELETE CASCADE,
  FOREIGN KEY (item_id, test_id) REFERENCES perception_items(id, test_id) ON DELETE CASCADE,
  UNIQUE (test_id, rater_id, trial),
  CHECK ((shown_first IS NULL) = (first IS NULL) AND (first IS NULL) = (correct IS NULL)),
  CHECK ((score IS NULL) = (first IS NOT NULL)),
  CHECK (correct IS NULL OR correct = (first = shown_first))
) STRICT;
INSERT INTO perception_answers_008
  SELECT id, test_id, rater_id, trial, item_id, repetition, view, model, shown_first, first, correct, score,
         response_ms, answered_s
  FROM perception_answers ORDER BY id;
DROP TABLE perception_answers;
ALTER TABLE perception_answers_008 RENAME TO perception_answers;
CREATE INDEX perception_answers_by_item ON perception_answers(item_id, test_id);

CREATE TRIGGER perception_answers_no_update BEFORE UPDATE ON perception_answers
BEGIN
  SELECT RAISE(ABORT, 'perception_answers: answers cannot be changed');
END;
