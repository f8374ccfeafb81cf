// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "core/io/ndarray.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hp::core {

struct PyDictItem;

/// A plain Python value as the safe unpickler builds it: None, bool, int (64-bit), float, str
/// (UTF-8), bytes, tuple, list, dict (insertion order kept) or a NumPy array. NumPy scalars
/// (numpy.uint8, numpy.str_, ...) arrive as the matching int, float, bool or str.
///
/// A value type: copies are deep. Accessors throw core::Error naming the expected and the
/// actual kind, so format readers can report "expected list, got dict" without checks of
/// their own.
class PyValue {
public:
    enum class Kind { None, Bool, Int, Float, Str, Bytes, Tuple, List, Dict, Array };
    using Items = std::vector<PyValue>;
    using DictItems = std::vector<PyDictItem>;

    PyValue() = default; ///< None

    static PyValue boolean(bool value);
    static PyValue integer(std::int64_t value);
    static PyValue real(double value);
    static PyValue str(std::string utf8);
    static PyValue bytes(std::string data);
    static PyValue tuple(Items items);
    static PyValue list(Items items);
    static PyValue dict(DictItems items);
    static PyValue array(NdArray array);

    Kind kind() const noexcept { return Kind(m_value.index()); }
    /// "None", "bool", "int", "float", "str", "bytes", "tuple", "list", "dict", "ndarray".
    std::string_view kindName() const noexcept;
    static std::string_view kindName(Kind kind) noexcept;
    bool isNone() const noexcept { return kind() == Kind::None; }

    bool asBool() const;
    std::int64_t asInt() const;
    /// A float, or an int converted to double (Python code mixes them freely).
    double asNumber() const;
    const std::string& asStr() const;
    const std::string& asBytes() const;
    /// The items of a tuple or a list.
    const Items& items() const;
    const DictItems& dictItems() const;
    const NdArray& asArray() const;

    /// The value of str key `key` in a dict, or nullptr when absent.
    const PyValue* find(std::string_view key) const;
    /// Like find() but throws core::Error "missing key 'key'".
    const PyValue& at(std::string_view key) const;

    friend bool operator==(const PyValue&, const PyValue&);

private:
    struct Str {
        std::string text;
        friend bool operator==(const Str&, const Str&) = default;
    };
    struct Bytes {
        std::string data;
        friend bool operator==(const Bytes&, const Bytes&) = default;
    };
    struct Tuple {
        Items items;
        friend bool operator==(const Tuple&, const Tuple&) = default;
    };
    struct List {
        Items items;
        friend bool operator==(const List&, const List&) = default;
    };
    struct Dict {
        DictItems items;
        friend bool operator==(const Dict&, const Dict&) = default;
    };
    using Value = std::variant<std::monostate, bool, std::int64_t, double, Str, Bytes, Tuple, List,
                               Dict, NdArray>;

    explicit PyValue(Value value);
    [[noreturn]] void wrongKind(Kind wanted) const;

    Value m_value;
};

struct PyDictItem {
    PyValue key;
    PyValue value;
    friend bool operator==(const PyDictItem&, const PyDictItem&) = default;
};

} // namespace hp::core
