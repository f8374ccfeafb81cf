// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/project.h"

#include "core/base/feedback.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "db/migrations.h"

#include <sqlite3.h>

#include <cstring>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hp::db {
namespace {

constexpr std::string_view kAppId = "handprobe";

void applyPragmas(Connection& connection)
{
    if (!connection.readOnly())
        connection.exec("PRAGMA journal_mode = WAL");
    // NORMAL in WAL mode never corrupts and loses nothing on a process crash; only an OS
    // crash or power cut can drop the last commits.
    connection.exec("PRAGMA synchronous = NORMAL");
}

std::uint32_t bigEndian(const unsigned char* bytes, int count)
{
    std::uint32_t value = 0;
    for (int i = 0; i < count; ++i)
        value = value << 8 | bytes[i];
    return value;
}

/// The checks of the file's first 100 bytes (SQLite's database header, sqlite.org/fileformat2):
/// the magic string, a valid page size, and a file not shorter than the header's page count
/// says (a truncated copy). The count is SQLite's "in-header database size", trusted only as
/// SQLite does (when the version-valid-for number equals the change counter), and only while
/// no WAL holds commits: a checkpoint cut short may have written page 1 before extending the
/// file, and reopening replays the WAL. With a WAL, SQLite's own short-read error or
/// Project::verify() catches it.
void checkSqliteHeader(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    unsigned char header[100] = {};
    in.read(reinterpret_cast<char*>(header), sizeof header);
    const std::streamsize got = in.gcount();
    if (got < 16 || std::memcmp(header, "SQLite format 3\0", 16) != 0)
        throw core::FileError(file, "not a HandProbe project (not an SQLite database)");
    if (got < std::streamsize(sizeof header))
        throw core::FileError(file, core::str("project file is damaged (truncated: ", got,
                                              " bytes, shorter than SQLite's 100-byte header)"));
    const std::uint32_t rawPageSize = bigEndian(header + 16, 2);
    const std::uint64_t pageSize = rawPageSize == 1 ? 65536 : rawPageSize;
    if (pageSize < 512 || pageSize > 65536 || (pageSize & (pageSize - 1)) != 0)
        throw core::FileError(file, core::str("project file is damaged (invalid page size ",
                                              rawPageSize, " in its header)"));
    const std::uint64_t pages = bigEndian(header + 28, 4);
    const bool countValid = pages > 0 && bigEndian(header + 24, 4) == bigEndian(header + 92, 4);
    std::error_code ec;
    const auto walSize = fs::file_size(file.string() + "-wal", ec);
    if (!countValid || (!ec && walSize > 0))
        return;
    const std::uint64_t size = fs::file_size(file);
    if (size < pages * pageSize)
        throw core::FileError(file, core::str("project file is damaged (truncated: ", size,
                                              " bytes, its header says ", pages, " pages of ",
                                              pageSize, " bytes)"));
}

std::string integrityProblem(Connection& connection)
{
    Statement st = connection.prepare("PRAGMA integrity_check(5)");
    std::string first;
    while (st.step()) {
        const std::string line = st.columnText(0);
        if (line != "ok" && first.empty())
            first = line;
    }
    return first;
}

/// The reason an SQLite error while opening gives: "damaged" only for what says the file's
/// content is bad (SQLITE_CORRUPT, SQLITE_NOTADB, and SQLITE_IOERR_SHORT_READ, which is a file
/// shorter than its own header says: truncated); anything else (a full disk creating the -shm
/// or -wal file, permissions, a lock) is the file that "cannot be opened" now, for that reason.
std::string openFailure(const Error& e)
{
    const int primary = e.code() & 0xff;
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
        return std::string("project file is damaged: ") + e.what();
    if (e.code() == SQLITE_IOERR_SHORT_READ)
        return std::string("project file is damaged (truncated: shorter than its header "
                           "says): ") +
               e.what();
    return std::string("project file cannot be opened: ") + e.what();
}

void throwIfDamaged(const fs::path& file, Connection& connection)
{
    if (const std::string problem = integrityProblem(connection); !problem.empty())
        throw core::FileError(file, "project file is damaged (integrity check: " +
                                        core::printable(problem, 160) + ")");
}

std::int64_t count(Connection& c, const char* sql)
{
    return c.queryInt(sql);
}

} // namespace

