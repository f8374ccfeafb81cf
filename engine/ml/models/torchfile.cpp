// SPDX-License-Identifier: GPL-3.0-or-later
#include "ml/models/detail/torchfile.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"

#include <caffe2/serialize/inline_container.h>
#include <torch/csrc/jit/serialization/export.h>
#include <torch/csrc/jit/serialization/pickler.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <optional>
#include <string_view>
#include <unordered_map>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace hp::ml::detail {
namespace {

using Kind = PickleValue::Kind;

// Guards against hostile files; real state dicts are far below these.
constexpr std::size_t kMaxStack = 1 << 20;
constexpr std::size_t kMaxMemo = 1 << 22;
constexpr int kMaxRank = 16;

std::uint16_t le16(const char* p)
{
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
}
std::uint32_t le32(const char* p)
{
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}
std::uint64_t le64(const char* p)
{
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}

// ---- zip container (torch.save writes every record uncompressed) --------------------------

} // namespace

/// The bytes of a torch.save file, in memory (decodeTorchFile) or read piecewise from the
/// file (readTorchFile), so a caller that wants the pickled values reads no tensor data.
class ByteSource {
public:
    explicit ByteSource(fs::path path)
        : m_path(std::move(path))
    {
    }
    virtual ~ByteSource() = default;
    virtual std::uint64_t size() const noexcept = 0;
    /// Copies [offset, offset + n), which the caller checked lies inside size(), to `out`.
    virtual void read(std::uint64_t offset, std::size_t n, char* out) const = 0;
    const fs::path& path() const noexcept { return m_path; }

    std::string readString(std::uint64_t offset, std::size_t n) const
    {
        std::string out(n, '\0');
        read(offset, n, out.data());
        return out;
    }

private:
    fs::path m_path;
};

namespace {

class MemorySource final : public ByteSource {
public:
    MemorySource(std::string bytes, const fs::path& path)
        : ByteSource(path)
        , m_bytes(std::move(bytes))
    {
    }
    std::uint64_t size() const noexcept override { return m_bytes.size(); }
    void read(std::uint64_t offset, std::size_t n, char* out) const override
    {
        if (n > 0)
            std::memcpy(out, m_bytes.data() + offset, n);
    }
    const std::string& bytes() const noexcept { return m_bytes; }

private:
    std::string m_bytes;
};

class FileSource final : public ByteSource {
public:
    FileSource(const fs::path& path, std::uint64_t maxBytes)
        : ByteSource(path)
    {
        m_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (m_fd < 0) {
            std::error_code ec;
            if (!fs::exists(path, ec))
                throw core::FileError(path, "no such file");
            throw core::FileError(path, "cannot open: " + std::string(std::strerror(errno)));
        }
        struct stat st {};
        if (::fstat(m_fd, &st) != 0) {
            const std::string reason = std::string(std::strerror(errno));
            ::close(m_fd);
            throw core::FileError(path, "cannot read size: " + reason);
        }
        if (S_ISDIR(st.st_mode)) {
            ::close(m_fd);
            throw core::FileError(path, "is a folder, expected a file");
        }
        m_size = std::uint64_t(st.st_size);
        if (m_size > maxBytes) {
            ::close(m_fd);
            throw core::FileError(path, core::str("file is ", core::formatBytes(double(m_size)),
                                                  ", over the limit of ",
                                                  core::formatBytes(double(maxBytes))));
        }
    }
    ~FileSource() override { ::close(m_fd); }
    FileSource(const FileSource&) = delete;
    FileSource& operator=(const FileSource&) = delete;

    std::uint64_t size() const noexcept override { return m_size; }
    void read(std::uint64_t offset, std::size_t n, char* out) const override
    {
        while (n > 0) {
            const ssize_t got = ::pread(m_fd, out, n, off_t(offset));
            if (got < 0 && errno == EINTR)
                continue;
            if (got < 0)
                throw core::FileError(path(), "read failed: " + std::string(std::strerror(errno)));
            if (got == 0)
                throw core::FileError(path(), "the file became shorter while being read");
            out += got;
            offset += std::uint64_t(got);
            n -= std::size_t(got);
        }
    }

private:
    int m_fd = -1;
    std::uint64_t m_size = 0;
};

// ---- zip container (torch.save writes every record uncompressed) --------------------------

struct ZipRecord {
    std::uint64_t offset = 0; ///< of the record's data in the file
    std::uint64_t size = 0;
    unsigned method = 0; ///< 0 = stored; anything else is refused when the record is read
};

class ZipArchive {
public:
    explicit ZipArchive(const ByteSource& source)
        : m_source(source)
    {
        parse();
    }

    const std::map<std::string, ZipRecord>& records() const noexcept { return m_records; }

    bool has(const std::string& name) const { return m_records.count(name) > 0; }

