// SPDX-License-Identifier: GPL-3.0-or-later
// The safe unpickler: a pickle virtual machine that knows only plain data and a few NumPy
// constructors, written from the pickle protocol (CPython Lib/pickletools.py documents every
// opcode). Objects live in an arena and are referred to by index, so the memo, the stack and
// the containers can share objects (pickle's aliasing) without reference cycles; the result is
// copied out of the arena at the end with the depth and size limits applied.
#include "core/io/pickle.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace hp::core {
namespace {

static_assert(std::endian::native == std::endian::little, "the readers assume little-endian");

enum class NodeKind : std::uint8_t {
    None,
    Bool,
    Int,
    Float,
    Str,
    Bytes,
    Tuple,
    List,
    Dict,
    Array,
    Global,       // an allowed callable
    DTypeObject,  // numpy.dtype
    PendingArray, // made by _reconstruct, waiting for its BUILD
};

enum class Callable : std::uint8_t {
    Reconstruct,
    NdArrayType,
    DTypeType,
    Scalar,
    FromBuffer,
    CodecsEncode,
    BytesType
};

struct AllowedGlobal {
    std::string_view module;
    std::string_view name;
    Callable callable;
};

constexpr AllowedGlobal kAllowList[] = {
    {"numpy.core.multiarray", "_reconstruct", Callable::Reconstruct},
    {"numpy._core.multiarray", "_reconstruct", Callable::Reconstruct},
    {"numpy", "ndarray", Callable::NdArrayType},
    {"numpy", "dtype", Callable::DTypeType},
    {"numpy.core.multiarray", "scalar", Callable::Scalar},
    {"numpy._core.multiarray", "scalar", Callable::Scalar},
    {"numpy.core.numeric", "_frombuffer", Callable::FromBuffer},
    {"numpy._core.numeric", "_frombuffer", Callable::FromBuffer},
    {"_codecs", "encode", Callable::CodecsEncode},
    {"builtins", "bytes", Callable::BytesType},
    {"__builtin__", "bytes", Callable::BytesType},
};

std::string_view callableName(Callable c)
{
    for (const AllowedGlobal& g : kAllowList)
        if (g.callable == c)
            return g.name;
    return "?";
}

/// A numpy.dtype as far as plain arrays need it.
struct DTypeData {
    enum class Flavor { Numeric, Unicode, Bytes } flavor = Flavor::Numeric;
    DType type = DType::UInt8;
    std::size_t itemSize = 1;
    char byteOrder = '='; // '<', '>', '|', '='
};

struct DictData {
    std::vector<std::uint32_t> keys;
    std::vector<std::uint32_t> values;
    std::unordered_map<std::string, std::uint32_t> index; // key identity -> position
};

struct Node {
    NodeKind kind = NodeKind::None;
    Callable callable = Callable::Reconstruct;
    std::int64_t i = 0;
    double f = 0;
    std::uint32_t ref = 0; // index into the side table of its kind
};

enum Op : std::uint8_t {
    MARK = '(',
    STOP = '.',
    POP = '0',
    POP_MARK = '1',
    DUP = '2',
    FLOAT = 'F',
    INT = 'I',
    BININT = 'J',
    BININT1 = 'K',
    LONG = 'L',
    BININT2 = 'M',
    NONE = 'N',
    PERSID = 'P',
    BINPERSID = 'Q',
    REDUCE = 'R',
    STRING = 'S',
    BINSTRING = 'T',
    SHORT_BINSTRING = 'U',
    UNICODE = 'V',
    BINUNICODE = 'X',
    APPEND = 'a',
    BUILD = 'b',
    GLOBAL = 'c',
    DICT = 'd',
    EMPTY_DICT = '}',
    APPENDS = 'e',
    GET = 'g',
    BINGET = 'h',
    INST = 'i',
    LONG_BINGET = 'j',
    LIST = 'l',
    EMPTY_LIST = ']',
    OBJ = 'o',
    PUT = 'p',
    BINPUT = 'q',
    LONG_BINPUT = 'r',
    SETITEM = 's',
    TUPLE = 't',
    EMPTY_TUPLE = ')',
    SETITEMS = 'u',
    BINFLOAT = 'G',
    PROTO = 0x80,
    NEWOBJ = 0x81,
    EXT1 = 0x82,
    EXT2 = 0x83,
    EXT4 = 0x84,
    TUPLE1 = 0x85,
    TUPLE2 = 0x86,
    TUPLE3 = 0x87,
    NEWTRUE = 0x88,
    NEWFALSE = 0x89,
    LONG1 = 0x8a,
    LONG4 = 0x8b,
    BINBYTES = 'B',
    SHORT_BINBYTES = 'C',
    SHORT_BINUNICODE = 0x8c,
    BINUNICODE8 = 0x8d,
    BINBYTES8 = 0x8e,
    EMPTY_SET = 0x8f,
    ADDITEMS = 0x90,
    FROZENSET = 0x91,
    NEWOBJ_EX = 0x92,
    STACK_GLOBAL = 0x93,
    MEMOIZE = 0x94,
    FRAME = 0x95,
    BYTEARRAY8 = 0x96,
    NEXT_BUFFER = 0x97,
    READONLY_BUFFER = 0x98,
};

std::uint64_t byteSwap64(std::uint64_t v) noexcept
{
    return __builtin_bswap64(v);
}

constexpr std::uint32_t kNoneId = 0;
constexpr std::uint32_t kTrueId = 1;
constexpr std::uint32_t kFalseId = 2;

/// Appends the UTF-8 encoding of `cp`; false for a code point out of range.
bool appendUtf8(std::string& out, std::uint32_t cp)
{
    if (cp < 0x80) {
        out += char(cp);
    } else if (cp < 0x800) {
        out += char(0xC0 | (cp >> 6));
        out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        out += char(0xE0 | (cp >> 12));
        out += char(0x80 | ((cp >> 6) & 0x3F));
        out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x110000) {
        out += char(0xF0 | (cp >> 18));
        out += char(0x80 | ((cp >> 12) & 0x3F));
        out += char(0x80 | ((cp >> 6) & 0x3F));
        out += char(0x80 | (cp & 0x3F));
    } else {
        return false;
    }
    return true;
}

class Unpickler {
public:
    Unpickler(std::span<const std::byte> data, const PickleLimits& limits)
        : m_data(reinterpret_cast<const unsigned char*>(data.data()))
        , m_size(data.size())
        , m_limits(limits)
    {
        m_nodes.push_back({NodeKind::None});
        m_nodes.push_back({NodeKind::Bool, {}, 1});
        m_nodes.push_back({NodeKind::Bool, {}, 0});
    }

