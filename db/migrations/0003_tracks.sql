-- Mined tracks: object-of-interaction tracks (TSC/OHC), hand tracks (ACP), ACP frames.
-- The packed BLOB formats are core/tracks/trackcodec.h; docs/tracks.md describes them.

-- A raw (unsplit) track. Object tracks are numbered in completion order per video, as the
-- reference numbers them; hand tracks left first, then right, in frame order.
CREATE TABLE tracks (
    id                INTEGER PRIMARY KEY,
    video_id          INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
    kind              TEXT NOT NULL CHECK (kind IN ('object', 'hand')),
    track_index       INTEGER NOT NULL,
    side              TEXT CHECK (side IS NULL OR side IN ('l', 'r')), -- hand tracks
    start_frame       INTEGER NOT NULL,           -- 0-based HOA index of the first frame
    end_frame         INTEGER NOT NULL,           -- 0-based HOA index of the last frame
    entry_count       INTEGER NOT NULL,           -- matched frames (object), run frames (hand)
    miss_count        INTEGER NOT NULL DEFAULT 0, -- the reference's `buffer` (object)
    sample_rate       INTEGER NOT NULL,
    sample_count      INTEGER NOT NULL,
    hand_sample_count INTEGER NOT NULL DEFAULT 0, -- samples with a hand (object)
    mean_score        REAL,                       -- mean object (or smoothed hand) score
    entries           BLOB NOT NULL,              -- object: [frame, object] pairs + last box;
                                                  -- hand: per-frame smoothed box and score
    samples           BLOB NOT NULL,              -- object: every sample (boxes, hand)
    UNIQUE (video_id, kind, track_index)
);
CREATE INDEX tracks_by_video ON tracks(video_id, kind, start_frame);

-- A strip of a track: object tracks are cut into segments of <= 256 samples (a short tail is
-- dropped, reference 2.1), hand tracks into pieces of <= 256 samples. Strip paths are
-- relative to the project's data folder; NULL when not rendered.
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
    strip_dir   TEXT,                            -- this run's strips, relative to the data folder
    finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (video_id, kind)
) WITHOUT ROWID;