    /// Where a stored record's data is, or nullopt when there is no record `name`.
    std::optional<ZipRecord> record(const std::string& name) const
    {
        const auto it = m_records.find(name);
        if (it == m_records.end())
            return std::nullopt;
        if (it->second.method != 0)
            fail(core::str("record ", core::printable(name), " is compressed (method ",
                           it->second.method, "); torch.save writes stored records"));
        return it->second;
    }

    /// The data of record `name` (a small one: data.pkl, byteorder), or nullopt.
    std::optional<std::string> read(const std::string& name) const
    {
        const auto r = record(name);
        if (!r)
            return std::nullopt;
        return m_source.readString(r->offset, std::size_t(r->size));
    }

private:
    [[noreturn]] void fail(const std::string& reason) const
    {
        throw core::FileError(m_source.path(), "damaged zip container: " + reason);
    }

    void check(std::uint64_t offset, std::uint64_t size) const
    {
        if (offset > m_source.size() || size > m_source.size() - offset)
            fail(core::str("reads ", size, " bytes at offset ", offset, " past the end (",
                           m_source.size(), " bytes)"));
    }

    std::string at(std::uint64_t offset, std::uint64_t size) const
    {
        check(offset, size);
        return m_source.readString(offset, std::size_t(size));
    }

    void parse()
    {
        constexpr std::size_t kEocdSize = 22;
        const std::uint64_t total = m_source.size();
        if (total < kEocdSize)
            fail("too short");
        // The end-of-central-directory record sits at the end, before an optional comment.
        const std::uint64_t tailStart = total > kEocdSize + 65535 ? total - kEocdSize - 65535 : 0;
        const std::string tail = at(tailStart, total - tailStart);
        std::size_t eocd = std::string::npos;
        for (std::size_t pos = tail.size() - kEocdSize + 1; pos-- > 0;) {
            if (le32(tail.data() + pos) == 0x06054b50) {
                eocd = pos;
                break;
            }
        }
        if (eocd == std::string::npos)
            fail("no end-of-central-directory record (truncated file?)");
        const char* e = tail.data() + eocd;
        std::uint64_t count = le16(e + 10);
        std::uint64_t cdSize = le32(e + 12);
        std::uint64_t cdOffset = le32(e + 16);
        if (eocd >= 20 && le32(tail.data() + eocd - 20) == 0x07064b50) {
            const std::uint64_t z64 = le64(tail.data() + eocd - 20 + 8);
            const std::string z = at(z64, 56);
            if (le32(z.data()) != 0x06064b50)
                fail("bad zip64 end-of-central-directory record");
            count = le64(z.data() + 32);
            cdSize = le64(z.data() + 40);
            cdOffset = le64(z.data() + 48);
        }
        const std::string directory = at(cdOffset, cdSize);
        const char* cd = directory.data();
        std::uint64_t pos = 0;
        for (std::uint64_t i = 0; i < count; ++i) {
            if (pos + 46 > cdSize || le32(cd + pos) != 0x02014b50)
                fail(core::str("central directory entry ", i, " is malformed"));
            const char* h = cd + pos;
            const unsigned method = le16(h + 10);
            std::uint64_t compSize = le32(h + 20);
            std::uint64_t size = le32(h + 24);
            const unsigned nameLen = le16(h + 28);
            const unsigned extraLen = le16(h + 30);
            const unsigned commentLen = le16(h + 32);
            std::uint64_t localOffset = le32(h + 42);
            if (pos + 46 + nameLen + extraLen + commentLen > cdSize)
                fail(core::str("central directory entry ", i, " runs past the directory"));
            std::string name(h + 46, nameLen);
            readZip64Extra(std::string_view(h + 46 + nameLen, extraLen), size, compSize,
                           localOffset);
            pos += 46 + nameLen + extraLen + commentLen;
            const std::string local = at(localOffset, 30);
            if (le32(local.data()) != 0x04034b50)
                fail(core::str("record ", core::printable(name), " has no local header"));
            const std::uint64_t dataOffset =
                localOffset + 30 + le16(local.data() + 26) + le16(local.data() + 28);
            if (method == 0 && compSize != size)
                fail(core::str("record ", core::printable(name), " has inconsistent sizes"));
            check(dataOffset, compSize);
            m_records[std::move(name)] = ZipRecord{dataOffset, compSize, method};
        }
    }

    void readZip64Extra(std::string_view extra, std::uint64_t& size, std::uint64_t& compSize,
                        std::uint64_t& offset) const
    {
        std::size_t pos = 0;
        while (pos + 4 <= extra.size()) {
            const unsigned id = le16(extra.data() + pos);
            const unsigned len = le16(extra.data() + pos + 2);
            if (pos + 4 + len > extra.size())
                break;
            if (id == 0x0001) {
                const char* p = extra.data() + pos + 4;
                std::size_t used = 0;
                auto take = [&](std::uint64_t& field) {
                    if (field == 0xFFFFFFFFu && used + 8 <= len) {
                        field = le64(p + used);
                        used += 8;
                    }
                };
                take(size);
                take(compSize);
                take(offset);
            }
            pos += 4 + len;
        }
    }

