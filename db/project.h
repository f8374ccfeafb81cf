// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "db/connection.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace hp::core {
class Feedback;
}

namespace hp::db {

/// Counts shown by `handprobe project info` and the GUI status bar.
struct ProjectInfo {
    int schemaVersion = 0;
    std::string name;
    std::int64_t participants = 0;
    std::int64_t videos = 0;
    std::int64_t frames = 0;          ///< sum of the videos' frame counts
    std::int64_t detectionFrames = 0; ///< frames with imported detections
    std::int64_t detections = 0;      ///< hand + object boxes
    std::int64_t objectTracks = 0;
    std::int64_t handTracks = 0;
    std::int64_t trackSegments = 0;
    std::int64_t stateLabels = 0;
    std::int64_t roiFrames = 0;
    std::int64_t roiAnnotations = 0; ///< drawn regions + imported raster layers
    std::int64_t models = 0;
    std::int64_t jobs = 0;
    std::int64_t evalRuns = 0;
};

/// How much of the file Project::open reads to check it.
enum class OpenCheck {
    /// `PRAGMA integrity_check`: every page (about 1.3 s for 500 MB in the page cache, 8-10 s
    /// when it is not). For one-shot commands, which then trust the file throughout.
    Full,
    /// O(schema), a few pages: the header, the file size against the header's page count (a
    /// truncated file), the schema and the metadata readable. Damage in a page these do not
    /// read is found only by Project::verify(): a caller that opens this way (the GUI) runs it
    /// afterwards, off the calling thread, and stops writing when it reports damage.
    Quick,
};

/// A HandProbe project: one SQLite file (`name.handprobe`) plus a data folder beside it
/// (`name.data/`) for strips, checkpoints and caches. Media stay where they are; their paths
/// are stored relative to the project file when they lie below its folder.
///
/// A Project owns one Connection and belongs to one thread; other threads or processes call
/// connect() or open the file themselves.
class Project {
public:
    /// Creates a new, empty project at the latest schema. Refuses an existing file.
    static Project create(const std::filesystem::path& file, std::string_view name = {});

    /// Opens an existing project: checks that it is an SQLite file written by HandProbe and
    /// not shorter than its header says, runs `PRAGMA integrity_check` (OpenCheck::Full only),
    /// and migrates an older schema forward (not when `readOnly`). Throws core::FileError with
    /// one clear line when any check fails.
    /// A read-only file or folder is refused with "is read-only" unless `readOnly`. The line
    /// says "damaged" only when the content is bad (integrity check, SQLITE_CORRUPT/NOTADB, a
    /// truncated file); an I/O error (a full disk creating the -shm file, SQLITE_IOERR_*,
    /// SQLITE_CANTOPEN) says the file "cannot be opened" with SQLite's reason. Slow on a large
    /// file with OpenCheck::Full (the check reads every page: about 1 s for 500 MB, 8-10 s cold);
    /// OpenCheck::Quick reads a few pages whatever the size (milliseconds).
    static Project open(const std::filesystem::path& file, bool readOnly = false,
                        OpenCheck check = OpenCheck::Full);
    /// The full check of an existing project file on a read-only connection of its own:
    /// `PRAGMA integrity_check` (reads every page; see OpenCheck). Throws core::FileError
    /// "project file is damaged (...)" with the first problem when it finds one, or "cannot be
    /// opened" for an I/O error; CanceledError when `feedback` is canceled (polled every few
    /// thousand SQLite VM steps, so within milliseconds). Thread-safe: it touches no Project;
    /// other connections may read and write meanwhile (it checks a consistent snapshot).
    static void verify(const std::filesystem::path& file, core::Feedback& feedback);
    /// Whether this process may write `file` and create its -wal/-shm files beside it.
    static bool isWritable(const std::filesystem::path& file);

    Project(Project&&) noexcept = default;
    Project& operator=(Project&&) noexcept = default;

    Connection& connection() noexcept { return m_connection; }
    /// A new connection to the same file for another thread (no checks, same pragmas).
    Connection connect() const;

    const std::filesystem::path& file() const noexcept { return m_file; }
    std::filesystem::path folder() const { return m_file.parent_path(); }
    /// `<folder>/<stem>.data`, created on first use.
    std::filesystem::path dataDir() const;

    /// The form in which a media path is stored (relative to the project folder if inside).
    std::string storePath(const std::filesystem::path& path) const;
    /// The absolute path of a stored media path.
    std::filesystem::path resolvePath(std::string_view stored) const;

    std::string metaValue(std::string_view key) const;
    void setMetaValue(std::string_view key, std::string_view value);

    ProjectInfo info();

    /// Copies the project to `target` with SQLite's online backup API while the project stays
    /// in use (other connections keep reading and writing; the copy is a consistent snapshot).
    /// The copy is written to a temp file, checked with `integrity_check`, then renamed, so a
    /// failure never leaves a half backup. Refuses an existing `target`. Reports pages copied.
    void backupTo(const std::filesystem::path& target, core::Feedback& feedback);

private:
    Project(Connection connection, std::filesystem::path file);

    Connection m_connection;
    std::filesystem::path m_file;
};

} // namespace hp::db
