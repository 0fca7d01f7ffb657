-- Therapy records (server/records, docs/records.md): children and their teachers and consent, error records
-- with the attempt's audio, drills and their items, assignments of drills to children and the plays a child's
-- player logs. The limits mirror server/records/records.hpp. Everything of a child hangs off its row in users
-- by ON DELETE CASCADE, so that deleting that one row erases the child completely (Records::erase_child does
-- it with secure_delete on and then truncates the WAL). Times are Unix seconds, dates 'YYYY-MM-DD' and real:
-- date(julianday(d)) normalizes an impossible day ('2023-02-29' -> '2023-03-01'), so it equals d only for a
-- real one. Ids of the users who acted (recorded_by, created_by, assigned_by) have no foreign key, like the
-- audit log's: 0 is the system, and an id stays when its user goes. Ids are AUTOINCREMENT: the audit log
-- names records by id, so an erased child's ids must never be given to new rows.

-- A child: the pseudonymous side of a user of role child ('child-<id>', which signs in with a child code).
-- The pseudonym is how the clinic calls the child (any script, no legal name); length() counts code points.
-- users has no AUTOINCREMENT, so Records picks a new child's id above every user id the audit log names.
CREATE TABLE children (
  user_id              INTEGER PRIMARY KEY REFERENCES users(id) ON DELETE CASCADE,
  pseudonym            TEXT NOT NULL CHECK (length(pseudonym) BETWEEN 1 AND 64),
  birth_year           INTEGER NOT NULL CHECK (birth_year BETWEEN 2000 AND 2100),
  hearing              TEXT NOT NULL CHECK (hearing IN ('none', 'hearing_aid', 'cochlear_implant', 'bimodal')),
  notes                TEXT NOT NULL DEFAULT '' CHECK (length(notes) <= 4000),
  consent_given_by     TEXT NOT NULL CHECK (consent_given_by IN ('parent', 'guardian')),
  consent_date         TEXT NOT NULL CHECK (date(julianday(consent_date)) IS consent_date),
  consent_recorded_by  INTEGER NOT NULL CHECK (consent_recorded_by >= 0),
  consent_recorded_s   INTEGER NOT NULL,
  created_s            INTEGER NOT NULL
) STRICT;

-- Only a user of role child can be a child (a CHECK cannot look into users).
CREATE TRIGGER children_are_child_users BEFORE INSERT ON children
WHEN (SELECT role FROM users WHERE id = NEW.user_id) IS NOT 'child'
BEGIN
  SELECT RAISE(ABORT, 'children: the user is not of role child');
END;

-- Who teaches which child: a teacher reaches only their own children. Dies with either side.
CREATE TABLE child_teachers (
  child_id         INTEGER NOT NULL REFERENCES children(user_id) ON DELETE CASCADE,
  teacher_user_id  INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
  PRIMARY KEY (child_id, teacher_user_id)
) STRICT, WITHOUT ROWID;
CREATE INDEX child_teachers_by_teacher ON child_teachers(teacher_user_id, child_id);

CREATE TRIGGER child_teachers_are_teachers BEFORE INSERT ON child_teachers
WHEN (SELECT role FROM users WHERE id = NEW.teacher_user_id) IS NOT 'teacher'
BEGIN
  SELECT RAISE(ABORT, 'child_teachers: the user is not of role teacher');
END;

-- An attempt at a target text and what was heard, both tone-numbered by the text front end ('zhi1 shi4',
-- at most 200 bytes). kinds are derived from the two (never given): the error kinds in their fixed order
-- retroflex, initial, final, tone, as a comma list; '' for a correct attempt. note: up to 500 code points.
CREATE TABLE error_records (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  child_id     INTEGER NOT NULL REFERENCES children(user_id) ON DELETE CASCADE,
  target       TEXT NOT NULL CHECK (length(CAST(target AS BLOB)) BETWEEN 1 AND 200),
  produced     TEXT NOT NULL CHECK (length(CAST(produced AS BLOB)) BETWEEN 1 AND 200),
  kinds        TEXT NOT NULL DEFAULT '' CHECK (kinds IN (
                 '', 'retroflex', 'initial', 'final', 'tone',
                 'retroflex,initial', 'retroflex,final', 'retroflex,tone', 'initial,final', 'initial,tone',
                 'final,tone', 'retroflex,initial,final', 'retroflex,initial,tone', 'retroflex,final,tone',
                 'initial,final,tone', 'retroflex,initial,final,tone')),
  date         TEXT NOT NULL CHECK (date(julianday(date)) IS date),
  note         TEXT NOT NULL DEFAULT '' CHECK (length(note) <= 500),
  recorded_by  INTEGER NOT NULL CHECK (recorded_by >= 0),
  created_s    INTEGER NOT NULL
) STRICT;
CREATE INDEX error_records_by_child ON error_records(child_id, date, id);