    const ByteSource& m_source;
    std::map<std::string, ZipRecord> m_records;
};

// ---- pickle machine -----------------------------------------------------------------------

PickleValue makeInt(std::int64_t v)
{
    PickleValue p;
    p.kind = Kind::Int;
    p.integer = v;
    return p;
}
PickleValue makeBool(bool v)
{
    PickleValue p;
    p.kind = Kind::Bool;
    p.integer = v ? 1 : 0;
    return p;
}
PickleValue makeText(Kind kind, std::string text)
{
    PickleValue p;
    p.kind = kind;
    p.text = std::move(text);
    return p;
}
PickleValue makeSequence(Kind kind, std::vector<PickleValue> items = {})
{
    PickleValue p;
    p.kind = kind;
    p.items = std::make_shared<std::vector<PickleValue>>(std::move(items));
    return p;
}
PickleValue makeDict()
{
    PickleValue p;
    p.kind = Kind::Dict;
    p.entries = std::make_shared<std::vector<std::pair<PickleValue, PickleValue>>>();
    return p;
}

torch::Dtype storageDtype(const std::string& type, const fs::path& path)
{
    static const std::map<std::string, torch::Dtype> kTypes = {
        {"torch.FloatStorage", torch::kFloat}, {"torch.DoubleStorage", torch::kDouble},
        {"torch.HalfStorage", torch::kHalf},   {"torch.BFloat16Storage", torch::kBFloat16},
        {"torch.LongStorage", torch::kLong},   {"torch.IntStorage", torch::kInt},
        {"torch.ShortStorage", torch::kShort}, {"torch.CharStorage", torch::kChar},
        {"torch.ByteStorage", torch::kByte},   {"torch.BoolStorage", torch::kBool},
    };
    const auto it = kTypes.find(type);
    if (it == kTypes.end())
        throw core::FileError(path, "unsupported storage type " + core::printable(type));
    return it->second;
}

/// Runs one pickle program. Storages are resolved through `storages` (keyed by the
/// persistent id's key) so the legacy format can fill them after the pickle has been read.
class Unpickler {
public:
    Unpickler(std::string_view bytes, std::size_t start, const fs::path& path,
              std::map<std::string, std::shared_ptr<PickleStorage>>& storages)
        : m_bytes(bytes)
        , m_pos(start)
        , m_path(path)
        , m_storages(storages)
    {
    }

    PickleValue run()
    {
        for (;;) {
            const std::size_t opPos = m_pos;
            const unsigned char op = std::uint8_t(*take(1));
            if (op == '.') {
                if (m_stack.size() != 1)
                    fail(opPos, "STOP with an unbalanced stack");
                return pop(opPos);
            }
            step(op, opPos);
        }
    }

    std::size_t position() const noexcept { return m_pos; }

private:
    [[noreturn]] void fail(std::size_t offset, const std::string& reason) const
    {
        throw core::FileError(m_path, core::str("pickle data at byte ", offset, ": ", reason));
    }

    const char* take(std::size_t n)
    {
        if (n > m_bytes.size() - m_pos)
            fail(m_pos, core::str("truncated (needs ", n, " more bytes)"));
        const char* p = m_bytes.data() + m_pos;
        m_pos += n;
        return p;
    }

    void push(PickleValue v, std::size_t at)
    {
        if (m_stack.size() >= kMaxStack)
            fail(at, "stack too deep");
        m_stack.push_back(std::move(v));
    }

    PickleValue pop(std::size_t at)
    {
        if (m_stack.size() <= (m_marks.empty() ? 0 : m_marks.back()))
            fail(at, "stack underflow");
        PickleValue v = std::move(m_stack.back());
        m_stack.pop_back();
        return v;
    }

    std::vector<PickleValue> popMark(std::size_t at)
    {
        if (m_marks.empty())
            fail(at, "no MARK on the stack");
        const std::size_t mark = m_marks.back();
        m_marks.pop_back();
        std::vector<PickleValue> items(std::make_move_iterator(m_stack.begin() + long(mark)),
                                       std::make_move_iterator(m_stack.end()));
        m_stack.resize(mark);
        return items;
    }

    PickleValue& top(std::size_t at)
    {
        if (m_stack.size() <= (m_marks.empty() ? 0 : m_marks.back()))
            fail(at, "stack underflow");
        return m_stack.back();
    }

    void memoPut(std::uint64_t index, std::size_t at)
    {
        if (index >= kMaxMemo)
            fail(at, "memo index too large");
        m_memo[index] = top(at);
    }

    PickleValue memoGet(std::uint64_t index, std::size_t at) const
    {
        const auto it = m_memo.find(index);
        if (it == m_memo.end())
            fail(at, core::str("memo entry ", index, " is not defined"));
        return it->second;
    }

    std::string takeString(std::uint64_t length)
    {
        const char* p = take(length);
        return std::string(p, length);
    }

