-- A child's spoken attempts (record and compare, docs/records.md): after watching a drill item the child's device
-- records the child saying it and uploads the WAV (checked by records::check_attempt_wav: a real WAV of
-- 0.2-10 s, at most 1,000,000 bytes). Each is the child's: it dies with the child (ON DELETE CASCADE from
-- children, so erasure takes it). The assignment and item it was made for stay as it was said: text is the
-- item's text, tone-numbered, copied so that it still reads right after the drill changes or the assignment is
-- withdrawn (assignment_id then NULL). record_id names the error record a teacher made of it (its audio is a
-- copy of this one's), NULL until then or once that record is deleted. The retention purge deletes attempts
-- stored more than the audio retention ago, as it deletes records' audio.
CREATE TABLE attempts (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  child_id       INTEGER NOT NULL REFERENCES children(user_id) ON DELETE CASCADE,
  assignment_id  INTEGER REFERENCES assignments(id) ON DELETE SET NULL,
  item           INTEGER NOT NULL CHECK (item BETWEEN 0 AND 99),
  text           TEXT NOT NULL CHECK (length(CAST(text AS BLOB)) BETWEEN 1 AND 200),
  wav            BLOB NOT NULL CHECK (length(wav) BETWEEN 12 AND 1000000 AND substr(wav, 1, 4) = X'52494646'
                                      AND substr(wav, 9, 4) = X'57415645'),
  bytes          INTEGER NOT NULL,
  duration_ms    INTEGER NOT NULL CHECK (duration_ms BETWEEN 200 AND 10000),
  created_s      INTEGER NOT NULL,
  record_id      INTEGER REFERENCES error_records(id) ON DELETE SET NULL,
  CHECK (bytes = length(wav))
) STRICT;
CREATE INDEX attempts_by_child ON attempts(child_id, id);
CREATE INDEX attempts_by_created ON attempts(created_s);
CREATE INDEX attempts_by_assignment ON attempts(assignment_id);
CREATE INDEX attempts_by_record ON attempts(record_id);
