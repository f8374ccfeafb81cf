-- Mined tracks: object-of-interaction tracks (TSC/OHC), hand tracks (ACP), ACP frames.

-- A raw (unsplit) track. Object tracks are numbered in completion order per video, as the
-- reference numbers them; `entries` packs the per-entry data (see core/tracks).
CREATE TABLE tracks (
    id                INTEGER PRIMARY KEY,
    video_id          INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
    kind              TEXT NOT NULL CHECK (kind IN ('object', 'hand')),
    track_index       INTEGER NOT NULL,
    side              TEXT CHECK (side IS NULL OR side IN ('l', 'r')),
    start_frame       INTEGER NOT NULL,           -- 0-based HOA index of the first entry
    end_frame         INTEGER NOT NULL,           -- 0-based HOA index of the last entry
    entry_count       INTEGER NOT NULL,
    miss_count        INTEGER NOT NULL DEFAULT 0,
    sample_rate       INTEGER NOT NULL,
    sample_count      INTEGER NOT NULL,
    hand_sample_count INTEGER NOT NULL DEFAULT 0,
    mean_score        REAL,
    entries           BLOB NOT NULL,
    UNIQUE (video_id, kind, track_index)
);
CREATE INDEX tracks_by_video ON tracks(video_id, kind, start_frame);

-- A segment of <= 256 samples of a track with its crop strips (relative to the data folder).
CREATE TABLE track_segments (
    id            INTEGER PRIMARY KEY,
    track_id      INTEGER NOT NULL REFERENCES tracks(id) ON DELETE CASCADE,
    segment_index INTEGER NOT NULL,
    name          TEXT NOT NULL UNIQUE,           -- 'P01_01_01_0_0'
    first_sample  INTEGER NOT NULL,
    sample_count  INTEGER NOT NULL,
    hand_count    INTEGER NOT NULL,
    object_strip  TEXT,
    hand_strip    TEXT,
    samples       BLOB NOT NULL,                  -- packed sampled frames, boxes, hands
    UNIQUE (track_id, segment_index)
);

-- ACP per-frame metadata (reference 2.3): contact hands and objects per frame.
CREATE TABLE acp_frames (
    video_id    INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
    frame_index INTEGER NOT NULL,
    data        BLOB NOT NULL,
    PRIMARY KEY (video_id, frame_index)
) WITHOUT ROWID;

-- Which videos are mined, with which settings, so `mine` can resume per video.
CREATE TABLE mining_runs (
    video_id    INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
    kind        TEXT NOT NULL CHECK (kind IN ('objects', 'hands', 'acp-frames')),
    settings    TEXT NOT NULL DEFAULT '{}',
    summary     TEXT NOT NULL DEFAULT '{}',
    finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (video_id, kind)
) WITHOUT ROWID;
