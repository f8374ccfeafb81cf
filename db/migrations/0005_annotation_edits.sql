-- Annotation editing (docs/annotation.md): the label schema seeded from EPIC-STATES, stable
-- ids and a version history for merging copies of a project, track keys for propagation, and
-- erasing brush strokes.

-- A crop's track (an imported crop name without its last "_<n>", or a mined segment name) and
-- its place in it, so labels can be propagated to neighbouring crops.
ALTER TABLE state_crops ADD COLUMN track_key TEXT NOT NULL DEFAULT '';
UPDATE state_crops
   SET track_key = substr(file, 1, length(rtrim(file, '0123456789.jpgJPG')) - 1),
       sample_index = CAST(substr(file, length(rtrim(file, '0123456789.jpgJPG')) + 1) AS INTEGER)
 WHERE segment_id IS NULL AND file GLOB '*_[0-9]*.jpg';
CREATE INDEX state_crops_by_track ON state_crops(track_key, sample_index);
CREATE INDEX state_crops_by_category ON state_crops(category, participant, split);

-- Every label and region gets a random id that survives copying the project file.
ALTER TABLE state_labels ADD COLUMN uid TEXT;
UPDATE state_labels SET uid = lower(hex(randomblob(16)));
CREATE UNIQUE INDEX state_labels_by_uid ON state_labels(uid);
CREATE TRIGGER state_labels_uid AFTER INSERT ON state_labels WHEN NEW.uid IS NULL
BEGIN
    UPDATE state_labels SET uid = lower(hex(randomblob(16))) WHERE id = NEW.id;
END;

ALTER TABLE roi_regions ADD COLUMN uid TEXT;
ALTER TABLE roi_regions ADD COLUMN erase INTEGER NOT NULL DEFAULT 0 CHECK (erase IN (0, 1));
UPDATE roi_regions SET uid = lower(hex(randomblob(16)));
CREATE UNIQUE INDEX roi_regions_by_uid ON roi_regions(uid);
CREATE TRIGGER roi_regions_uid AFTER INSERT ON roi_regions WHEN NEW.uid IS NULL
BEGIN
    UPDATE roi_regions SET uid = lower(hex(randomblob(16))) WHERE id = NEW.id;
END;

-- Every version a label or region had before it was changed or deleted, as the JSON array
-- `content` that `handprobe merge` compares: a copy whose current version is in the other
-- copy's history was superseded there, not edited in parallel.
CREATE TABLE annotation_history (
    kind        TEXT NOT NULL CHECK (kind IN ('label', 'region')),
    uid         TEXT NOT NULL,
    content     TEXT NOT NULL,
    deleted     INTEGER NOT NULL DEFAULT 0,
    replaced_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX annotation_history_by_uid ON annotation_history(kind, uid);

CREATE TRIGGER state_labels_history_update AFTER UPDATE ON state_labels
WHEN OLD.uid IS NOT NULL AND OLD.uid = NEW.uid
     AND json_array(OLD.states, OLD.annotator, OLD.labelled_at, OLD.review_status,
                    OLD.review_comment, OLD.reviewer, OLD.reviewed_at)
         IS NOT json_array(NEW.states, NEW.annotator, NEW.labelled_at, NEW.review_status,
                           NEW.review_comment, NEW.reviewer, NEW.reviewed_at)
BEGIN
    INSERT INTO annotation_history(kind, uid, content)
    VALUES ('label', OLD.uid, json_array(OLD.states, OLD.annotator, OLD.labelled_at,
                                         OLD.review_status, OLD.review_comment, OLD.reviewer,
                                         OLD.reviewed_at));
END;
CREATE TRIGGER state_labels_history_delete AFTER DELETE ON state_labels WHEN OLD.uid IS NOT NULL
BEGIN
    INSERT INTO annotation_history(kind, uid, content, deleted)
    VALUES ('label', OLD.uid, json_array(OLD.states, OLD.annotator, OLD.labelled_at,
                                         OLD.review_status, OLD.review_comment, OLD.reviewer,
                                         OLD.reviewed_at), 1);
END;
CREATE TRIGGER roi_regions_history_update AFTER UPDATE ON roi_regions
WHEN OLD.uid IS NOT NULL AND OLD.uid = NEW.uid
     AND json_array(OLD.shape, OLD.category, OLD.action, OLD.width, OLD.erase, OLD.geometry)
         IS NOT json_array(NEW.shape, NEW.category, NEW.action, NEW.width, NEW.erase,
                           NEW.geometry)
BEGIN
    INSERT INTO annotation_history(kind, uid, content)
    VALUES ('region', OLD.uid, json_array(OLD.shape, OLD.category, OLD.action, OLD.width,
                                          OLD.erase, OLD.geometry));
END;
CREATE TRIGGER roi_regions_history_delete AFTER DELETE ON roi_regions WHEN OLD.uid IS NOT NULL
BEGIN
    INSERT INTO annotation_history(kind, uid, content, deleted)
    VALUES ('region', OLD.uid, json_array(OLD.shape, OLD.category, OLD.action, OLD.width,
                                          OLD.erase, OLD.geometry), 1);
END;

-- The EPIC-STATES label schema (reference §4.1, "applicable states per object"), with one
-- key per state; category '*' applies to categories that have no rows of their own.
INSERT INTO state_schema(category, state, shortcut, position)
WITH states(state, grp, shortcut, position) AS (VALUES
        ('open', 'oc', 'O', 0), ('close', 'oc', 'C', 1),
        ('inhand', 'hand', 'I', 2), ('outofhand', 'hand', 'T', 3),
        ('raw', 'raw', 'R', 4), ('cooked', 'cooked', 'K', 5),
        ('whole', 'wc', 'W', 6), ('cut', 'wc', 'X', 7),
        ('peeled', 'pu', 'P', 8), ('unpeeled', 'pu', 'E', 9),
        ('ambiguous', 'any', 'A', 10)),
    applies(category, grp) AS (VALUES
        ('cupboard', 'oc'), ('drawer', 'oc'), ('fridge', 'oc'), ('microwave/oven', 'oc'),
        ('bottle', 'oc'), ('bottle', 'hand'), ('jar', 'oc'), ('jar', 'hand'),
        ('fork', 'hand'), ('knife', 'hand'), ('spoon', 'hand'),
        ('egg', 'hand'), ('egg', 'raw'), ('egg', 'cooked'),
        ('carrot', 'hand'), ('carrot', 'raw'), ('carrot', 'wc'),
        ('onion', 'hand'), ('onion', 'raw'), ('onion', 'cooked'), ('onion', 'wc'),
        ('onion', 'pu'),
        ('potato', 'hand'), ('potato', 'raw'), ('potato', 'cooked'), ('potato', 'wc'),
        ('potato', 'pu'),
        ('*', 'oc'), ('*', 'hand'), ('*', 'raw'), ('*', 'cooked'), ('*', 'wc'), ('*', 'pu')),
    categories(category) AS (SELECT DISTINCT category FROM applies)
SELECT a.category, s.state, s.shortcut, s.position FROM applies a JOIN states s USING (grp)
UNION ALL
SELECT c.category, s.state, s.shortcut, s.position FROM categories c JOIN states s
 WHERE s.grp = 'any';
