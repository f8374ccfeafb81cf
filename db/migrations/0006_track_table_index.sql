-- The track table of the GUI (widgets/tracks/trackloader.cpp) lists every object track's
-- summary columns. A track row carries its entries and samples BLOBs (8.6 KB a track in a
-- 50k-track project), so scanning the table reads every leaf page of 470 MB; this covering
-- index holds just the listed columns (2 MB for 50k tracks), and the load reads only it.
CREATE INDEX tracks_summary ON tracks(kind, video_id, track_index, start_frame, end_frame,
                                      entry_count, sample_count, hand_sample_count, mean_score);
