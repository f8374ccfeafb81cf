// SPDX-License-Identifier: GPL-3.0-or-later
#include "db/connection.h"

#include "core/base/text.h"

#include <sqlite3.h>

#include <unistd.h>

#include <cctype>
#include <chrono>
#include <thread>
#include <utility>

namespace hp::db {
namespace {

constexpr int kBusyTimeoutMs = 10000;

/// SQLite's message, and for faults of the file itself (disk full, read-only, I/O error) the
/// file and what it means, so the user learns which project and what to do about it.
std::string describe(sqlite3* db, int code, const char* message)
{
    std::string text = message ? message : sqlite3_errstr(code);
    const char* advice = nullptr;
    switch (code & 0xff) {
    case SQLITE_FULL:
        advice = "the disk is full (or a file size limit was hit); the failed change was not "
                 "written, free space and retry";
        break;
    case SQLITE_READONLY:
    case SQLITE_PERM:
        advice = "the project file or its folder is read-only; nothing was written";
        break;
    case SQLITE_IOERR:
        // A short write (ENOSPC on some file systems, EFBIG past a size limit) is IOERR_WRITE.
        advice = code == SQLITE_IOERR_WRITE
                     ? "writing failed (the disk may be full, or a file size limit was hit); the "
                       "failed change was not written, free space and retry"
                     : "the operating system reported an I/O error; the failed change was not "
                       "written";
        break;
    default:
        return text;
    }
    const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
    return (file && *file ? std::string(file) + ": " : std::string()) + advice + " (" + text + ")";
}

/// `path` as an SQLite file: URI (RFC 3986 percent-encoding of everything but unreserved
/// characters and '/').
std::string fileUri(const std::filesystem::path& path)
{
    std::string uri = "file:";
    for (const unsigned char c : path.string()) {
        if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
            uri += char(c);
        } else {
            constexpr char kHex[] = "0123456789ABCDEF";
            uri += '%';
            uri += kHex[c >> 4];
            uri += kHex[c & 15];
        }
    }
    return uri;
}

[[noreturn]] void fail(sqlite3* db, int code, std::string_view sql)
{
    throw Error(code, describe(db, code, db ? sqlite3_errmsg(db) : nullptr), std::string(sql));
}

} // namespace

Error::Error(int code, std::string message, std::string sql)
    : core::Error(sql.empty() ? message : message + " (in: " + core::printable(sql, 120) + ")")
    , m_code(code)
{
}

bool Error::isBusy() const noexcept
{
    const int primary = m_code & 0xff;
    return primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
}

// ---- Statement ------------------------------------------------------------------------------

Statement::Statement(sqlite3* db, std::string_view sql)
    : m_sql(sql)
{
    const int rc = sqlite3_prepare_v2(db, sql.data(), int(sql.size()), &m_stmt, nullptr);
    if (rc != SQLITE_OK)
        fail(db, rc, sql);
}

Statement::Statement(Statement&& other) noexcept
    : m_stmt(std::exchange(other.m_stmt, nullptr))
    , m_sql(std::move(other.m_sql))
{
}

Statement& Statement::operator=(Statement&& other) noexcept
{
    if (this != &other) {
        sqlite3_finalize(m_stmt);
        m_stmt = std::exchange(other.m_stmt, nullptr);
        m_sql = std::move(other.m_sql);
    }
    return *this;
}

Statement::~Statement()
{
    sqlite3_finalize(m_stmt);
}

#define HP_CHECK_BIND(expr)                                                                        \
    do {                                                                                           \
        const int rc_ = (expr);                                                                    \
        if (rc_ != SQLITE_OK)                                                                      \
            fail(sqlite3_db_handle(m_stmt), rc_, m_sql);                                           \
    } while (0)

Statement& Statement::bind(int index, std::int64_t value)
{
    HP_CHECK_BIND(sqlite3_bind_int64(m_stmt, index, value));
    return *this;
}

Statement& Statement::bind(int index, double value)
{
    HP_CHECK_BIND(sqlite3_bind_double(m_stmt, index, value));
    return *this;
}

Statement& Statement::bind(int index, std::string_view text)
{
    // A default string_view has a null data(), which SQLite would store as NULL, not ''.
    HP_CHECK_BIND(sqlite3_bind_text64(m_stmt, index, text.data() ? text.data() : "", text.size(),
                                      SQLITE_TRANSIENT, SQLITE_UTF8));
    return *this;
}

Statement& Statement::bind(int index, Blob blob)
{
    // Likewise an empty span: a zero-length blob, not NULL.
    HP_CHECK_BIND(blob.bytes.data() ? sqlite3_bind_blob64(m_stmt, index, blob.bytes.data(),
                                                          blob.bytes.size(), SQLITE_TRANSIENT)
                                    : sqlite3_bind_zeroblob(m_stmt, index, 0));
    return *this;
}

Statement& Statement::bind(int index, std::nullptr_t)
{
    HP_CHECK_BIND(sqlite3_bind_null(m_stmt, index));
    return *this;
}

#undef HP_CHECK_BIND

bool Statement::step()
{
    const int rc = sqlite3_step(m_stmt);
    if (rc == SQLITE_ROW)
        return true;
    if (rc == SQLITE_DONE)
        return false;
    sqlite3* db = sqlite3_db_handle(m_stmt);
    sqlite3_reset(m_stmt);
    fail(db, rc, m_sql);
}

void Statement::run()
{
    while (step()) {
    }
    reset();
}

void Statement::reset()
{
    sqlite3_reset(m_stmt);
    sqlite3_clear_bindings(m_stmt);
}