-- The attempt's audio, a checked WAV (RIFF....WAVE, at most 1,000,000 bytes). A table of its own so that the
-- retention purge deletes audio rows and keeps the records (stored_s is when it was stored).
CREATE TABLE record_audio (
  record_id  INTEGER PRIMARY KEY REFERENCES error_records(id) ON DELETE CASCADE,
  wav        BLOB NOT NULL CHECK (length(wav) BETWEEN 12 AND 1000000 AND substr(wav, 1, 4) = X'52494646'
                                  AND substr(wav, 9, 4) = X'57415645'),
  bytes      INTEGER NOT NULL,
  stored_s   INTEGER NOT NULL,
  CHECK (bytes = length(wav))
) STRICT;
CREATE INDEX record_audio_by_stored ON record_audio(stored_s);

-- A drill: a named list of items a teacher made by hand, took from the library or had proposed from a
-- child's confusable pairs. Its items are in drill_items.
CREATE TABLE drills (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  name        TEXT NOT NULL CHECK (length(name) BETWEEN 1 AND 100),
  source      TEXT NOT NULL CHECK (source IN ('hand', 'library', 'proposed')),
  created_by  INTEGER NOT NULL CHECK (created_by >= 0),
  created_s   INTEGER NOT NULL,
  updated_s   INTEGER NOT NULL
) STRICT;
CREATE INDEX drills_by_creator ON drills(created_by);

-- The items of a drill in order (position 0-99, at most 100): a tone-numbered text, or a pair of texts to
-- compare (pair_with '' for a single text), each repeated 1-20 times.
CREATE TABLE drill_items (
  drill_id     INTEGER NOT NULL REFERENCES drills(id) ON DELETE CASCADE,
  position     INTEGER NOT NULL CHECK (position BETWEEN 0 AND 99),
  text         TEXT NOT NULL CHECK (length(CAST(text AS BLOB)) BETWEEN 1 AND 200),
  pair_with    TEXT NOT NULL DEFAULT '' CHECK (length(CAST(pair_with AS BLOB)) <= 200),
  repetitions  INTEGER NOT NULL DEFAULT 1 CHECK (repetitions BETWEEN 1 AND 20),
  PRIMARY KEY (drill_id, position)
) STRICT, WITHOUT ROWID;

-- A drill given to a child, due on a date. It dies with the child; a drill cannot be deleted while an
-- assignment names it (RESTRICT: the child's progress would lose its items). completed_s 0: not completed.
CREATE TABLE assignments (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  child_id     INTEGER NOT NULL REFERENCES children(user_id) ON DELETE CASCADE,
  drill_id     INTEGER NOT NULL REFERENCES drills(id) ON DELETE RESTRICT,
  due_date     TEXT NOT NULL CHECK (date(julianday(due_date)) IS due_date),
  assigned_by  INTEGER NOT NULL CHECK (assigned_by >= 0),
  assigned_s   INTEGER NOT NULL,
  completed_s  INTEGER NOT NULL DEFAULT 0 CHECK (completed_s >= 0)
) STRICT;
CREATE INDEX assignments_by_child ON assignments(child_id, due_date, id);
CREATE INDEX assignments_by_drill ON assignments(drill_id);

-- What the child's player logged: a play of one item (0-based position) or the completion of the drill
-- (item -1).
CREATE TABLE plays (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  assignment_id  INTEGER NOT NULL REFERENCES assignments(id) ON DELETE CASCADE,
  item           INTEGER NOT NULL CHECK (item BETWEEN -1 AND 99),
  event          TEXT NOT NULL CHECK (event IN ('play', 'complete')),
  at_s           INTEGER NOT NULL,
  CHECK ((event = 'complete') = (item = -1))
) STRICT;
CREATE INDEX plays_by_assignment ON plays(assignment_id, item);