    static std::int64_t decodeLong(const char* p, std::size_t n)
    {
        // Little-endian two's complement of n bytes; values beyond int64 are refused earlier.
        std::uint64_t v = 0;
        for (std::size_t i = 0; i < n; ++i)
            v |= std::uint64_t(std::uint8_t(p[i])) << (8 * i);
        if (n > 0 && n < 8 && (std::uint8_t(p[n - 1]) & 0x80))
            v |= ~std::uint64_t(0) << (8 * n);
        return std::int64_t(v);
    }

    void setItems(PickleValue& dict, std::vector<PickleValue>& kv, std::size_t at)
    {
        if (kv.size() % 2 != 0)
            fail(at, "SETITEMS with an odd number of values");
        if (dict.kind == Kind::Object)
            return; // an unmodelled dict subclass: its items are not needed
        if (dict.kind != Kind::Dict)
            fail(at, "SETITEM on a value that is not a dict");
        for (std::size_t i = 0; i < kv.size(); i += 2)
            dict.entries->emplace_back(std::move(kv[i]), std::move(kv[i + 1]));
    }

    void appendItems(PickleValue& list, std::vector<PickleValue>& values, std::size_t at)
    {
        if (list.kind == Kind::Object)
            return;
        if (list.kind != Kind::List)
            fail(at, "APPEND on a value that is not a list");
        for (auto& v : values)
            list.items->push_back(std::move(v));
    }

    std::vector<std::int64_t> intTuple(const PickleValue& v, const char* what, std::size_t at)
    {
        if ((v.kind != Kind::Tuple && v.kind != Kind::List) || v.items->size() > kMaxRank)
            fail(at, core::str("tensor ", what, " is not a tuple of at most ", kMaxRank, " ints"));
        std::vector<std::int64_t> out;
        for (const auto& item : *v.items) {
            if (item.kind != Kind::Int)
                fail(at, core::str("tensor ", what, " holds a non-integer"));
            out.push_back(item.integer);
        }
        return out;
    }

    PickleValue rebuildTensor(const std::vector<PickleValue>& args, std::size_t at)
    {
        if (args.size() < 4 || args[0].kind != Kind::Storage || args[1].kind != Kind::Int)
            fail(at, "malformed _rebuild_tensor arguments");
        auto t = std::make_shared<PickleTensor>();
        t->storage = args[0].storage;
        t->offset = args[1].integer;
        t->sizes = intTuple(args[2], "size", at);
        t->strides = intTuple(args[3], "stride", at);
        if (t->sizes.size() != t->strides.size())
            fail(at, "tensor size and stride have different ranks");
        // Every element must lie inside the storage: offset + sum((size-1)*stride) < numel.
        if (t->offset < 0)
            fail(at, "negative storage offset");
        std::int64_t last = t->offset;
        bool empty = false;
        for (std::size_t d = 0; d < t->sizes.size(); ++d) {
            if (t->sizes[d] < 0 || t->strides[d] < 0 || t->sizes[d] > (std::int64_t(1) << 40) ||
                t->strides[d] > (std::int64_t(1) << 40))
                fail(at, "tensor size or stride out of range");
            if (t->sizes[d] == 0)
                empty = true;
            else
                last += (t->sizes[d] - 1) * t->strides[d];
        }
        if (!empty && last >= t->storage->numel)
            fail(at, core::str("tensor reaches element ", last, " of a storage of ",
                               t->storage->numel));
        PickleValue v;
        v.kind = Kind::Tensor;
        v.tensor = std::move(t);
        return v;
    }

    PickleValue reduce(const PickleValue& callable, PickleValue args, std::size_t at)
    {
        if (args.kind != Kind::Tuple)
            fail(at, "REDUCE arguments are not a tuple");
        const auto& a = *args.items;
        if (callable.kind != Kind::Global) {
            PickleValue object = makeText(Kind::Object, "?");
            return object;
        }
        const std::string& name = callable.text;
        if (name == "torch._utils._rebuild_tensor_v2" || name == "torch._utils._rebuild_tensor")
            return rebuildTensor(a, at);
        if (name == "torch._utils._rebuild_parameter" ||
            name == "torch._utils._rebuild_parameter_with_state") {
            if (a.empty() || a[0].kind != Kind::Tensor)
                fail(at, "malformed _rebuild_parameter arguments");
            return a[0];
        }
        if (name == "collections.OrderedDict") {
            PickleValue dict = makeDict();
            if (!a.empty() && (a[0].kind == Kind::List || a[0].kind == Kind::Tuple)) {
                for (const auto& pair : *a[0].items) {
                    if ((pair.kind != Kind::Tuple && pair.kind != Kind::List) ||
                        pair.items->size() != 2)
                        fail(at, "OrderedDict items are not pairs");
                    dict.entries->emplace_back((*pair.items)[0], (*pair.items)[1]);
                }
            }
            return dict;
        }
        if (name.starts_with("torch.jit._pickle.build_") ||
            name == "torch.jit._pickle.restore_type_tag") {
            if (a.empty())
                fail(at, core::str(name, " without arguments"));
            return a[0];
        }
        if (name.starts_with("torch._utils._rebuild_") || name.starts_with("torch._tensor."))
            fail(at, "unsupported tensor kind " + core::printable(name) +
                         " (quantized or sparse tensors are not supported)");
        return makeText(Kind::Object, name);
    }

