// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/pyvalue.h"

#include "core/base/error.h"
#include "core/base/text.h"

namespace hp::core {

PyValue::PyValue(Value value)
    : m_value(std::move(value))
{
}

PyValue PyValue::boolean(bool value)
{
    return PyValue(Value(std::in_place_index<1>, value));
}

PyValue PyValue::integer(std::int64_t value)
{
    return PyValue(Value(std::in_place_index<2>, value));
}

PyValue PyValue::real(double value)
{
    return PyValue(Value(std::in_place_index<3>, value));
}

PyValue PyValue::str(std::string utf8)
{
    return PyValue(Str{std::move(utf8)});
}

PyValue PyValue::bytes(std::string data)
{
    return PyValue(Bytes{std::move(data)});
}

PyValue PyValue::tuple(Items items)
{
    return PyValue(Tuple{std::move(items)});
}

PyValue PyValue::list(Items items)
{
    return PyValue(List{std::move(items)});
}

PyValue PyValue::dict(DictItems items)
{
    return PyValue(Dict{std::move(items)});
}

PyValue PyValue::array(NdArray array)
{
    return PyValue(std::move(array));
}

std::string_view PyValue::kindName(Kind kind) noexcept
{
    static constexpr std::string_view kNames[] = {"None",  "bool",  "int",  "float", "str",
                                                  "bytes", "tuple", "list", "dict",  "ndarray"};
    return kNames[static_cast<int>(kind)];
}

std::string_view PyValue::kindName() const noexcept
{
    return kindName(kind());
}

void PyValue::wrongKind(Kind wanted) const
{
    throw Error(hp::core::str("expected ", kindName(wanted), ", got ", kindName()));
}

bool PyValue::asBool() const
{
    if (const bool* b = std::get_if<bool>(&m_value))
        return *b;
    wrongKind(Kind::Bool);
}

std::int64_t PyValue::asInt() const
{
    if (const std::int64_t* i = std::get_if<std::int64_t>(&m_value))
        return *i;
    wrongKind(Kind::Int);
}

double PyValue::asNumber() const
{
    if (const double* d = std::get_if<double>(&m_value))
        return *d;
    if (const std::int64_t* i = std::get_if<std::int64_t>(&m_value))
        return double(*i);
    wrongKind(Kind::Float);
}

const std::string& PyValue::asStr() const
{
    if (const Str* s = std::get_if<Str>(&m_value))
        return s->text;
    wrongKind(Kind::Str);
}

const std::string& PyValue::asBytes() const
{
    if (const Bytes* b = std::get_if<Bytes>(&m_value))
        return b->data;
    wrongKind(Kind::Bytes);
}

const PyValue::Items& PyValue::items() const
{
    if (const List* l = std::get_if<List>(&m_value))
        return l->items;
    if (const Tuple* t = std::get_if<Tuple>(&m_value))
        return t->items;
    wrongKind(Kind::List);
}

const PyValue::DictItems& PyValue::dictItems() const
{
    if (const Dict* d = std::get_if<Dict>(&m_value))
        return d->items;
    wrongKind(Kind::Dict);
}

const NdArray& PyValue::asArray() const
{
    if (const NdArray* a = std::get_if<NdArray>(&m_value))
        return *a;
    wrongKind(Kind::Array);
}

const PyValue* PyValue::find(std::string_view key) const
{
    for (const PyDictItem& item : dictItems())
        if (item.key.kind() == Kind::Str && item.key.asStr() == key)
            return &item.value;
    return nullptr;
}

const PyValue& PyValue::at(std::string_view key) const
{
    if (const PyValue* value = find(key))
        return *value;
    throw Error(hp::core::str("missing key '", printable(key), "'"));
}

bool operator==(const PyValue& a, const PyValue& b)
{
    return a.m_value == b.m_value;
}

} // namespace hp::core