    PyValue run()
    {
        for (;;) {
            m_opStart = m_pos;
            if (m_pos >= m_size)
                fail(m_pos == 0 ? "empty file, not a pickle" : "truncated pickle: no STOP opcode");
            const std::uint8_t op = m_data[m_pos++];
            if (op == STOP)
                break;
            step(op);
        }
        const std::uint32_t result = pop();
        m_opStart = m_size;
        measure(result, 0);
        return convert(result);
    }

private:
    [[noreturn]] void fail(const std::string& reason) const
    {
        throw Error(str(reason, " (at byte ", m_opStart, ")"));
    }

    // ---- input ----------------------------------------------------------------------------
    const unsigned char* take(std::uint64_t n, const char* what)
    {
        if (n > m_size - m_pos)
            fail(
                str("truncated pickle: ", what, " needs ", n, " bytes, ", m_size - m_pos, " left"));
        const unsigned char* p = m_data + m_pos;
        m_pos += std::size_t(n);
        return p;
    }
    std::uint64_t readLE(int bytes, const char* what)
    {
        const unsigned char* p = take(std::uint64_t(bytes), what);
        std::uint64_t v = 0;
        for (int k = bytes; k-- > 0;)
            v = (v << 8) | p[k];
        return v;
    }
    std::string_view readLine(const char* what)
    {
        const void* nl = std::memchr(m_data + m_pos, '\n', m_size - m_pos);
        if (!nl)
            fail(str("truncated pickle: ", what, " has no end of line"));
        const auto* end = static_cast<const unsigned char*>(nl);
        std::string_view line(reinterpret_cast<const char*>(m_data + m_pos),
                              std::size_t(end - (m_data + m_pos)));
        m_pos += line.size() + 1;
        if (!line.empty() && line.back() == '\r')
            line.remove_suffix(1);
        return line;
    }
    std::string readText(std::uint64_t n, const char* what)
    {
        const unsigned char* p = take(n, what);
        return std::string(reinterpret_cast<const char*>(p), std::size_t(n));
    }

    // ---- arena ----------------------------------------------------------------------------
    std::uint32_t addNode(Node node)
    {
        if (m_nodes.size() >= m_limits.maxObjects)
            fail(str("pickle builds more than ", m_limits.maxObjects, " objects"));
        m_nodes.push_back(node);
        return std::uint32_t(m_nodes.size() - 1);
    }
    std::uint32_t addInt(std::int64_t v) { return addNode({NodeKind::Int, {}, v}); }
    std::uint32_t addFloat(double v) { return addNode({NodeKind::Float, {}, 0, v}); }
    std::uint32_t addText(NodeKind kind, std::string text)
    {
        m_texts.push_back(std::move(text));
        return addNode({kind, {}, 0, 0, std::uint32_t(m_texts.size() - 1)});
    }
    std::uint32_t addSequence(NodeKind kind, std::vector<std::uint32_t> items)
    {
        m_sequences.push_back(std::move(items));
        return addNode({kind, {}, 0, 0, std::uint32_t(m_sequences.size() - 1)});
    }
    std::uint32_t addDict()
    {
        m_dicts.emplace_back();
        return addNode({NodeKind::Dict, {}, 0, 0, std::uint32_t(m_dicts.size() - 1)});
    }
    std::uint32_t addArray(NodeKind kind, NdArray array)
    {
        m_arrays.push_back(std::move(array));
        return addNode({kind, {}, 0, 0, std::uint32_t(m_arrays.size() - 1)});
    }
    std::uint32_t addDType(DTypeData dtype)
    {
        m_dtypes.push_back(dtype);
        return addNode({NodeKind::DTypeObject, {}, 0, 0, std::uint32_t(m_dtypes.size() - 1)});
    }
    const Node& node(std::uint32_t id) const { return m_nodes[id]; }
    std::string describe(std::uint32_t id) const
    {
        const Node& n = node(id);
        switch (n.kind) {
        case NodeKind::Global:
            return str("callable ", callableName(n.callable));
        case NodeKind::DTypeObject:
            return "numpy.dtype";
        case NodeKind::PendingArray:
            return "unfinished numpy array";
        default:
            return std::string(PyValue::kindName(PyValue::Kind(int(n.kind))));
        }
    }
    const std::string& textOf(std::uint32_t id, NodeKind kind, const char* what) const
    {
        if (node(id).kind != kind)
            fail(str(what, ": expected ", PyValue::kindName(PyValue::Kind(int(kind))), ", got ",
                     describe(id)));
        return m_texts[node(id).ref];
    }
    std::vector<std::uint32_t>& tupleOf(std::uint32_t id, const char* what)
    {
        if (node(id).kind != NodeKind::Tuple)
            fail(str(what, ": expected tuple, got ", describe(id)));
        return m_sequences[node(id).ref];
    }
    std::int64_t intOf(std::uint32_t id, const char* what) const
    {
        if (node(id).kind != NodeKind::Int && node(id).kind != NodeKind::Bool)
            fail(str(what, ": expected int, got ", describe(id)));
        return node(id).i;
    }