Project::Project(Connection connection, fs::path file)
    : m_connection(std::move(connection))
    , m_file(std::move(file))
{
}

Project Project::create(const fs::path& file, std::string_view name)
{
    if (fs::exists(file))
        throw core::FileError(file, "already exists; open it or choose another name");
    const fs::path absolute = fs::absolute(file);
    if (!fs::exists(absolute.parent_path()))
        throw core::FileError(file,
                              "folder " + absolute.parent_path().string() + " does not exist");
    try {
        Connection connection = Connection::open(absolute, Connection::Mode::CreateNew);
        applyPragmas(connection);
        migrate(connection);
        Project project(std::move(connection), absolute);
        project.setMetaValue("app", kAppId);
        project.setMetaValue("name", name.empty() ? absolute.stem().string() : std::string(name));
        return project;
    } catch (const Error& e) {
        std::error_code ec;
        fs::remove(absolute, ec);
        throw core::FileError(file, std::string("cannot create project: ") + e.what());
    }
}

Project Project::open(const fs::path& file, bool readOnly, OpenCheck check)
{
    std::error_code ec;
    if (!fs::exists(file, ec))
        throw core::FileError(file, "no such project file");
    if (fs::is_directory(file, ec))
        throw core::FileError(file, "is a folder, expected a .handprobe project file");
    checkSqliteHeader(file);
    const fs::path absolute = fs::absolute(file);
    // SQLite would quietly fall back to reading, then fail later on its WAL files with "unable
    // to open database file"; say what is wrong instead. The folder must be writable too: the
    // -wal and -shm files live beside the project.
    if (!readOnly && !isWritable(absolute))
        throw core::FileError(file, "is read-only (no write permission on the file or its "
                                    "folder); make it writable, or copy the project elsewhere");
    try {
        Connection connection = Connection::open(absolute, readOnly ? Connection::Mode::ReadOnly
                                                                    : Connection::Mode::ReadWrite);
        if (check == OpenCheck::Full)
            throwIfDamaged(file, connection);
        const bool hasMeta =
            connection.queryInt("SELECT count(*) FROM sqlite_schema WHERE name = 'meta'") > 0;
        if (!hasMeta || connection.queryText("SELECT value FROM meta WHERE key = 'app'") != kAppId)
            throw core::FileError(file, "not a HandProbe project (an SQLite database without "
                                        "HandProbe metadata)");
        applyPragmas(connection);
        if (readOnly) {
            if (schemaVersion(connection) != latestSchemaVersion())
                throw core::FileError(file, core::str("schema version ", schemaVersion(connection),
                                                      " needs migrating to ", latestSchemaVersion(),
                                                      "; open it once for writing"));
        } else {
            migrate(connection);
        }
        return Project(std::move(connection), absolute);
    } catch (const Error& e) {
        throw core::FileError(file, openFailure(e));
    }
}

void Project::verify(const fs::path& file, core::Feedback& feedback)
{
    feedback.setStage("checking " + file.filename().string());
    try {
        Connection connection = Connection::open(file, Connection::Mode::ReadOnly);
        // integrity_check gives no progress of its own; the handler makes it interruptible.
        sqlite3_progress_handler(
            connection.handle(), 10000,
            [](void* context) {
                return static_cast<core::Feedback*>(context)->isCanceled() ? 1 : 0;
            },
            &feedback);
        try {
            throwIfDamaged(file, connection);
        } catch (const Error&) {
            feedback.throwIfCanceled(); // SQLITE_INTERRUPT: canceled, not damaged
            throw;
        }
    } catch (const Error& e) {
        throw core::FileError(file, openFailure(e));
    }
}

bool Project::isWritable(const fs::path& file)
{
    const fs::path absolute = fs::absolute(file);
    return ::access(absolute.c_str(), W_OK) == 0 &&
           ::access(absolute.parent_path().c_str(), W_OK) == 0;
}

Connection Project::connect() const
{
    Connection connection = Connection::open(
        m_file, m_connection.readOnly() ? Connection::Mode::ReadOnly : Connection::Mode::ReadWrite);
    applyPragmas(connection);
    return connection;
}

fs::path Project::dataDir() const
{
    const fs::path dir = folder() / (m_file.stem().string() + ".data");
    fs::create_directories(dir);
    return dir;
}

