-- Perception tests of the paper's §5 (server/perception, docs/perception.md): a test's configuration, its items
-- (confusable pairs for Table 2, texts with their reference for Table 3), its raters with the seed of each
-- one's trial order, and the raters' answers. The limits mirror server/perception/tests.hpp.
--
-- Deleting a test deletes its items, raters and answers (ON DELETE CASCADE), and nothing else does: answers are
-- never updated (trigger below) and no route deletes one. A rater's row holds its user with ON DELETE RESTRICT,
-- so a user who rates a test cannot be deleted while the test exists and their answers are never lost by the
-- side; only children's users are ever deleted (Records::erase_child), and a child cannot be a rater (trigger).
-- created_by has no foreign key, like records' actor ids: the creator's id stays when its user goes (user ids
-- are never reused, see auth/accounts.cpp). The speaker and a reference recording are kept by id and name, not
-- by foreign key: re-importing a speaker replaces its rows, and the test must keep what it was configured with.
-- Ids are AUTOINCREMENT: the audit log names tests and answers by id.

-- views and models are JSON arrays of distinct names in the order configured, e.g. ["front","side"]; the
-- test's conditions are views x models, views outer.
CREATE TABLE perception_tests (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  name         TEXT NOT NULL CHECK (length(name) BETWEEN 1 AND 100),
  kind         TEXT NOT NULL CHECK (kind IN ('discrimination', 'rating')),
  created_by   INTEGER NOT NULL CHECK (created_by >= 0),
  created_s    INTEGER NOT NULL,
  speaker_id   TEXT NOT NULL CHECK (length(speaker_id) BETWEEN 1 AND 64),
  speed        REAL NOT NULL CHECK (speed BETWEEN 0.05 AND 4),
  repetitions  INTEGER NOT NULL CHECK (repetitions BETWEEN 1 AND 10),
  views        TEXT NOT NULL CHECK (json_valid(views) AND json_type(views) = 'array'
                                    AND json_array_length(views) BETWEEN 1 AND 3),
  models       TEXT NOT NULL CHECK (json_valid(models) AND json_type(models) = 'array'
                                    AND json_array_length(models) BETWEEN 1 AND 3)
) STRICT;
CREATE INDEX perception_tests_by_creator ON perception_tests(created_by);

-- An item at its position (0-49): a discrimination pair (a, b: two different tone-numbered texts) or a rating
-- text (a; b NULL) with its reference fixed at creation: 'recording' with the recording's name when the speaker
-- had an imported recording of the text, else 'audio'.
CREATE TABLE perception_items (
  id         INTEGER PRIMARY KEY AUTOINCREMENT,
  test_id    INTEGER NOT NULL REFERENCES perception_tests(id) ON DELETE CASCADE,
  position   INTEGER NOT NULL CHECK (position BETWEEN 0 AND 49),
  a          TEXT NOT NULL CHECK (length(CAST(a AS BLOB)) BETWEEN 1 AND 200),
  b          TEXT CHECK (b IS NULL OR (length(CAST(b AS BLOB)) BETWEEN 1 AND 200 AND b != a)),
  reference  TEXT CHECK (reference IS NULL OR reference IN ('recording', 'audio')),
  recording  TEXT CHECK (recording IS NULL OR length(recording) BETWEEN 1 AND 256),
  UNIQUE (test_id, position),
  UNIQUE (id, test_id),  -- the target of perception_answers' (item_id, test_id) key
  CHECK ((b IS NULL) = (reference IS NOT NULL)),
  CHECK ((reference IS 'recording') = (recording IS NOT NULL))
) STRICT;

-- A pair belongs to a discrimination test, a text with a reference to a rating test.
CREATE TRIGGER perception_items_match_kind BEFORE INSERT ON perception_items
WHEN (SELECT kind FROM perception_tests WHERE id = NEW.test_id) IS NOT
     (CASE WHEN NEW.b IS NULL THEN 'rating' ELSE 'discrimination' END)
BEGIN
  SELECT RAISE(ABORT, 'perception_items: the item does not fit the test''s kind');
END;

-- A rater of a test and the seed of their trial order (a random 63-bit integer drawn when they were added).
CREATE TABLE perception_raters (
  test_id  INTEGER NOT NULL REFERENCES perception_tests(id) ON DELETE CASCADE,
  user_id  INTEGER NOT NULL REFERENCES users(id) ON DELETE RESTRICT,
  seed     INTEGER NOT NULL CHECK (seed >= 0),
  PRIMARY KEY (test_id, user_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX perception_raters_by_user ON perception_raters(user_id, test_id);

CREATE TRIGGER perception_raters_are_staff BEFORE INSERT ON perception_raters
WHEN (SELECT role FROM users WHERE id = NEW.user_id) NOT IN ('rater', 'teacher', 'admin')
  OR (SELECT role FROM users WHERE id = NEW.user_id) IS NULL
BEGIN
  SELECT RAISE(ABORT, 'perception_raters: the user is not of role rater, teacher or admin');
END;

-- One answer of a rater to trial (the index into their sequence), at most one per trial. What the trial showed
-- is stored with it (item, repetition, view, model and, for a pair, the text that played first), so that the
-- answers stand on their own in an export. Discrimination: shown_first, first (the text the rater says came
-- first) and correct (first = shown_first); rating: score 1-5. response_ms: from the end of the last animation.
-- The item is referenced with the answer's test (item_id, test_id), so an answer cannot name another test's item.
CREATE TABLE perception_answers (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  test_id      INTEGER NOT NULL,
  rater_id     INTEGER NOT NULL,
  trial        INTEGER NOT NULL CHECK (trial BETWEEN 0 AND 1999),
  item_id      INTEGER NOT NULL,
  repetition   INTEGER NOT NULL CHECK (repetition BETWEEN 0 AND 9),
  view         TEXT NOT NULL CHECK (view IN ('front', 'side', 'both')),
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
CREATE INDEX perception_answers_by_item ON perception_answers(item_id, test_id);

CREATE TRIGGER perception_answers_no_update BEFORE UPDATE ON perception_answers
BEGIN
  SELECT RAISE(ABORT, 'perception_answers: answers cannot be changed');
END;