    // ---- stack ----------------------------------------------------------------------------
    void push(std::uint32_t id) { m_stack.push_back(id); }
    std::uint32_t pop()
    {
        if (m_stack.size() <= stackBase())
            fail("pickle stack underflow");
        const std::uint32_t id = m_stack.back();
        m_stack.pop_back();
        return id;
    }
    std::uint32_t top()
    {
        if (m_stack.size() <= stackBase())
            fail("pickle stack underflow");
        return m_stack.back();
    }
    std::size_t stackBase() const { return m_marks.empty() ? 0 : m_marks.back(); }
    /// Pops everything above the last MARK and the mark itself.
    std::vector<std::uint32_t> popMark()
    {
        if (m_marks.empty())
            fail("pickle uses a MARK that was never set");
        const std::size_t base = m_marks.back();
        m_marks.pop_back();
        std::vector<std::uint32_t> items(m_stack.begin() + std::ptrdiff_t(base), m_stack.end());
        m_stack.resize(base);
        return items;
    }

    // ---- memo -----------------------------------------------------------------------------
    void memoPut(std::uint64_t index)
    {
        if (m_memo.size() >= m_limits.maxObjects)
            fail(str("pickle stores more than ", m_limits.maxObjects, " memo entries"));
        m_memo[index] = top();
    }
    void memoGet(std::uint64_t index)
    {
        const auto it = m_memo.find(index);
        if (it == m_memo.end())
            fail(str("pickle reads memo entry ", index, " that was never stored"));
        push(it->second);
    }

    // ---- containers -----------------------------------------------------------------------
    void appendTo(std::uint32_t listId, const std::vector<std::uint32_t>& items)
    {
        if (node(listId).kind != NodeKind::List)
            fail(str("APPEND to a ", describe(listId), " is not allowed"));
        auto& list = m_sequences[node(listId).ref];
        list.insert(list.end(), items.begin(), items.end());
    }
    void setItems(std::uint32_t dictId, const std::vector<std::uint32_t>& kv)
    {
        if (node(dictId).kind != NodeKind::Dict)
            fail(str("SETITEM on a ", describe(dictId), " is not allowed"));
        if (kv.size() % 2)
            fail("SETITEMS with an odd number of items");
        DictData& dict = m_dicts[node(dictId).ref];
        for (std::size_t k = 0; k < kv.size(); k += 2) {
            std::string identity;
            keyIdentity(kv[k], identity, 0);
            const auto [it, added] = dict.index.emplace(identity, std::uint32_t(dict.keys.size()));
            if (added) {
                dict.keys.push_back(kv[k]);
                dict.values.push_back(kv[k + 1]);
            } else {
                dict.values[it->second] = kv[k + 1]; // Python keeps the first key object
            }
        }
    }
    /// A byte string equal for keys Python considers equal (1 == 1.0 == True).
    void keyIdentity(std::uint32_t id, std::string& out, std::size_t depth)
    {
        if (depth > m_limits.maxDepth)
            fail(str("dict key nested deeper than ", m_limits.maxDepth));
        constexpr std::size_t kMaxKeyBytes = std::size_t(1) << 20;
        if (out.size() > kMaxKeyBytes)
            fail("dict key is larger than 1 MiB (once shared parts are expanded)");
        const Node& n = node(id);
        auto appendRaw = [&out](const void* p, std::size_t size) {
            out.append(static_cast<const char*>(p), size);
        };
        switch (n.kind) {
        case NodeKind::None:
            out += 'n';
            return;
        case NodeKind::Bool:
        case NodeKind::Int:
            out += 'i';
            appendRaw(&n.i, sizeof n.i);
            return;
        case NodeKind::Float:
            if (std::abs(n.f) < 9e18 && n.f == double(std::int64_t(n.f))) {
                const std::int64_t asInt = std::int64_t(n.f);
                out += 'i';
                appendRaw(&asInt, sizeof asInt);
            } else {
                out += 'f';
                appendRaw(&n.f, sizeof n.f);
            }
            return;
        case NodeKind::Str:
        case NodeKind::Bytes: {
            const std::string& text = m_texts[n.ref];
            const std::uint64_t size = text.size();
            out += n.kind == NodeKind::Str ? 's' : 'b';
            appendRaw(&size, sizeof size);
            out += text;
            return;
        }
        case NodeKind::Tuple: {
            const auto& items = m_sequences[n.ref];
            const std::uint64_t size = items.size();
            out += 't';
            appendRaw(&size, sizeof size);
            for (const std::uint32_t item : items)
                keyIdentity(item, out, depth + 1);
            return;
        }
        default:
            fail(str("unhashable dict key of type ", describe(id)));
        }
    }

    // ---- globals and NumPy ----------------------------------------------------------------
    void pushGlobal(std::string_view module, std::string_view name)
    {
        for (const AllowedGlobal& g : kAllowList)
            if (g.module == module && g.name == name) {
                push(addNode({NodeKind::Global, g.callable}));
                return;
            }
        fail(str("refused to load '", printable(module), ".", printable(name),
                 "': only plain data and NumPy arrays may be unpickled"));
    }

    DTypeData parseDType(std::string_view code)
    {
        DTypeData d;
        if (!code.empty() &&
            std::string_view("<>|=").find(code.front()) != std::string_view::npos) {
            d.byteOrder = code.front();
            code.remove_prefix(1);
        }
        if (!code.empty() && (code.front() == 'U' || code.front() == 'S')) {
            d.flavor = code.front() == 'U' ? DTypeData::Flavor::Unicode : DTypeData::Flavor::Bytes;
            std::size_t count = 0;
            const auto digits = code.substr(1);
            if (!digits.empty()) {
                const auto [p, ec] =
                    std::from_chars(digits.data(), digits.data() + digits.size(), count);
                if (ec != std::errc() || p != digits.data() + digits.size() || count > (1u << 24))
                    fail(str("unsupported numpy dtype '", printable(code), "'"));
            }
            d.itemSize = count * (d.flavor == DTypeData::Flavor::Unicode ? 4 : 1);
            return d;
        }
        if (!parseDTypeCode(code, d.type))
            fail(str("unsupported numpy dtype '", printable(code),
                     "' (object, structured and complex arrays are refused)"));
        d.itemSize = dtypeSize(d.type);
        return d;
    }

