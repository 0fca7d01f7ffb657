-- Where a phoneme's key time t_pk falls in its segment when the speaker synthesizes new text:
-- t_pk = start + key_fraction * (end - start) (docs/synthesis.md). Measured at import as the median over the
-- phone's tokens of (key frame - start) / (end - start); 0.5, the segment's midpoint, for estimated targets.
-- One value per phoneme, repeated on each of its sensor rows.
ALTER TABLE phoneme_targets ADD COLUMN key_fraction REAL NOT NULL DEFAULT 0.5 CHECK (key_fraction BETWEEN 0 AND 1);