bool Statement::isNull(int column) const
{
    return sqlite3_column_type(m_stmt, column) == SQLITE_NULL;
}

std::int64_t Statement::columnInt(int column) const
{
    return sqlite3_column_int64(m_stmt, column);
}

double Statement::columnDouble(int column) const
{
    return sqlite3_column_double(m_stmt, column);
}

std::string Statement::columnText(int column) const
{
    const auto* text = sqlite3_column_text(m_stmt, column);
    const int size = sqlite3_column_bytes(m_stmt, column);
    return text ? std::string(reinterpret_cast<const char*>(text), std::size_t(size))
                : std::string();
}

std::span<const std::byte> Statement::columnBlob(int column) const
{
    const void* data = sqlite3_column_blob(m_stmt, column);
    const int size = sqlite3_column_bytes(m_stmt, column);
    return {static_cast<const std::byte*>(data), data ? std::size_t(size) : 0};
}

std::optional<std::int64_t> Statement::columnOptionalInt(int column) const
{
    if (isNull(column))
        return std::nullopt;
    return columnInt(column);
}

std::optional<double> Statement::columnOptionalDouble(int column) const
{
    if (isNull(column))
        return std::nullopt;
    return columnDouble(column);
}

// ---- Connection -----------------------------------------------------------------------------

Connection Connection::open(const std::filesystem::path& path, Mode mode)
{
    int flags = SQLITE_OPEN_NOMUTEX;
    switch (mode) {
    case Mode::ReadOnly:
        flags |= SQLITE_OPEN_READONLY;
        break;
    case Mode::ReadWrite:
        flags |= SQLITE_OPEN_READWRITE;
        break;
    case Mode::CreateNew:
        if (std::filesystem::exists(path))
            throw Error(SQLITE_CANTOPEN, path.string() + ": file already exists");
        flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
        break;
    }
    // Read-only media (a write-protected file or folder) cannot hold the -shm file that WAL
    // readers need; open them as immutable instead: no locks, no WAL, nobody can write there.
    std::string name = path.string();
    if (mode == Mode::ReadOnly &&
        (::access(path.c_str(), W_OK) != 0 || ::access(path.parent_path().c_str(), W_OK) != 0)) {
        name = fileUri(std::filesystem::absolute(path)) + "?immutable=1";
        flags |= SQLITE_OPEN_URI;
    }
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(name.c_str(), &db, flags, nullptr);
    if (rc != SQLITE_OK) {
        const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
        sqlite3_close(db);
        throw Error(rc, path.string() + ": " + msg);
    }
    sqlite3_extended_result_codes(db, 1);
    sqlite3_busy_timeout(db, kBusyTimeoutMs);
    Connection connection(db, path, mode == Mode::ReadOnly);
    connection.exec("PRAGMA foreign_keys = ON");
    return connection;
}

Connection::Connection(sqlite3* db, std::filesystem::path path, bool readOnly)
    : m_db(db)
    , m_path(std::move(path))
    , m_readOnly(readOnly)
{
}

Connection::Connection(Connection&& other) noexcept
    : m_db(std::exchange(other.m_db, nullptr))
    , m_path(std::move(other.m_path))
    , m_readOnly(other.m_readOnly)
{
}

Connection& Connection::operator=(Connection&& other) noexcept
{
    if (this != &other) {
        sqlite3_close_v2(m_db);
        m_db = std::exchange(other.m_db, nullptr);
        m_path = std::move(other.m_path);
        m_readOnly = other.m_readOnly;
    }
    return *this;
}

Connection::~Connection()
{
    sqlite3_close_v2(m_db);
}

void Connection::exec(std::string_view sql)
{
    const std::string copy(sql);
    char* errmsg = nullptr;
    const int rc = sqlite3_exec(m_db, copy.c_str(), nullptr, nullptr, &errmsg);
    if (rc != SQLITE_OK) {
        const std::string msg = describe(m_db, rc, errmsg);
        sqlite3_free(errmsg);
        throw Error(rc, msg, copy);
    }
}

Statement Connection::prepare(std::string_view sql)
{
    return Statement(m_db, sql);
}

std::int64_t Connection::queryInt(std::string_view sql)
{
    Statement st = prepare(sql);
    return st.step() ? st.columnInt(0) : 0;
}

std::string Connection::queryText(std::string_view sql)
{
    Statement st = prepare(sql);
    return st.step() ? st.columnText(0) : std::string();
}

std::int64_t Connection::lastInsertId() const
{
    return sqlite3_last_insert_rowid(m_db);
}

int Connection::changes() const
{
    return sqlite3_changes(m_db);
}

// ---- Transactions ---------------------------------------------------------------------------

Transaction::Transaction(Connection& connection)
    : m_connection(connection)
{
    m_connection.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction()
{
    if (!m_done) {
        try {
            m_connection.exec("ROLLBACK");
        } catch (...) {
            // The transaction may already be rolled back by SQLite (e.g. after SQLITE_FULL).
        }
    }
}

void Transaction::commit()
{
    m_connection.exec("COMMIT");
    m_done = true;
}

void writeTransaction(Connection& connection, const std::function<void()>& work)
{
    auto delay = std::chrono::milliseconds(20);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (true) {
        try {
            Transaction tx(connection);
            work();
            tx.commit();
            return;
        } catch (const Error& e) {
            if (!e.isBusy() || std::chrono::steady_clock::now() + delay > deadline)
                throw;
        }
        std::this_thread::sleep_for(delay);
        delay = std::min(delay * 2, std::chrono::milliseconds(1000));
    }
}

} // namespace hp::db