    const DTypeData& dtypeOf(std::uint32_t id, const char* what)
    {
        if (node(id).kind != NodeKind::DTypeObject)
            fail(str(what, ": expected numpy.dtype, got ", describe(id)));
        return m_dtypes[node(id).ref];
    }

    std::vector<std::int64_t> shapeOf(std::uint32_t id)
    {
        std::vector<std::int64_t> shape;
        for (const std::uint32_t dim : tupleOf(id, "array shape"))
            shape.push_back(intOf(dim, "array dimension"));
        return shape;
    }

    /// Fills `array` from raw bytes laid out as the pickle says, normalising to C order and
    /// little-endian.
    void fillArray(NdArray& array, const DTypeData& dtype, std::vector<std::int64_t> shape,
                   bool fortran, const std::string& raw)
    {
        if (dtype.flavor != DTypeData::Flavor::Numeric)
            fail("arrays of str or bytes are not supported");
        const std::int64_t count =
            checkedElementCount(shape, std::numeric_limits<std::int64_t>::max() / 8);
        if (count < 0)
            fail("array shape has a negative or absurd dimension");
        if (std::uint64_t(count) * dtype.itemSize != raw.size())
            fail(str("array data has ", raw.size(), " bytes but shape ",
                     NdArray{dtype.type, shape, {}}.shapeText(), " of ", dtypeCode(dtype.type),
                     " needs ", std::uint64_t(count) * dtype.itemSize));
        array.dtype = dtype.type;
        array.shape = std::move(shape);
        const auto* bytes = reinterpret_cast<const std::byte*>(raw.data());
        array.data.assign(bytes, bytes + raw.size());
        if (dtype.byteOrder == '>')
            byteSwap(array.data, dtype.itemSize);
        if (fortran)
            array.data = fortranToC(array.data, array.shape, dtype.itemSize);
    }

