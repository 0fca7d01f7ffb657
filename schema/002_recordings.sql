-- Imported EMA recordings and the phone sets of imported speakers.
--
-- A speaker imported from English data has English phone ids (ARPAbet AH0, MOCHA @ ...), which are not in
-- the Mandarin `phonemes` table that 001's phoneme_targets references. Migrations are forward-only, so
-- phoneme_targets is rebuilt here with the same columns but without that reference; its phone set is a
-- property of the speaker (speakers.phone_set). Mandarin speakers keep using the inventory's ids.

CREATE TABLE phoneme_targets_002 (
  speaker_id  TEXT NOT NULL REFERENCES speakers(id) ON DELETE CASCADE,
  phoneme     TEXT NOT NULL CHECK (length(phoneme) BETWEEN 1 AND 32),
  sensor      TEXT NOT NULL REFERENCES sensors(role),
  dx_mm REAL NOT NULL, dy_mm REAL NOT NULL, dz_mm REAL NOT NULL,
  dominance   REAL NOT NULL CHECK (dominance > 0 AND dominance <= 1),
  sx_mm REAL NOT NULL DEFAULT 0, sy_mm REAL NOT NULL DEFAULT 0, sz_mm REAL NOT NULL DEFAULT 0,
  tokens      INTEGER NOT NULL DEFAULT 0 CHECK (tokens >= 0),
  provenance  TEXT NOT NULL CHECK (provenance IN ('estimate', 'recording')),
  PRIMARY KEY (speaker_id, phoneme, sensor)
) STRICT;
INSERT INTO phoneme_targets_002 SELECT speaker_id, phoneme, sensor, dx_mm, dy_mm, dz_mm, dominance, sx_mm, sy_mm, sz_mm,
  tokens, provenance FROM phoneme_targets;
DROP TABLE phoneme_targets;
ALTER TABLE phoneme_targets_002 RENAME TO phoneme_targets;

-- 'mandarin' (text::phoneme_inventory ids) or the label set an imported speaker's targets are keyed by.
ALTER TABLE speakers ADD COLUMN phone_set TEXT NOT NULL DEFAULT 'mandarin' CHECK (length(phone_set) BETWEEN 1 AND 64);

-- One utterance: head-corrected positions of its recorded sensors, its labels, its static frame.
CREATE TABLE recordings (
  id              INTEGER PRIMARY KEY,
  speaker_id      TEXT NOT NULL REFERENCES speakers(id) ON DELETE CASCADE,
  name            TEXT NOT NULL CHECK (length(name) BETWEEN 1 AND 256),   -- utterance id, e.g. fsew0_001
  source          TEXT NOT NULL,                                          -- the file it was imported from
  manifest        TEXT NOT NULL DEFAULT '',                               -- the session manifest's description
  sample_rate_hz  REAL NOT NULL CHECK (sample_rate_hz > 0),
  t0_s            REAL NOT NULL,                  -- time of frame 0 on the labels' clock; frame i at t0 + i/rate
  frame_count     INTEGER NOT NULL CHECK (frame_count > 0),
  static_start_s  REAL NOT NULL,
  static_end_s    REAL NOT NULL,
  imported_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (speaker_id, name)
) STRICT;

-- The sensors a recording has, with its static (rest) frame; sensors it lacks have no row.
CREATE TABLE recording_sensors (
  recording_id INTEGER NOT NULL REFERENCES recordings(id) ON DELETE CASCADE,
  sensor       TEXT NOT NULL REFERENCES sensors(role),
  static_x_mm REAL NOT NULL, static_y_mm REAL NOT NULL, static_z_mm REAL NOT NULL,
  PRIMARY KEY (recording_id, sensor)
) STRICT;

-- Head-frame positions (mm; x anterior, y left, z up) per frame and recorded sensor.
CREATE TABLE recording_frames (
  recording_id INTEGER NOT NULL,
  frame        INTEGER NOT NULL CHECK (frame >= 0),
  sensor       TEXT NOT NULL,
  x_mm REAL NOT NULL, y_mm REAL NOT NULL, z_mm REAL NOT NULL,
  PRIMARY KEY (recording_id, frame, sensor),
  FOREIGN KEY (recording_id, sensor) REFERENCES recording_sensors(recording_id, sensor) ON DELETE CASCADE
) STRICT, WITHOUT ROWID;

-- Label tiers ('phones', 'words'), as the label file has them; key_s is the key frame's time of a speech
-- segment (NULL for silences and for segments after the data end).
CREATE TABLE recording_labels (
  recording_id INTEGER NOT NULL REFERENCES recordings(id) ON DELETE CASCADE,
  tier         TEXT NOT NULL CHECK (tier IN ('phones', 'words')),
  ordinal      INTEGER NOT NULL,
  label        TEXT NOT NULL,
  start_s      REAL NOT NULL,
  end_s        REAL NOT NULL CHECK (end_s >= start_s),
  key_s        REAL,
  PRIMARY KEY (recording_id, tier, ordinal)
) STRICT;
