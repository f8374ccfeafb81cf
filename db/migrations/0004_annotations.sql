-- EPIC-STATES labels and EPIC-ROI regions.

-- Which states apply to which object category, and the key that sets each (editable).
CREATE TABLE state_schema (
    category TEXT NOT NULL,                       -- 'drawer', 'microwave/oven', ...
    state    TEXT NOT NULL,                       -- 'open', 'close', ..., 'ambiguous'
    shortcut TEXT NOT NULL DEFAULT '',
    position INTEGER NOT NULL DEFAULT 0,
    PRIMARY KEY (category, state)
) WITHOUT ROWID;

-- An object crop to label: from a mined track, an EPIC-STATES box, or a box drawn on a frame.
CREATE TABLE state_crops (
    id              INTEGER PRIMARY KEY,
    file            TEXT NOT NULL UNIQUE,         -- EPIC-STATES crop file name
    category        TEXT NOT NULL,
    participant     TEXT NOT NULL DEFAULT '',
    video_code      TEXT NOT NULL DEFAULT '',
    frame_number    INTEGER,
    split           TEXT NOT NULL DEFAULT '',
    segment_id      INTEGER REFERENCES track_segments(id) ON DELETE SET NULL,
    sample_index    INTEGER,
    box_l INTEGER, box_t INTEGER, box_r INTEGER, box_b INTEGER, -- crop box, full-res pixels
    source          TEXT NOT NULL DEFAULT '{}'    -- JSON: the original epic-states.json entry
);

-- One label row (the CSV may hold a file twice with different labels: both rows are kept).
CREATE TABLE state_labels (
    id             INTEGER PRIMARY KEY,
    crop_id        INTEGER NOT NULL REFERENCES state_crops(id) ON DELETE CASCADE,
    states         TEXT NOT NULL,                 -- comma-separated set
    source_row     INTEGER,                       -- row index in an imported CSV
    annotator      TEXT NOT NULL DEFAULT '',
    labelled_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    review_status  TEXT NOT NULL DEFAULT 'pending'
                   CHECK (review_status IN ('pending', 'accepted', 'rejected')),
    review_comment TEXT NOT NULL DEFAULT '',
    reviewer       TEXT NOT NULL DEFAULT '',
    reviewed_at    TEXT
);
CREATE INDEX state_labels_by_crop ON state_labels(crop_id);

-- A full-resolution frame with EPIC-ROI annotations.
CREATE TABLE roi_frames (
    id           INTEGER PRIMARY KEY,
    name         TEXT NOT NULL UNIQUE,            -- 'P01_11_frame_0000003280'
    video_code   TEXT NOT NULL,
    frame_number INTEGER NOT NULL,
    width        INTEGER NOT NULL,
    height       INTEGER NOT NULL,
    image_path   TEXT,
    split        TEXT NOT NULL DEFAULT ''
);

-- A drawn region: polygon, polyline with width, brush stroke, or hand/arm ignore region.
CREATE TABLE roi_regions (
    id         INTEGER PRIMARY KEY,
    frame_id   INTEGER NOT NULL REFERENCES roi_frames(id) ON DELETE CASCADE,
    shape      TEXT NOT NULL CHECK (shape IN ('polygon', 'polyline', 'brush', 'hand')),
    category   INTEGER NOT NULL DEFAULT 0 CHECK (category BETWEEN 0 AND 4), -- 0 = hand/ignore
    action     TEXT NOT NULL DEFAULT '',          -- take, open, close, press, dry, turn, peel
    width      REAL NOT NULL DEFAULT 25,          -- polyline strip width in pixels
    geometry   TEXT NOT NULL,                     -- JSON list of [x, y] vertices
    created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    updated_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX roi_regions_by_frame ON roi_regions(frame_id);

-- Imported ground-truth masks kept as raster layers (PNG bytes), per category and slack.
CREATE TABLE roi_rasters (
    frame_id INTEGER NOT NULL REFERENCES roi_frames(id) ON DELETE CASCADE,
    category TEXT NOT NULL CHECK (category IN ('1', '2', '3', '4', '1234')),
    slack    INTEGER NOT NULL CHECK (slack IN (0, 20)),
    png      BLOB NOT NULL,
    PRIMARY KEY (frame_id, category, slack)
) WITHOUT ROWID;
