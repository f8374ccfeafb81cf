// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/base/error.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace hp::db {

/// An SQLite failure, with the SQLite result code and the statement that failed.
class Error : public core::Error {
public:
    Error(int code, std::string message, std::string sql = {});
    int code() const noexcept { return m_code; }
    /// SQLITE_BUSY or SQLITE_LOCKED: another connection holds the lock; retrying may succeed.
    bool isBusy() const noexcept;

private:
    int m_code;
};

struct Blob {
    std::span<const std::byte> bytes;
};

/// A prepared statement. Bind indices are 1-based (SQLite's), column indices 0-based.
/// Not thread-safe: it belongs to the thread of its Connection.
class Statement {
public:
    Statement(sqlite3* db, std::string_view sql);
    Statement(Statement&&) noexcept;
    Statement& operator=(Statement&&) noexcept;
    ~Statement();

    Statement& bind(int index, std::int64_t value);
    Statement& bind(int index, int value) { return bind(index, std::int64_t(value)); }
    Statement& bind(int index, double value);
    Statement& bind(int index, std::string_view text);
    Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
    Statement& bind(int index, const std::string& text)
    {
        return bind(index, std::string_view(text));
    }
    Statement& bind(int index, Blob blob);
    Statement& bind(int index, std::nullptr_t);
    template <typename T>
    Statement& bind(int index, const std::optional<T>& value)
    {
        return value ? bind(index, *value) : bind(index, nullptr);
    }
    /// Binds every argument in order, starting at index 1.
    template <typename... Args>
    Statement& bindAll(const Args&... args)
    {
        int index = 1;
        (bind(index++, args), ...);
        return *this;
    }

    /// Advances; true while a row is available. Throws Error on failure.
    bool step();
    /// Runs a statement that returns no rows (or ignores them) and resets it for reuse.
    void run();
    void reset();

    bool isNull(int column) const;
    std::int64_t columnInt(int column) const;
    double columnDouble(int column) const;
    std::string columnText(int column) const;
    std::span<const std::byte> columnBlob(int column) const;
    std::optional<std::int64_t> columnOptionalInt(int column) const;
    std::optional<double> columnOptionalDouble(int column) const;

private:
    sqlite3_stmt* m_stmt = nullptr;
    std::string m_sql;
};

/// Owns one sqlite3 connection. One Connection per thread; a second process may use the same
/// file at the same time (WAL mode, busy timeout). Move-only.
class Connection {
public:
    enum class Mode { ReadWrite, ReadOnly, CreateNew };

    /// Opens the file with the project pragmas: WAL, foreign keys, a 10 s busy timeout.
    /// Throws Error (CreateNew refuses an existing file).
    static Connection open(const std::filesystem::path& path, Mode mode);

    Connection(Connection&&) noexcept;
    Connection& operator=(Connection&&) noexcept;
    ~Connection();

    /// Runs one or more statements without results.
    void exec(std::string_view sql);
    Statement prepare(std::string_view sql);
    /// Convenience: the first column of the first row as an integer (0 when no row).
    std::int64_t queryInt(std::string_view sql);
    std::string queryText(std::string_view sql);

    std::int64_t lastInsertId() const;
    int changes() const;
    bool readOnly() const noexcept { return m_readOnly; }
    const std::filesystem::path& path() const noexcept { return m_path; }
    sqlite3* handle() const noexcept { return m_db; }

private:
    Connection(sqlite3* db, std::filesystem::path path, bool readOnly);

    sqlite3* m_db = nullptr;
    std::filesystem::path m_path;
    bool m_readOnly = false;
};

/// RAII write transaction (BEGIN IMMEDIATE: takes the write lock up front, so it cannot
/// deadlock on upgrade). Rolls back unless commit() was called.
class Transaction {
public:
    explicit Transaction(Connection& connection);
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    ~Transaction();

    void commit();

private:
    Connection& m_connection;
    bool m_done = false;
};

/// Runs `work` inside a Transaction, retrying with exponential backoff (up to ~30 s in all)
/// when another writer holds the lock past the busy timeout, so "database is locked" never
/// reaches the user for ordinary contention. `work` must be safe to re-run.
void writeTransaction(Connection& connection, const std::function<void()>& work);

} // namespace hp::db
