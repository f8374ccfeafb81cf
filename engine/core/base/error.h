// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace hp::core {

/// Base of every error the engine throws. `what()` is one line a user can read, with the
/// context needed to act on it (which file, which argument, what was wrong).
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message);
};

/// A file is missing, unreadable or malformed. `what()` is "<path>: <reason>".
class FileError : public Error {
public:
    FileError(std::filesystem::path path, std::string reason);

    const std::filesystem::path& path() const noexcept { return m_path; }
    const std::string& reason() const noexcept { return m_reason; }

private:
    std::filesystem::path m_path;
    std::string m_reason;
};

/// A caller-supplied value (option, config field) is out of range or inconsistent.
/// `what()` is "<name>: <reason>".
class InvalidArgument : public Error {
public:
    InvalidArgument(std::string name, std::string reason);

    const std::string& name() const noexcept { return m_name; }

private:
    std::string m_name;
};

/// Long work stopped because the user cancelled it (Feedback::cancel).
class CanceledError : public Error {
public:
    CanceledError();
};

} // namespace hp::core