    std::uint32_t makeScalar(const DTypeData& dtype, const std::string& raw)
    {
        if (dtype.flavor == DTypeData::Flavor::Bytes) {
            std::string text = raw;
            text.erase(text.find_last_not_of('\0') + 1);
            return addText(NodeKind::Bytes, std::move(text));
        }
        if (raw.size() != dtype.itemSize)
            fail(str("numpy scalar has ", raw.size(), " bytes, its dtype needs ", dtype.itemSize));
        std::string bytes = raw;
        if (dtype.byteOrder == '>')
            byteSwap(std::as_writable_bytes(std::span(bytes)),
                     dtype.flavor == DTypeData::Flavor::Unicode ? 4 : dtype.itemSize);
        if (dtype.flavor == DTypeData::Flavor::Unicode) {
            std::string utf8;
            for (std::size_t k = 0; k + 4 <= bytes.size(); k += 4) {
                std::uint32_t cp;
                std::memcpy(&cp, bytes.data() + k, 4);
                if (!appendUtf8(utf8, cp))
                    fail(str("numpy str scalar holds invalid code point ", cp));
            }
            utf8.erase(utf8.find_last_not_of('\0') + 1); // NumPy strips trailing NULs
            return addText(NodeKind::Str, std::move(utf8));
        }
        auto load = [&bytes]<typename T>(T) {
            T v;
            std::memcpy(&v, bytes.data(), sizeof v);
            return v;
        };
        switch (dtype.type) {
        case DType::Bool:
            return load(std::uint8_t()) ? kTrueId : kFalseId;
        case DType::UInt8:
            return addInt(load(std::uint8_t()));
        case DType::Int8:
            return addInt(load(std::int8_t()));
        case DType::UInt16:
            return addInt(load(std::uint16_t()));
        case DType::Int16:
            return addInt(load(std::int16_t()));
        case DType::UInt32:
            return addInt(load(std::uint32_t()));
        case DType::Int32:
            return addInt(load(std::int32_t()));
        case DType::UInt64: {
            const std::uint64_t v = load(std::uint64_t());
            if (v > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
                fail("numpy uint64 scalar does not fit in 64-bit signed int");
            return addInt(std::int64_t(v));
        }
        case DType::Int64:
            return addInt(load(std::int64_t()));
        case DType::Float32:
            return addFloat(load(float()));
        case DType::Float64:
            return addFloat(load(double()));
        }
        fail("unknown dtype");
    }

    /// Interprets REDUCE of an allowed callable.
    std::uint32_t reduce(std::uint32_t callableId, std::uint32_t argsId)
    {
        if (node(callableId).kind != NodeKind::Global)
            fail(str("REDUCE calls a ", describe(callableId), ", not an allowed callable"));
        const Callable c = node(callableId).callable;
        const std::vector<std::uint32_t> args = tupleOf(argsId, "REDUCE arguments");
        auto arity = [&](std::size_t lo, std::size_t hi) {
            if (args.size() < lo || args.size() > hi)
                fail(str(callableName(c), " called with ", args.size(), " arguments"));
        };
        switch (c) {
        case Callable::Reconstruct: {
            arity(3, 3);
            if (node(args[0]).kind != NodeKind::Global ||
                node(args[0]).callable != Callable::NdArrayType)
                fail(str("_reconstruct of ", describe(args[0]), " is not allowed"));
            return addArray(NodeKind::PendingArray, NdArray{DType::UInt8, {0}, {}});
        }
        case Callable::DTypeType: {
            arity(1, 3);
            return addDType(parseDType(textOf(args[0], NodeKind::Str, "numpy.dtype code")));
        }
        case Callable::Scalar: {
            arity(2, 2);
            const DTypeData dtype = dtypeOf(args[0], "numpy scalar");
            return makeScalar(dtype, textOf(args[1], NodeKind::Bytes, "numpy scalar data"));
        }
        case Callable::FromBuffer: {
            arity(4, 4);
            const DTypeData dtype = dtypeOf(args[1], "_frombuffer");
            const std::string& order = textOf(args[3], NodeKind::Str, "_frombuffer order");
            if (order != "C" && order != "F")
                fail(str("_frombuffer order '", printable(order), "'"));
            NdArray array;
            fillArray(array, dtype, shapeOf(args[2]), order == "F",
                      textOf(args[0], NodeKind::Bytes, "_frombuffer buffer"));
            return addArray(NodeKind::Array, std::move(array));
        }
        case Callable::CodecsEncode: {
            arity(2, 2);
            const std::string& encoding = textOf(args[1], NodeKind::Str, "_codecs.encode");
            if (encoding != "latin1" && encoding != "latin-1")
                fail(str("_codecs.encode with encoding '", printable(encoding), "'"));
            return addText(NodeKind::Bytes,
                           latin1(textOf(args[0], NodeKind::Str, "_codecs.encode text")));
        }
        case Callable::BytesType: {
            arity(0, 1);
            if (args.empty())
                return addText(NodeKind::Bytes, {});
            return addText(NodeKind::Bytes, textOf(args[0], NodeKind::Bytes, "bytes()"));
        }
        case Callable::NdArrayType:
            break;
        }
        fail(str("calling ", callableName(c), " is not allowed"));
    }

    /// The bytes of a str whose code points are all below 256 (`str.encode('latin1')`).
    std::string latin1(const std::string& utf8)
    {
        std::string out;
        out.reserve(utf8.size());
        for (std::size_t k = 0; k < utf8.size();) {
            const auto c = static_cast<unsigned char>(utf8[k]);
            if (c < 0x80) {
                out += char(c);
                k += 1;
            } else if ((c & 0xE0) == 0xC0 && k + 1 < utf8.size()) {
                const std::uint32_t cp = ((c & 0x1Fu) << 6) | (utf8[k + 1] & 0x3F);
                if (cp > 0xFF)
                    fail("_codecs.encode: text is not latin-1");
                out += char(cp);
                k += 2;
            } else {
                fail("_codecs.encode: text is not latin-1");
            }
        }
        return out;
    }

    void build(std::uint32_t targetId, std::uint32_t stateId)
    {
        const Node& target = node(targetId);
        if (target.kind == NodeKind::DTypeObject) {
            const std::vector<std::uint32_t> state = tupleOf(stateId, "numpy.dtype state");
            if (state.size() < 6)
                fail("numpy.dtype state is too short");
            DTypeData& dtype = m_dtypes[target.ref];
            const std::string& order = textOf(state[1], NodeKind::Str, "dtype byte order");
            if (order.size() != 1 ||
                std::string_view("<>|=").find(order[0]) == std::string_view::npos)
                fail(str("numpy.dtype byte order '", printable(order), "'"));
            for (std::size_t k = 2; k <= 4; ++k)
                if (node(state[k]).kind != NodeKind::None)
                    fail("structured and sub-array numpy dtypes are not supported");
            dtype.byteOrder = order[0];
            const std::int64_t elsize = intOf(state[5], "dtype element size");
            if (dtype.flavor != DTypeData::Flavor::Numeric && elsize >= 0) {
                if (elsize > (1 << 26))
                    fail("numpy.dtype element size is absurd");
                dtype.itemSize = std::size_t(elsize);
            }
            return;
        }
        if (target.kind == NodeKind::PendingArray) {
            std::vector<std::uint32_t> state = tupleOf(stateId, "numpy array state");
            if (state.size() == 5)
                state.erase(state.begin()); // drop the version number
            if (state.size() != 4)
                fail(str("numpy array state has ", state.size(), " items"));
            if (node(state[3]).kind == NodeKind::List)
                fail("object arrays are not supported");
            const DTypeData dtype = dtypeOf(state[1], "numpy array state");
            const bool fortran = intOf(state[2], "array order flag") != 0;
            fillArray(m_arrays[target.ref], dtype, shapeOf(state[0]), fortran,
                      textOf(state[3], NodeKind::Bytes, "array data"));
            m_nodes[targetId].kind = NodeKind::Array;
            return;
        }
        fail(str("BUILD on a ", describe(targetId), " is not allowed"));
    }

    // ---- text opcodes (protocols 0 and 1) -------------------------------------------------
    std::int64_t parseIntText(std::string_view text, const char* what)
    {
        if (!text.empty() && text.back() == 'L')
            text.remove_suffix(1);
        std::int64_t v = 0;
        const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc::result_out_of_range)
            fail(str(what, " is wider than 64 bits"));
        if (ec != std::errc() || p != text.data() + text.size())
            fail(str(what, " '", printable(text), "' is not a number"));
        return v;
    }

