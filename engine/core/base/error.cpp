// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/base/error.h"

namespace hp::core {

Error::Error(const std::string& message)
    : std::runtime_error(message)
{
}

FileError::FileError(std::filesystem::path path, std::string reason)
    : Error(path.string() + ": " + reason)
    , m_path(std::move(path))
    , m_reason(std::move(reason))
{
}

InvalidArgument::InvalidArgument(std::string name, std::string reason)
    : Error(name + ": " + reason)
    , m_name(std::move(name))
{
}

CanceledError::CanceledError()
    : Error("cancelled")
{
}

} // namespace hp::core