    PickleValue persistentLoad(const PickleValue& pid, std::size_t at)
    {
        if (pid.kind != Kind::Tuple || pid.items->empty())
            fail(at, "persistent id is not a tuple");
        const auto& p = *pid.items;
        if (p[0].kind != Kind::String || p[0].text != "storage") {
            if (p[0].kind == Kind::String && p[0].text == "module")
                fail(at, "the file pickles a whole nn.Module; save model.state_dict() instead");
            fail(at, "unknown persistent id");
        }
        if (p.size() < 5 || p[1].kind != Kind::Global || p[2].kind != Kind::String ||
            p[4].kind != Kind::Int || p[4].integer < 0)
            fail(at, "malformed storage id");
        if (p.size() > 5 && p[5].kind != Kind::None)
            fail(at, "storage views (torch < 0.4 files) are not supported");
        auto& slot = m_storages[p[2].text];
        if (!slot) {
            slot = std::make_shared<PickleStorage>();
            slot->key = p[2].text;
            slot->dtype = storageDtype(p[1].text, m_path);
            slot->numel = p[4].integer;
        } else if (slot->numel != p[4].integer) {
            fail(at, "storage " + core::printable(p[2].text) + " declared with two sizes");
        }
        PickleValue v;
        v.kind = Kind::Storage;
        v.storage = slot;
        return v;
    }

    void step(unsigned char op, std::size_t at)
    {
        switch (op) {
        case 0x80: // PROTO
            take(1);
            return;
        case 0x95: // FRAME
            take(8);
            return;
        case '(': // MARK
            m_marks.push_back(m_stack.size());
            return;
        case 'N':
            return push(PickleValue{}, at);
        case 0x88:
            return push(makeBool(true), at);
        case 0x89:
            return push(makeBool(false), at);
        case 'J':
            return push(makeInt(std::int32_t(le32(take(4)))), at);
        case 'K':
            return push(makeInt(std::uint8_t(*take(1))), at);
        case 'M':
            return push(makeInt(le16(take(2))), at);
        case 0x8a: { // LONG1
            const std::size_t n = std::uint8_t(*take(1));
            if (n > 8)
                fail(at, "integer wider than 64 bits");
            return push(makeInt(decodeLong(take(n), n)), at);
        }
        case 0x8b: { // LONG4
            const std::uint32_t n = le32(take(4));
            if (n > 8)
                fail(at, "integer wider than 64 bits");
            return push(makeInt(decodeLong(take(n), n)), at);
        }
        case 'G': { // BINFLOAT, big-endian double
            const char* p = take(8);
            std::uint64_t bits = 0;
            for (int i = 0; i < 8; ++i)
                bits = (bits << 8) | std::uint8_t(p[i]);
            PickleValue v;
            v.kind = Kind::Float;
            std::memcpy(&v.real, &bits, 8);
            return push(std::move(v), at);
        }
        case 'X': // BINUNICODE
            return push(makeText(Kind::String, takeString(le32(take(4)))), at);
        case 0x8c: // SHORT_BINUNICODE
            return push(makeText(Kind::String, takeString(std::uint8_t(*take(1)))), at);
        case 0x8d: // BINUNICODE8
            return push(makeText(Kind::String, takeString(le64(take(8)))), at);
        case 'T': // BINSTRING
            return push(makeText(Kind::Bytes, takeString(le32(take(4)))), at);
        case 'U': // SHORT_BINSTRING
            return push(makeText(Kind::Bytes, takeString(std::uint8_t(*take(1)))), at);
        case 'B': // BINBYTES
            return push(makeText(Kind::Bytes, takeString(le32(take(4)))), at);
        case 'C': // SHORT_BINBYTES
            return push(makeText(Kind::Bytes, takeString(std::uint8_t(*take(1)))), at);
        case 0x8e: // BINBYTES8
            return push(makeText(Kind::Bytes, takeString(le64(take(8)))), at);
        case ')':
            return push(makeSequence(Kind::Tuple), at);
        case ']':
            return push(makeSequence(Kind::List), at);
        case '}':
            return push(makeDict(), at);
        case 't':
            return push(makeSequence(Kind::Tuple, popMark(at)), at);
        case 'l': // LIST
            return push(makeSequence(Kind::List, popMark(at)), at);
        case 'd': { // DICT
            auto kv = popMark(at);
            PickleValue dict = makeDict();
            setItems(dict, kv, at);
            return push(std::move(dict), at);
        }
        case 0x85:
        case 0x86:
        case 0x87: {
            const std::size_t n = op - 0x84;
            std::vector<PickleValue> items(n);
            for (std::size_t i = n; i-- > 0;)
                items[i] = pop(at);
            return push(makeSequence(Kind::Tuple, std::move(items)), at);
        }
        case 'q':
            return memoPut(std::uint8_t(*take(1)), at);
        case 'r':
            return memoPut(le32(take(4)), at);
        case 0x94:
            return memoPut(m_memo.size(), at);
        case 'h':
            return push(memoGet(std::uint8_t(*take(1)), at), at);
        case 'j':
            return push(memoGet(le32(take(4)), at), at);
        case 'c': { // GLOBAL "module\nname\n"
            std::string module = readLine(at);
            std::string name = readLine(at);
            return push(makeText(Kind::Global, module + "." + name), at);
        }
        case 0x93: { // STACK_GLOBAL
            PickleValue name = pop(at);
            PickleValue module = pop(at);
            if (!name.isString() || !module.isString())
                fail(at, "STACK_GLOBAL needs two strings");
            return push(makeText(Kind::Global, module.text + "." + name.text), at);
        }
        case 'R': {
            PickleValue args = pop(at);
            PickleValue callable = pop(at);
            return push(reduce(callable, std::move(args), at), at);
        }
        case 0x81: { // NEWOBJ
            PickleValue args = pop(at);
            PickleValue cls = pop(at);
            return push(makeText(Kind::Object, cls.kind == Kind::Global ? cls.text : "?"), at);
        }
        case 'b': // BUILD: object state is not modelled (OrderedDict _metadata, ...)
            pop(at);
            top(at);
            return;
        case 's': {
            PickleValue value = pop(at);
            PickleValue key = pop(at);
            std::vector<PickleValue> kv{std::move(key), std::move(value)};
            return setItems(top(at), kv, at);
        }
        case 'u': {
            auto kv = popMark(at);
            return setItems(top(at), kv, at);
        }
        case 'a': {
            std::vector<PickleValue> v{pop(at)};
            return appendItems(top(at), v, at);
        }
        case 'e': {
            auto values = popMark(at);
            return appendItems(top(at), values, at);
        }
        case 'Q': { // BINPERSID
            PickleValue pid = pop(at);
            return push(persistentLoad(pid, at), at);
        }
        case '0': // POP
            pop(at);
            return;
        case '2': // DUP
            return push(top(at), at);
        default:
            fail(at, core::str("unsupported pickle opcode 0x", std::hex, int(op)));
        }
    }