    // ---- the opcode loop ------------------------------------------------------------------
    void step(std::uint8_t op)
    {
        switch (op) {
        case PROTO: {
            const std::uint64_t proto = readLE(1, "PROTO");
            if (proto > 5)
                fail(str("unsupported pickle protocol ", proto));
            return;
        }
        case FRAME: {
            const std::uint64_t length = readLE(8, "FRAME");
            if (length > m_size - m_pos)
                fail(str("truncated pickle: frame of ", length, " bytes, ", m_size - m_pos,
                         " left"));
            return;
        }
        case MARK:
            m_marks.push_back(m_stack.size());
            return;
        case POP:
            if (m_stack.size() > stackBase())
                m_stack.pop_back();
            else
                popMark();
            return;
        case POP_MARK:
            popMark();
            return;
        case DUP:
            push(top());
            return;
        case NONE:
            push(kNoneId);
            return;
        case NEWTRUE:
            push(kTrueId);
            return;
        case NEWFALSE:
            push(kFalseId);
            return;
        case BININT:
            push(addInt(std::int32_t(std::uint32_t(readLE(4, "BININT")))));
            return;
        case BININT1:
            push(addInt(std::int64_t(readLE(1, "BININT1"))));
            return;
        case BININT2:
            push(addInt(std::int64_t(readLE(2, "BININT2"))));
            return;
        case LONG1:
        case LONG4: {
            const std::uint64_t n = op == LONG1 ? readLE(1, "LONG1") : readLE(4, "LONG4");
            if (n > 8)
                fail("integer is wider than 64 bits");
            if (n == 0) {
                push(addInt(0));
                return;
            }
            std::uint64_t v = readLE(int(n), "LONG");
            if (n < 8 && (v >> (8 * n - 1)) & 1)
                v |= ~std::uint64_t(0) << (8 * n); // sign-extend
            push(addInt(std::int64_t(v)));
            return;
        }
        case INT: {
            const std::string_view line = readLine("INT");
            if (line == "00" || line == "01")
                push(line == "01" ? kTrueId : kFalseId);
            else
                push(addInt(parseIntText(line, "INT")));
            return;
        }
        case LONG:
            push(addInt(parseIntText(readLine("LONG"), "LONG")));
            return;
        case FLOAT: {
            const std::string_view line = readLine("FLOAT");
            double v = 0;
            const auto [p, ec] = std::from_chars(line.data(), line.data() + line.size(), v);
            if (ec != std::errc() || p != line.data() + line.size())
                fail(str("FLOAT '", printable(line), "' is not a number"));
            push(addFloat(v));
            return;
        }
        case BINFLOAT: {
            const std::uint64_t bits = byteSwap64(readLE(8, "BINFLOAT"));
            push(addFloat(std::bit_cast<double>(bits)));
            return;
        }
        case SHORT_BINUNICODE:
            push(addText(NodeKind::Str, readText(readLE(1, "SHORT_BINUNICODE"), "string")));
            return;
        case BINUNICODE:
            push(addText(NodeKind::Str, readText(readLE(4, "BINUNICODE"), "string")));
            return;
        case BINUNICODE8:
            push(addText(NodeKind::Str, readText(readLE(8, "BINUNICODE8"), "string")));
            return;
        case SHORT_BINBYTES:
        case SHORT_BINSTRING:
            push(addText(NodeKind::Bytes, readText(readLE(1, "SHORT_BINBYTES"), "bytes")));
            return;
        case BINBYTES:
        case BINSTRING: {
            const std::uint64_t n = readLE(4, "BINBYTES");
            if (op == BINSTRING && n > 0x7fffffff)
                fail("BINSTRING with a negative length");
            push(addText(NodeKind::Bytes, readText(n, "bytes")));
            return;
        }
        case BINBYTES8:
        case BYTEARRAY8:
            push(addText(NodeKind::Bytes, readText(readLE(8, "BINBYTES8"), "bytes")));
            return;
        case READONLY_BUFFER:
            top();
            return;
        case EMPTY_TUPLE:
            push(addSequence(NodeKind::Tuple, {}));
            return;
        case TUPLE1:
        case TUPLE2:
        case TUPLE3: {
            const std::size_t n = std::size_t(op - TUPLE1 + 1);
            if (m_stack.size() < stackBase() + n)
                fail("pickle stack underflow");
            std::vector<std::uint32_t> items(m_stack.end() - std::ptrdiff_t(n), m_stack.end());
            m_stack.resize(m_stack.size() - n);
            push(addSequence(NodeKind::Tuple, std::move(items)));
            return;
        }
        case TUPLE:
            push(addSequence(NodeKind::Tuple, popMark()));
            return;
        case EMPTY_LIST:
            push(addSequence(NodeKind::List, {}));
            return;
        case LIST:
            push(addSequence(NodeKind::List, popMark()));
            return;
        case APPEND: {
            const std::uint32_t value = pop();
            appendTo(top(), {value});
            return;
        }
        case APPENDS: {
            const std::vector<std::uint32_t> items = popMark();
            appendTo(top(), items);
            return;
        }
        case EMPTY_DICT:
            push(addDict());
            return;
        case DICT: {
            const std::vector<std::uint32_t> kv = popMark();
            const std::uint32_t dict = addDict();
            setItems(dict, kv);
            push(dict);
            return;
        }
        case SETITEM: {
            const std::uint32_t value = pop();
            const std::uint32_t key = pop();
            setItems(top(), {key, value});
            return;
        }
        case SETITEMS: {
            const std::vector<std::uint32_t> kv = popMark();
            setItems(top(), kv);
            return;
        }
        case PUT:
            memoPut(std::uint64_t(parseIntText(readLine("PUT"), "PUT index")));
            return;
        case BINPUT:
            memoPut(readLE(1, "BINPUT"));
            return;
        case LONG_BINPUT:
            memoPut(readLE(4, "LONG_BINPUT"));
            return;
        case MEMOIZE:
            memoPut(m_memo.size());
            return;
        case GET:
            memoGet(std::uint64_t(parseIntText(readLine("GET"), "GET index")));
            return;
        case BINGET:
            memoGet(readLE(1, "BINGET"));
            return;
        case LONG_BINGET:
            memoGet(readLE(4, "LONG_BINGET"));
            return;
        case GLOBAL: {
            const std::string module(readLine("GLOBAL module"));
            const std::string name(readLine("GLOBAL name"));
            pushGlobal(module, name);
            return;
        }
        case STACK_GLOBAL: {
            const std::uint32_t name = pop();
            const std::uint32_t module = pop();
            pushGlobal(textOf(module, NodeKind::Str, "STACK_GLOBAL module"),
                       textOf(name, NodeKind::Str, "STACK_GLOBAL name"));
            return;
        }
        case INST: {
            const std::string module(readLine("INST module"));
            const std::string name(readLine("INST name"));
            fail(str("refused to instantiate '", printable(module), ".", printable(name),
                     "': only plain data and NumPy arrays may be unpickled"));
        }
        case REDUCE: {
            const std::uint32_t args = pop();
            const std::uint32_t callable = pop();
            push(reduce(callable, args));
            return;
        }
        case BUILD: {
            const std::uint32_t state = pop();
            build(top(), state);
            return;
        }
        case OBJ:
        case NEWOBJ:
        case NEWOBJ_EX: {
            const char* name = op == OBJ ? "OBJ" : op == NEWOBJ ? "NEWOBJ" : "NEWOBJ_EX";
            fail(str("refused ", name, ": creating class instances is not allowed"));
        }
        case PERSID:
        case BINPERSID:
            fail("refused persistent id: pickles referring to external objects are not allowed");
        case EXT1:
        case EXT2:
        case EXT4:
            fail("refused extension code: copyreg extensions are not allowed");
        case EMPTY_SET:
        case ADDITEMS:
        case FROZENSET:
            fail("sets are not supported");
        case NEXT_BUFFER:
            fail("out-of-band buffers are not supported");
        case STRING:
        case UNICODE:
            fail("protocol-0 text strings are not supported (save with protocol 2 or higher)");
        default:
            fail(str("unknown pickle opcode 0x", "0123456789abcdef"[op >> 4],
                     "0123456789abcdef"[op & 15]));
        }
    }