std::string Project::storePath(const fs::path& path) const
{
    return core::relativeIfInside(path, folder()).generic_string();
}

fs::path Project::resolvePath(std::string_view stored) const
{
    const fs::path p{std::string(stored)};
    return p.is_absolute() ? p : (folder() / p).lexically_normal();
}

std::string Project::metaValue(std::string_view key) const
{
    Statement st =
        const_cast<Connection&>(m_connection).prepare("SELECT value FROM meta WHERE key = ?");
    st.bind(1, key);
    return st.step() ? st.columnText(0) : std::string();
}

void Project::setMetaValue(std::string_view key, std::string_view value)
{
    m_connection
        .prepare("INSERT INTO meta(key, value) VALUES (?, ?) "
                 "ON CONFLICT(key) DO UPDATE SET value = excluded.value")
        .bindAll(key, value)
        .run();
}

ProjectInfo Project::info()
{
    Connection& c = m_connection;
    ProjectInfo i;
    i.schemaVersion = schemaVersion(c);
    i.name = metaValue("name");
    i.participants = count(c, "SELECT count(*) FROM participants");
    i.videos = count(c, "SELECT count(*) FROM videos");
    i.frames = count(c, "SELECT coalesce(sum(frame_count), 0) FROM videos");
    i.detectionFrames = count(c, "SELECT coalesce(sum(frame_count), 0) FROM detection_sources");
    i.detections =
        count(c, "SELECT coalesce(sum(hand_count + object_count), 0) FROM detection_sources");
    i.objectTracks = count(c, "SELECT count(*) FROM tracks WHERE kind = 'object'");
    i.handTracks = count(c, "SELECT count(*) FROM tracks WHERE kind = 'hand'");
    i.trackSegments = count(c, "SELECT count(*) FROM track_segments");
    i.stateLabels = count(c, "SELECT count(*) FROM state_labels");
    i.roiFrames = count(c, "SELECT count(*) FROM roi_frames");
    i.roiAnnotations = count(c, "SELECT (SELECT count(*) FROM roi_regions) + "
                                "(SELECT count(*) FROM roi_rasters)");
    i.models = count(c, "SELECT count(*) FROM models");
    i.jobs = count(c, "SELECT count(*) FROM jobs");
    i.evalRuns = count(c, "SELECT count(*) FROM eval_runs");
    return i;
}

void Project::backupTo(const fs::path& target, core::Feedback& feedback)
{
    if (fs::exists(target))
        throw core::FileError(target, "already exists; choose a new backup file");
    fs::path temp = target;
    temp += ".partial";
    fs::remove(temp);
    feedback.setStage("backing up " + m_file.filename().string());
    {
        Connection destination = Connection::open(temp, Connection::Mode::CreateNew);
        sqlite3_backup* backup =
            sqlite3_backup_init(destination.handle(), "main", m_connection.handle(), "main");
        if (!backup)
            throw core::FileError(target, std::string("cannot start backup: ") +
                                              sqlite3_errmsg(destination.handle()));
        int rc = SQLITE_OK;
        // Small steps with short pauses: writers in other connections get the lock between them.
        while (rc == SQLITE_OK || rc == SQLITE_BUSY || rc == SQLITE_LOCKED) {
            rc = sqlite3_backup_step(backup, 256);
            const int total = sqlite3_backup_pagecount(backup);
            feedback.setProgress(total - sqlite3_backup_remaining(backup), total, "pages");
            if (feedback.isCanceled()) {
                sqlite3_backup_finish(backup);
                fs::remove(temp);
                feedback.throwIfCanceled();
            }
            if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED)
                sqlite3_sleep(20);
        }
        const int finish = sqlite3_backup_finish(backup);
        if (rc != SQLITE_DONE || finish != SQLITE_OK) {
            const std::string why = sqlite3_errstr(rc != SQLITE_DONE ? rc : finish);
            fs::remove(temp);
            throw core::FileError(target, "backup failed: " + why);
        }
        if (const std::string problem = integrityProblem(destination); !problem.empty()) {
            fs::remove(temp);
            throw core::FileError(target, "backup failed its integrity check: " + problem);
        }
    }
    fs::rename(temp, target);
}

} // namespace hp::db
