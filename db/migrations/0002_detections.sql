-- Hand-object detections (EPIC-KITCHENS-100 HOA) and narrations.

-- One row per frame: the frame's serialized protobuf `Detections` message, exactly as in the
-- HOA pickle, so nothing is lost and decoding stays one well-tested code path.
CREATE TABLE detection_frames (
    video_id     INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
    frame_index  INTEGER NOT NULL,                -- 0-based HOA list index (frame number - 1)
    hand_count   INTEGER NOT NULL,
    object_count INTEGER NOT NULL,
    data         BLOB NOT NULL,
    PRIMARY KEY (video_id, frame_index)
) WITHOUT ROWID;

-- Where each video's detections came from, with totals for `project info`.
CREATE TABLE detection_sources (
    video_id     INTEGER PRIMARY KEY REFERENCES videos(id) ON DELETE CASCADE,
    format       TEXT NOT NULL,                   -- 'epic-hoa'
    path         TEXT NOT NULL,
    frame_count  INTEGER NOT NULL,
    hand_count   INTEGER NOT NULL,
    object_count INTEGER NOT NULL,
    imported_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE narrations (
    id           INTEGER PRIMARY KEY,
    video_id     INTEGER NOT NULL REFERENCES videos(id) ON DELETE CASCADE,
    narration_id TEXT NOT NULL UNIQUE,            -- 'P01_11_0'
    start_frame  INTEGER NOT NULL,                -- 1-based EPIC frame numbers
    stop_frame   INTEGER NOT NULL,
    narration    TEXT NOT NULL DEFAULT '',
    verb         TEXT NOT NULL DEFAULT '',
    verb_class   INTEGER,
    noun         TEXT NOT NULL DEFAULT '',
    noun_class   INTEGER,
    all_nouns    TEXT NOT NULL DEFAULT ''
);
CREATE INDEX narrations_by_video ON narrations(video_id, start_frame);