    // ---- result ---------------------------------------------------------------------------
    struct Size {
        std::uint64_t objects = 0;
        std::uint64_t bytes = 0;
    };

    /// The size of the value `id` expands to, computed once per object so that sharing (a
    /// list holding the same list twice, 70 levels deep) is refused before anything is
    /// copied. Cycles and deep nesting fail on the depth limit.
    Size measure(std::uint32_t id, std::size_t depth)
    {
        if (depth > m_limits.maxDepth)
            fail(str("pickle nests containers deeper than ", m_limits.maxDepth,
                     " levels (or refers to itself)"));
        if (m_measured.empty())
            m_measured.resize(m_nodes.size());
        if (m_measured[id].objects)
            return m_measured[id];
        const Node& n = node(id);
        Size size{1, 0};
        auto add = [&](const Size& part) {
            size.objects = std::min(size.objects + part.objects, m_limits.maxObjects + 1);
            size.bytes = std::min(size.bytes + part.bytes, m_limits.maxBytes + 1);
        };
        switch (n.kind) {
        case NodeKind::Str:
        case NodeKind::Bytes:
            size.bytes = m_texts[n.ref].size();
            break;
        case NodeKind::Tuple:
        case NodeKind::List:
            for (const std::uint32_t item : m_sequences[n.ref])
                add(measure(item, depth + 1));
            break;
        case NodeKind::Dict:
            for (std::size_t k = 0; k < m_dicts[n.ref].keys.size(); ++k) {
                add(measure(m_dicts[n.ref].keys[k], depth + 1));
                add(measure(m_dicts[n.ref].values[k], depth + 1));
            }
            break;
        case NodeKind::Array:
            size.bytes = m_arrays[n.ref].data.size();
            break;
        default:
            break;
        }
        if (size.objects > m_limits.maxObjects)
            fail(str("result has more than ", m_limits.maxObjects, " values"));
        if (size.bytes > m_limits.maxBytes)
            fail(
                str("result holds more than ", formatBytes(double(m_limits.maxBytes)), " of data"));
        m_measured[id] = size;
        return size;
    }

    /// Copies the value out of the arena (after measure() accepted its size).
    PyValue convert(std::uint32_t id)
    {
        const Node& n = node(id);
        switch (n.kind) {
        case NodeKind::None:
            return {};
        case NodeKind::Bool:
            return PyValue::boolean(n.i != 0);
        case NodeKind::Int:
            return PyValue::integer(n.i);
        case NodeKind::Float:
            return PyValue::real(n.f);
        case NodeKind::Str:
            return PyValue::str(m_texts[n.ref]);
        case NodeKind::Bytes:
            return PyValue::bytes(m_texts[n.ref]);
        case NodeKind::Tuple:
        case NodeKind::List: {
            PyValue::Items items;
            const std::vector<std::uint32_t>& ids = m_sequences[n.ref];
            items.reserve(ids.size());
            for (const std::uint32_t item : ids)
                items.push_back(convert(item));
            return n.kind == NodeKind::Tuple ? PyValue::tuple(std::move(items))
                                             : PyValue::list(std::move(items));
        }
        case NodeKind::Dict: {
            const DictData& dict = m_dicts[n.ref];
            PyValue::DictItems items;
            items.reserve(dict.keys.size());
            for (std::size_t k = 0; k < dict.keys.size(); ++k)
                items.push_back({convert(dict.keys[k]), convert(dict.values[k])});
            return PyValue::dict(std::move(items));
        }
        case NodeKind::Array:
            return PyValue::array(m_arrays[n.ref]);
        default:
            fail(str("pickle result holds a ", describe(id), ", not data"));
        }
    }

    const unsigned char* m_data;
    std::size_t m_size;
    std::size_t m_pos = 0;
    std::size_t m_opStart = 0;
    PickleLimits m_limits;

    std::vector<Node> m_nodes;
    std::vector<std::string> m_texts;
    std::vector<std::vector<std::uint32_t>> m_sequences;
    std::vector<DictData> m_dicts;
    std::vector<NdArray> m_arrays;
    std::vector<DTypeData> m_dtypes;

