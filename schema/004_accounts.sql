-- Accounts and access (server/auth, docs/accounts.md): users of four roles, their sessions, failed sign-ins
-- for rate limiting, the short codes children sign in with, and the append-only audit log. Times are Unix
-- seconds (INTEGER) because the expiry rules compare them; secrets are never stored, only their hashes.

-- Staff (admin, teacher, rater) sign in with a password (argon2id, libsodium's crypto_pwhash_str format);
-- children have no password (password_hash NULL) and sign in with a child code. Names are pseudonymous
-- logins ('ms.li', 'child-17'), 1-64 characters of a-z 0-9 . _ -.
CREATE TABLE users (
  id                    INTEGER PRIMARY KEY,
  name                  TEXT NOT NULL UNIQUE
                        CHECK (length(name) BETWEEN 1 AND 64 AND name NOT GLOB '*[^a-z0-9._-]*'),
  role                  TEXT NOT NULL CHECK (role IN ('admin', 'teacher', 'rater', 'child')),
  password_hash         TEXT CHECK (password_hash IS NULL OR length(password_hash) BETWEEN 16 AND 256),
  disabled              INTEGER NOT NULL DEFAULT 0 CHECK (disabled IN (0, 1)),
  must_change_password  INTEGER NOT NULL DEFAULT 0 CHECK (must_change_password IN (0, 1)),
  created_s             INTEGER NOT NULL,
  CHECK ((role = 'child') = (password_hash IS NULL))
) STRICT;

-- A signed-in browser or device. token_hash = hex BLAKE2b-256 of the 256-bit token the client holds in its
-- cookie. idle_expires_s moves with use (never past absolute_expires_s); a session dies with its user.
CREATE TABLE sessions (
  id                  INTEGER PRIMARY KEY,
  token_hash          TEXT NOT NULL UNIQUE CHECK (length(token_hash) = 64),
  user_id             INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
  created_s           INTEGER NOT NULL,
  last_seen_s         INTEGER NOT NULL,
  idle_expires_s      INTEGER NOT NULL,
  absolute_expires_s  INTEGER NOT NULL,
  address             TEXT NOT NULL DEFAULT '' CHECK (length(address) <= 64),  -- where it signed in from
  CHECK (created_s <= last_seen_s AND idle_expires_s <= absolute_expires_s)
) STRICT;
CREATE INDEX sessions_by_user ON sessions(user_id);
CREATE INDEX sessions_by_expiry ON sessions(idle_expires_s);

-- Failed sign-ins within the rate-limit window (older rows are purged). account is the name tried (lower-case,
-- whether or not such a user exists, so that limits do not reveal which names exist); NULL for a wrong child
-- code or a name that cannot exist. No foreign key: unknown names are counted too.
CREATE TABLE login_failures (
  id       INTEGER PRIMARY KEY,
  kind     TEXT NOT NULL CHECK (kind IN ('password', 'child_code')),
  account  TEXT CHECK (account IS NULL OR length(account) BETWEEN 1 AND 64),
  address  TEXT NOT NULL CHECK (length(address) <= 64),
  at_s     INTEGER NOT NULL
) STRICT;
CREATE INDEX login_failures_by_account ON login_failures(account, at_s);
CREATE INDEX login_failures_by_address ON login_failures(address, at_s);

-- Codes a teacher issues so that a child signs in without a password (K7QM-X2PD): code_hash = hex BLAKE2b-256
-- of the normalized code. Reusable on several devices until revoked or expired; they die with the child.
-- issued_by_user_id NULL: issued by the system (command line) or by a user since deleted.
CREATE TABLE child_codes (
  id                 INTEGER PRIMARY KEY,
  code_hash          TEXT NOT NULL UNIQUE CHECK (length(code_hash) = 64),
  child_user_id      INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
  issued_by_user_id  INTEGER REFERENCES users(id) ON DELETE SET NULL,
  created_s          INTEGER NOT NULL,
  expires_s          INTEGER NOT NULL CHECK (expires_s > created_s)
) STRICT;
CREATE INDEX child_codes_by_child ON child_codes(child_user_id);
CREATE INDEX child_codes_by_issuer ON child_codes(issued_by_user_id);

-- Who did what to which object, when: ids only, never content (no child's name, no text, no audio).
-- actor_user_id 0 is the system or the command line. No foreign keys: the log outlives the users and
-- records it names (an erased child's id stays, its data does not). Append-only, enforced below.
CREATE TABLE audit_log (
  id             INTEGER PRIMARY KEY,
  at_s           INTEGER NOT NULL,
  actor_user_id  INTEGER NOT NULL CHECK (actor_user_id >= 0),
  action         TEXT NOT NULL CHECK (length(action) BETWEEN 1 AND 32 AND action NOT GLOB '*[^a-z_]*'),
  object_kind    TEXT NOT NULL CHECK (length(object_kind) BETWEEN 1 AND 32 AND object_kind NOT GLOB '*[^a-z_]*'),
  object_id      INTEGER NOT NULL,
  address        TEXT NOT NULL DEFAULT '' CHECK (length(address) <= 64)
) STRICT;
CREATE INDEX audit_log_by_object ON audit_log(object_kind, object_id);
CREATE INDEX audit_log_by_actor ON audit_log(actor_user_id);

CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: rows cannot be changed');
END;
CREATE TRIGGER audit_log_no_delete BEFORE DELETE ON audit_log
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: rows cannot be deleted');
END;
-- INSERT OR REPLACE deletes the row it replaces without firing the delete trigger (recursive_triggers is off):
-- an insert may not reuse an existing id.
CREATE TRIGGER audit_log_no_replace BEFORE INSERT ON audit_log
WHEN EXISTS (SELECT 1 FROM audit_log WHERE id = NEW.id)
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: rows cannot be replaced');
END;