    std::string readLine(std::size_t at)
    {
        const std::size_t end = m_bytes.find('\n', m_pos);
        if (end == std::string_view::npos || end - m_pos > 256)
            fail(at, "malformed GLOBAL");
        std::string line(m_bytes.substr(m_pos, end - m_pos));
        m_pos = end + 1;
        return line;
    }

    std::string_view m_bytes;
    std::size_t m_pos;
    const fs::path& m_path;
    std::map<std::string, std::shared_ptr<PickleStorage>>& m_storages;
    std::vector<PickleValue> m_stack;
    std::vector<std::size_t> m_marks;
    std::unordered_map<std::uint64_t, PickleValue> m_memo;
};

/// Records where `storage`'s bytes are; they are read when a tensor first needs them.
void locateStorage(PickleStorage& storage, std::uint64_t offset, std::uint64_t size,
                   const std::shared_ptr<const ByteSource>& source)
{
    const std::uint64_t element = c10::elementSize(storage.dtype);
    if (std::uint64_t(storage.numel) > size / element ||
        std::uint64_t(storage.numel) * element != size)
        throw core::FileError(source->path(),
                              core::str("storage ", core::printable(storage.key), " has ", size,
                                        " bytes, expected ", storage.numel, " elements of ",
                                        element, " bytes"));
    storage.source = source;
    storage.offset = offset;
}

TorchFile decodeZip(const std::shared_ptr<const ByteSource>& source)
{
    const fs::path& path = source->path();
    ZipArchive zip(*source);
    std::string prefix;
    for (const auto& [name, record] : zip.records()) {
        if (name.ends_with("data.pkl") && (name == "data.pkl" || name.ends_with("/data.pkl"))) {
            prefix = name.substr(0, name.size() - std::string_view("data.pkl").size());
            break;
        }
    }
    bool torchScript = zip.has(prefix + "constants.pkl");
    for (const auto& [name, record] : zip.records())
        torchScript = torchScript || name.starts_with(prefix + "code/");
    if (torchScript)
        throw core::FileError(path, "is a TorchScript archive (torch.jit.save), not a state "
                                    "dict; save model.state_dict() with torch.save");
    if (!zip.has(prefix + "data.pkl"))
        throw core::FileError(path, "zip file without data.pkl: not written by torch.save");
    if (const auto order = zip.read(prefix + "byteorder"); order && *order != "little")
        throw core::FileError(path, "big-endian tensors are not supported");
    const std::string pickle = *zip.read(prefix + "data.pkl");
    std::map<std::string, std::shared_ptr<PickleStorage>> storages;
    Unpickler unpickler(pickle, 0, path, storages);
    TorchFile file{path, unpickler.run()};
    for (auto& [key, storage] : storages) {
        const auto data = zip.record(prefix + "data/" + key);
        if (!data)
            throw core::FileError(path, "missing tensor record data/" + core::printable(key));
        locateStorage(*storage, data->offset, data->size, source);
    }
    return file;
}

TorchFile decodeLegacy(const std::shared_ptr<const MemorySource>& source)
{
    const fs::path& path = source->path();
    const std::string& bytes = source->bytes();
    // magic number, protocol version, system info, the object, the storage keys, then each
    // storage as int64 element count + raw bytes (torch/serialization.py, _legacy_save).
    std::map<std::string, std::shared_ptr<PickleStorage>> storages;
    std::size_t pos = 0;
    auto next = [&]() {
        Unpickler u(bytes, pos, path, storages);
        PickleValue v = u.run();
        pos = u.position();
        return v;
    };
    // The 80-bit magic number 0x1950a86a20f9469cfc6c, pickled as LONG1, is checked as bytes.
    static constexpr unsigned char kMagic[] = {0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c, 0x46,
                                               0xf9, 0x20, 0x6a, 0xa8, 0x50, 0x19, 0x2e};
    if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
        throw core::FileError(path, "not a PyTorch file (expected the output of torch.save)");
    pos = sizeof(kMagic);
    const PickleValue protocol = next();
    if (protocol.kind != Kind::Int || protocol.integer != 1001)
        throw core::FileError(path, "unsupported legacy torch.save protocol");
    const PickleValue sysInfo = next();
    if (const PickleValue* little = sysInfo.find("little_endian");
        little && little->kind == Kind::Bool && little->integer == 0)
        throw core::FileError(path, "big-endian tensors are not supported");
    TorchFile file{path, next()};
    const PickleValue keys = next();
    if (keys.kind != Kind::List)
        throw core::FileError(path, "legacy file without a storage key list");
    for (const auto& key : *keys.items) {
        if (!key.isString() || !storages.count(key.text))
            throw core::FileError(path, "legacy storage list names an unknown storage");
        PickleStorage& storage = *storages[key.text];
        if (bytes.size() - pos < 8)
            throw core::FileError(path, "truncated in storage " + core::printable(key.text));
        const std::int64_t numel = std::int64_t(le64(bytes.data() + pos));
        pos += 8;
        if (numel != storage.numel)
            throw core::FileError(path, "storage " + core::printable(key.text) +
                                            " has a different size than declared");
        const std::size_t n = std::size_t(numel) * c10::elementSize(storage.dtype);
        if (bytes.size() - pos < n)
            throw core::FileError(path, "truncated in storage " + core::printable(key.text));
        locateStorage(storage, pos, n, source);
        pos += n;
    }
    return file;
}

} // namespace