    std::vector<std::uint32_t> m_stack;
    std::vector<std::size_t> m_marks;
    std::unordered_map<std::uint64_t, std::uint32_t> m_memo;
    std::vector<Size> m_measured;
};

// ---- writer -------------------------------------------------------------------------------

class Pickler {
public:
    std::string finish(const PyValue& value)
    {
        m_out += char(PROTO);
        m_out += char(4);
        write(value);
        m_out += char(STOP);
        return std::move(m_out);
    }

private:
    void op(std::uint8_t code) { m_out += char(code); }
    void le(std::uint64_t v, int bytes)
    {
        for (int k = 0; k < bytes; ++k)
            m_out += char((v >> (8 * k)) & 0xFF);
    }
    void sized(std::uint8_t op1, std::uint8_t op4, std::uint8_t op8, std::string_view data)
    {
        if (data.size() < 256) {
            op(op1);
            le(data.size(), 1);
        } else if (data.size() <= 0xFFFFFFFFu) {
            op(op4);
            le(data.size(), 4);
        } else {
            op(op8);
            le(data.size(), 8);
        }
        m_out += data;
    }
    void text(std::string_view s) { sized(SHORT_BINUNICODE, BINUNICODE, BINUNICODE8, s); }
    void bytes(std::string_view b) { sized(SHORT_BINBYTES, BINBYTES, BINBYTES8, b); }
    void integer(std::int64_t v)
    {
        if (v >= 0 && v < 256) {
            op(BININT1);
            le(std::uint64_t(v), 1);
        } else if (v >= 0 && v < 65536) {
            op(BININT2);
            le(std::uint64_t(v), 2);
        } else if (v >= std::numeric_limits<std::int32_t>::min() &&
                   v <= std::numeric_limits<std::int32_t>::max()) {
            op(BININT);
            le(std::uint64_t(std::uint32_t(std::int32_t(v))), 4);
        } else {
            // Shortest two's complement little-endian form, as Python's encode_long.
            int n = 8;
            while (n > 1) {
                const std::int64_t shifted = v >> (8 * (n - 1) - 1);
                if (shifted != 0 && shifted != -1)
                    break;
                --n;
            }
            op(LONG1);
            le(std::uint64_t(n), 1);
            le(std::uint64_t(v), n);
        }
    }
    void global(std::string_view module, std::string_view name)
    {
        text(module);
        text(name);
        op(STACK_GLOBAL);
    }
    template <typename Items, typename WriteOne>
    void batched(const Items& items, std::uint8_t one, std::uint8_t many, WriteOne writeOne)
    {
        constexpr std::size_t kBatch = 1000; // Python's pickler batch size
        for (std::size_t start = 0; start < items.size(); start += kBatch) {
            const std::size_t end = std::min(items.size(), start + kBatch);
            if (end - start == 1) {
                writeOne(items[start]);
                op(one);
                continue;
            }
            op(MARK);
            for (std::size_t k = start; k < end; ++k)
                writeOne(items[k]);
            op(many);
        }
    }
    void array(const NdArray& a)
    {
        global("numpy.core.multiarray", "_reconstruct");
        global("numpy", "ndarray");
        integer(0);
        op(TUPLE1);
        bytes("b");
        op(TUPLE3);
        op(REDUCE);
        op(MARK);
        integer(1);
        op(MARK);
        for (const std::int64_t d : a.shape)
            integer(d);
        op(TUPLE);
        global("numpy", "dtype");
        text(dtypeCode(a.dtype));
        op(NEWFALSE);
        op(NEWTRUE);
        op(TUPLE3);
        op(REDUCE);
        op(MARK);
        integer(3);
        text(dtypeSize(a.dtype) == 1 ? "|" : "<");
        op(NONE);
        op(NONE);
        op(NONE);
        integer(-1);
        integer(-1);
        integer(0);
        op(TUPLE);
        op(BUILD);
        op(NEWFALSE);
        bytes({reinterpret_cast<const char*>(a.data.data()), a.data.size()});
        op(TUPLE);
        op(BUILD);
    }
    void write(const PyValue& v)
    {
        switch (v.kind()) {
        case PyValue::Kind::None:
            op(NONE);
            return;
        case PyValue::Kind::Bool:
            op(v.asBool() ? NEWTRUE : NEWFALSE);
            return;
        case PyValue::Kind::Int:
            integer(v.asInt());
            return;
        case PyValue::Kind::Float: {
            op(BINFLOAT);
            const auto bits = byteSwap64(std::bit_cast<std::uint64_t>(v.asNumber()));
            m_out.append(reinterpret_cast<const char*>(&bits), 8);
            return;
        }
        case PyValue::Kind::Str:
            text(v.asStr());
            return;
        case PyValue::Kind::Bytes:
            bytes(v.asBytes());
            return;
        case PyValue::Kind::Tuple: {
            const auto& items = v.items();
            if (items.empty()) {
                op(EMPTY_TUPLE);
                return;
            }
            if (items.size() > 3)
                op(MARK);
            for (const PyValue& item : items)
                write(item);
            op(items.size() == 1   ? TUPLE1
               : items.size() == 2 ? TUPLE2
               : items.size() == 3 ? TUPLE3
                                   : TUPLE);
            return;
        }
        case PyValue::Kind::List:
            op(EMPTY_LIST);
            batched(v.items(), APPEND, APPENDS, [this](const PyValue& item) { write(item); });
            return;
        case PyValue::Kind::Dict:
            op(EMPTY_DICT);
            batched(v.dictItems(), SETITEM, SETITEMS, [this](const PyDictItem& item) {
                write(item.key);
                write(item.value);
            });
            return;
        case PyValue::Kind::Array:
            array(v.asArray());
            return;
        }
    }

    std::string m_out;
};

} // namespace

PyValue readPickle(std::span<const std::byte> data, const PickleLimits& limits)
{
    return Unpickler(data, limits).run();
}

PyValue readPickleFile(const std::filesystem::path& path, const PickleLimits& limits,
                       std::uint64_t maxFileBytes)
{
    const std::string data = readFile(path, maxFileBytes);
    try {
        return readPickle(std::as_bytes(std::span(data)), limits);
    } catch (const FileError&) {
        throw;
    } catch (const Error& e) {
        throw FileError(path, e.what());
    }
}

std::string writePickle(const PyValue& value)
{
    return Pickler().finish(value);
}

} // namespace hp::core
