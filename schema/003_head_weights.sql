-- Cached DFFD weights (server/deform): the sparse Sibson weight matrix W of one part of a head, computed once
-- in the rest pose. key = hash of the part's rest vertices, its control points and the layout version, so a
-- changed mesh or control layout never reuses stale weights. weights: little-endian int32 rows, cols, nnz,
-- then rows+1 int32 row starts, nnz int32 columns, nnz float64 values (compressed row storage).
CREATE TABLE head_weights (
  key          TEXT PRIMARY KEY CHECK (length(key) = 16),
  part         TEXT NOT NULL,
  rows         INTEGER NOT NULL CHECK (rows >= 0),
  cols         INTEGER NOT NULL CHECK (cols >= 0),
  sibson       INTEGER NOT NULL CHECK (sibson >= 0),       -- vertices with CGAL's Sibson coordinates
  barycentric  INTEGER NOT NULL CHECK (barycentric >= 0),  -- fell back to their tetrahedron's barycentric ones
  nearest      INTEGER NOT NULL CHECK (nearest >= 0),      -- fell back to the nearest control
  weights      BLOB NOT NULL,
  created_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) STRICT;
