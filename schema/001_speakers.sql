-- Speakers and their articulatory model: the sensors of the paper's Fig. 1, the phoneme inventory, each
-- speaker's rest (static) positions and per-phoneme target displacements R_p = key - static, in mm.
-- provenance: 'estimate' (engineering estimates such as the default speaker) or 'recording' (imported EMA).

CREATE TABLE sensors (
  role     TEXT PRIMARY KEY,                 -- tongue_tip, upper_lip, nose_bridge ...
  label    TEXT NOT NULL UNIQUE,             -- the paper's label: T1, L2, H1 ...
  kind     TEXT NOT NULL CHECK (kind IN ('articulatory', 'reference')),
  ordinal  INTEGER NOT NULL                  -- row order in pose matrices (articulatory) or references
) STRICT;

CREATE TABLE phonemes (
  id        TEXT PRIMARY KEY,                -- zh, ii, A ...
  ipa       TEXT NOT NULL,
  manner    TEXT NOT NULL CHECK (manner IN ('stop', 'affricate', 'fricative', 'nasal', 'lateral',
                                            'approximant', 'vowel')),
  aspirated INTEGER NOT NULL CHECK (aspirated IN (0, 1)),
  ordinal   INTEGER NOT NULL UNIQUE
) STRICT;

CREATE TABLE speakers (
  id          TEXT PRIMARY KEY CHECK (length(id) BETWEEN 1 AND 64),
  name        TEXT NOT NULL,
  provenance  TEXT NOT NULL CHECK (provenance IN ('estimate', 'recording')),
  sources     TEXT NOT NULL DEFAULT '',
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) STRICT;

CREATE TABLE rest_positions (
  speaker_id  TEXT NOT NULL REFERENCES speakers(id) ON DELETE CASCADE,
  sensor      TEXT NOT NULL REFERENCES sensors(role),
  x_mm REAL NOT NULL, y_mm REAL NOT NULL, z_mm REAL NOT NULL,
  PRIMARY KEY (speaker_id, sensor)
) STRICT;

CREATE TABLE phoneme_targets (
  speaker_id  TEXT NOT NULL REFERENCES speakers(id) ON DELETE CASCADE,
  phoneme     TEXT NOT NULL REFERENCES phonemes(id),
  sensor      TEXT NOT NULL REFERENCES sensors(role),
  dx_mm REAL NOT NULL, dy_mm REAL NOT NULL, dz_mm REAL NOT NULL,
  dominance   REAL NOT NULL CHECK (dominance > 0 AND dominance <= 1),  -- cm amplitude of this sensor
  sx_mm REAL NOT NULL DEFAULT 0, sy_mm REAL NOT NULL DEFAULT 0, sz_mm REAL NOT NULL DEFAULT 0, -- spread
  tokens      INTEGER NOT NULL DEFAULT 0 CHECK (tokens >= 0),
  provenance  TEXT NOT NULL CHECK (provenance IN ('estimate', 'recording')),
  PRIMARY KEY (speaker_id, phoneme, sensor)
) STRICT;