const PickleValue* PickleValue::find(std::string_view key) const
{
    if (kind != Kind::Dict)
        return nullptr;
    for (const auto& [k, v] : *entries)
        if (k.kind == Kind::String && k.text == key)
            return &v;
    return nullptr;
}

namespace {

const PickleTensor& located(const fs::path& path, const PickleValue& value, std::string_view what)
{
    if (value.kind != Kind::Tensor)
        throw core::FileError(path, core::str(what, " is not a tensor"));
    if (!value.tensor->storage->source)
        throw core::FileError(path, core::str(what, ": tensor data missing"));
    return *value.tensor;
}

/// True when the view is its whole storage in row-major order (a saved parameter).
bool coversStorage(const PickleTensor& t)
{
    std::int64_t expected = 1;
    for (std::size_t d = t.sizes.size(); d-- > 0;) {
        if (t.sizes[d] != 1 && t.strides[d] != expected)
            return false;
        expected *= t.sizes[d];
    }
    return t.offset == 0 && expected == t.storage->numel;
}

} // namespace

torch::Tensor TorchFile::tensor(const PickleValue& value, std::string_view what) const
{
    const PickleTensor& t = located(path, value, what);
    PickleStorage& storage = *t.storage;
    const auto options = torch::TensorOptions().dtype(storage.dtype);
    const std::size_t bytes = std::size_t(storage.numel) * c10::elementSize(storage.dtype);
    if (!storage.data.defined() && coversStorage(t)) {
        // The common case reads the record straight into the result: one copy.
        torch::Tensor out = torch::empty(t.sizes, options);
        storage.source->read(storage.offset, bytes, static_cast<char*>(out.data_ptr()));
        return out;
    }
    if (!storage.data.defined()) {
        storage.data = torch::empty({storage.numel}, options);
        storage.source->read(storage.offset, bytes, static_cast<char*>(storage.data.data_ptr()));
    }
    return storage.data.as_strided(t.sizes, t.strides, t.offset)
        .clone(torch::MemoryFormat::Contiguous);
}

