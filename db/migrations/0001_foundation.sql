-- Project identity, media and the job/model/metric records every later feature writes.
-- Times are ISO-8601 UTC text. Paths are relative to the project file when inside its folder.

CREATE TABLE schema_migrations (
    version    INTEGER PRIMARY KEY,
    name       TEXT NOT NULL,
    applied_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
) WITHOUT ROWID;

CREATE TABLE participants (
    id   INTEGER PRIMARY KEY,
    code TEXT NOT NULL UNIQUE                     -- 'P01'
);

CREATE TABLE videos (
    id             INTEGER PRIMARY KEY,
    participant_id INTEGER NOT NULL REFERENCES participants(id) ON DELETE CASCADE,
    code           TEXT NOT NULL UNIQUE,          -- 'P01_11'
    path           TEXT NOT NULL,                 -- media file or EPIC frame folder
    source_kind    TEXT NOT NULL CHECK (source_kind IN ('file', 'frames')),
    fps            REAL NOT NULL CHECK (fps > 0),
    frame_count    INTEGER NOT NULL CHECK (frame_count >= 0),
    width          INTEGER NOT NULL CHECK (width > 0),
    height         INTEGER NOT NULL CHECK (height > 0),
    added_at       TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX videos_by_participant ON videos(participant_id);

-- Every engine job (mine, train, embed, infer, eval, import), run from the GUI or the CLI.
CREATE TABLE jobs (
    id            INTEGER PRIMARY KEY,
    kind          TEXT NOT NULL,                  -- 'mine', 'train-states', 'train-acp', ...
    title         TEXT NOT NULL,
    config        TEXT NOT NULL DEFAULT '{}',     -- JSON of the typed engine config
    status        TEXT NOT NULL DEFAULT 'queued'
                  CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'canceled')),
    stage         TEXT NOT NULL DEFAULT '',
    progress      REAL NOT NULL DEFAULT 0,        -- 0..1
    rate          REAL,                           -- items per second
    unit          TEXT,
    eta_seconds   REAL,
    error         TEXT,
    pid           INTEGER,                        -- process running it, for re-attach
    heartbeat_at  TEXT,
    parent_job_id INTEGER REFERENCES jobs(id) ON DELETE SET NULL, -- resumed or cloned from
    created_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    started_at    TEXT,
    finished_at   TEXT
);
CREATE INDEX jobs_by_status ON jobs(status);

CREATE TABLE job_log (
    id      INTEGER PRIMARY KEY,
    job_id  INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
    at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    level   TEXT NOT NULL,
    message TEXT NOT NULL
);
CREATE INDEX job_log_by_job ON job_log(job_id, id);

-- Time series of a job: training loss, learning rate, img/s, validation metrics.
CREATE TABLE job_metrics (
    job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
    series TEXT NOT NULL,                         -- 'loss', 'lr', 'img_per_s', 'val/mAP', ...
    step   INTEGER NOT NULL,
    epoch  REAL,
    value  REAL NOT NULL,
    PRIMARY KEY (job_id, series, step)
) WITHOUT ROWID;

CREATE TABLE models (
    id         INTEGER PRIMARY KEY,
    kind       TEXT NOT NULL,                     -- 'states', 'acp', 'grasp', 'resnet'
    method     TEXT NOT NULL DEFAULT '',          -- 'tsc', 'tsc+ohc', 'simclr', ...
    name       TEXT NOT NULL,
    path       TEXT NOT NULL,
    job_id     INTEGER REFERENCES jobs(id) ON DELETE SET NULL,
    epoch      INTEGER,
    config     TEXT NOT NULL DEFAULT '{}',
    created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

-- Results of the three benchmarks, with the inputs they came from.
CREATE TABLE eval_runs (
    id         INTEGER PRIMARY KEY,
    benchmark  TEXT NOT NULL CHECK (benchmark IN ('roi', 'gao', 'states')),
    split      TEXT NOT NULL,
    model_id   INTEGER REFERENCES models(id) ON DELETE SET NULL,
    job_id     INTEGER REFERENCES jobs(id) ON DELETE SET NULL,
    inputs     TEXT NOT NULL DEFAULT '{}',        -- JSON: prediction folder, GT root, options
    result     TEXT NOT NULL,                     -- JSON as printed by `handprobe eval ... --json`
    created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

-- Named job configurations saved from the launcher.
CREATE TABLE presets (
    id     INTEGER PRIMARY KEY,
    kind   TEXT NOT NULL,
    name   TEXT NOT NULL,
    config TEXT NOT NULL,
    UNIQUE (kind, name)
);