std::string TorchFile::blob(const PickleValue& value, std::string_view what) const
{
    const PickleTensor& t = located(path, value, what);
    if (t.storage->dtype != torch::kUInt8 || t.sizes.size() != 1 ||
        (t.sizes[0] > 1 && t.strides[0] != 1))
        throw core::FileError(path, core::str(what, " is not a byte tensor"));
    return t.storage->source->readString(t.storage->offset + std::uint64_t(t.offset),
                                         std::size_t(t.sizes[0]));
}

TorchFile decodeTorchFile(std::string bytes, const fs::path& path)
{
    const auto source = std::make_shared<const MemorySource>(std::move(bytes), path);
    const std::string& b = source->bytes();
    if (b.size() >= 4 && b.compare(0, 4, "PK\x03\x04") == 0)
        return decodeZip(source);
    if (b.size() >= 2 && std::uint8_t(b[0]) == 0x80 && std::uint8_t(b[1]) == 0x02)
        return decodeLegacy(source);
    throw core::FileError(path, "not a PyTorch file (expected the output of torch.save)");
}

TorchFile readTorchFile(const fs::path& path, std::uint64_t maxBytes)
{
    auto file = std::make_shared<const FileSource>(path, maxBytes);
    char magic[4] = {};
    if (file->size() >= 4)
        file->read(0, 4, magic);
    if (std::memcmp(magic, "PK\x03\x04", 4) == 0)
        return decodeZip(file);
    // The legacy stream is read whole (only old Python files use it).
    return decodeTorchFile(core::readFile(path, maxBytes), path);
}

void writeTorchFile(const fs::path& file, const c10::IValue& value)
{
    std::string pickle;
    torch::jit::Pickler pickler(
        [&pickle](const char* data, std::size_t size) { pickle.append(data, size); });
    pickler.protocol();
    pickler.pushIValue(value);
    pickler.stop();

    core::AtomicFileWriter out(file);
    // No exception may cross the zip writer (C code inside LibTorch): the first failure is
    // kept, later writes are dropped, and it is rethrown once the writer is done.
    std::exception_ptr failure;
    caffe2::serialize::PyTorchStreamWriter writer(
        [&out, &failure](const void* data, std::size_t size) -> std::size_t {
            if (!failure) {
                try {
                    out.write(std::string_view(static_cast<const char*>(data), size));
                } catch (...) {
                    failure = std::current_exception();
                }
            }
            return size;
        });
    torch::jit::writeArchiveAndTensors("data", pickle.data(), pickle.size(), pickler.tensorData(),
                                       writer);
    if (!writer.finalized())
        writer.writeEndOfFile();
    if (failure)
        std::rethrow_exception(failure);
    out.commit();
}

c10::impl::GenericDict tensorDict(const NamedTensors& tensors)
{
    c10::impl::GenericDict dict(c10::StringType::get(), c10::TensorType::get());
    for (const auto& [name, tensor] : tensors)
        dict.insert(name, tensor.detach().cpu().contiguous());
    return dict;
}

const PickleValue& requiredField(const TorchFile& file, std::string_view key,
                                 PickleValue::Kind kind)
{
    const PickleValue* v = file.root.find(key);
    if (!v || v->kind != kind)
        throw core::FileError(
            file.path, core::str("checkpoint field '", key, "' is missing or has the wrong type"));
    return *v;
}

torch::Tensor byteView(std::string_view bytes)
{
    return torch::from_blob(const_cast<char*>(bytes.data()), {std::int64_t(bytes.size())},
                            torch::kUInt8);
}

NamedTensors namedTensors(const TorchFile& file, const PickleValue& dict, std::string_view what)
{
    if (!dict.isDict())
        throw core::FileError(file.path, core::str(what, " is not a dict"));
    NamedTensors out;
    for (const auto& [key, value] : *dict.entries) {
        if (!key.isString())
            throw core::FileError(file.path, core::str(what, " has a key that is not a string"));
        if (value.isTensor())
            out.emplace_back(key.text, file.tensor(value, key.text));
    }
    return out;
}

NamedTensors readStateDict(const fs::path& path)
{
    const TorchFile file = readTorchFile(path);
    const PickleValue* dict = &file.root;
    for (const char* wrapper : {"state_dict", "model"})
        if (const PickleValue* inner = file.root.find(wrapper); inner && inner->isDict())
            dict = inner;
    NamedTensors tensors = namedTensors(file, *dict, "the state dict");
    if (tensors.empty())
        throw core::FileError(path, "holds no tensors (expected a state dict)");
    const bool wrapped = std::all_of(tensors.begin(), tensors.end(), [](const auto& kv) {
        return kv.first.starts_with("module.");
    });
    if (wrapped)
        for (auto& kv : tensors)
            kv.first.erase(0, std::string_view("module.").size());
    return tensors;
}

} // namespace hp::ml::detail
