// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/io/gao.h"

#include "core/base/error.h"
#include "core/base/files.h"
#include "core/base/text.h"
#include "core/io/pickle.h"
#include "core/io/xz.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace hp::core {
namespace {

const PyValue& field(const PyValue& dict, const char* key)
{
    try {
        return dict.at(key);
    } catch (const Error& e) {
        throw Error(str("GAO frame: ", e.what()));
    }
}

/// A list of ints, or a 1-D integer array, as int64.
std::vector<std::int64_t> intList(const PyValue& value, const char* key)
{
    std::vector<std::int64_t> out;
    if (value.kind() == PyValue::Kind::Array) {
        const NdArray& a = value.asArray();
        if (a.shape.size() != 1)
            throw Error(str(key, ": expected a 1-D array, got shape ", a.shapeText()));
        switch (a.dtype) {
        case DType::UInt8:
            for (const auto v : a.values<std::uint8_t>())
                out.push_back(v);
            return out;
        case DType::Int32:
            for (const auto v : a.values<std::int32_t>())
                out.push_back(v);
            return out;
        case DType::Int64:
            for (const auto v : a.values<std::int64_t>())
                out.push_back(v);
            return out;
        default:
            throw Error(str(key, ": expected an integer array, got ", dtypeCode(a.dtype)));
        }
    }
    try {
        for (const PyValue& item : value.items())
            out.push_back(item.asInt());
    } catch (const Error& e) {
        throw Error(str(key, ": ", e.what()));
    }
    return out;
}

std::vector<int> smallInts(const PyValue& value, const char* key)
{
    std::vector<int> out;
    for (const std::int64_t v : intList(value, key)) {
        if (v < 0 || v > 1000)
            throw Error(str(key, ": value ", v, " is out of range"));
        out.push_back(int(v));
    }
    return out;
}

std::vector<std::vector<int>> graspLists(const PyValue& value, const char* key)
{
    std::vector<std::vector<int>> out;
    for (const PyValue& item : value.items())
        out.push_back(smallInts(item, key));
    return out;
}

std::vector<cv::Mat> maskList(const PyValue& value, const char* key, cv::Size& size)
{
    std::vector<cv::Mat> out;
    for (const PyValue& item : value.items()) {
        const NdArray& a = item.asArray();
        if (a.dtype != DType::UInt8 || a.shape.size() != 2)
            throw Error(str(key, "[", out.size(), "]: expected a 2-D uint8 mask, got ",
                            dtypeCode(a.dtype), " ", a.shapeText()));
        const cv::Size s(int(a.shape[1]), int(a.shape[0]));
        if (s.area() == 0 || a.shape[0] > 1 << 15 || a.shape[1] > 1 << 15)
            throw Error(str(key, "[", out.size(), "]: mask of shape ", a.shapeText()));
        if (size.area() == 0)
            size = s;
        else if (s != size)
            throw Error(str(key, "[", out.size(), "]: mask of shape ", a.shapeText(),
                            " differs from the frame's ", size.height, "x", size.width));
        cv::Mat mask(s, CV_8UC1);
        std::memcpy(mask.data, a.data.data(), a.data.size());
        out.push_back(mask);
    }
    return out;
}

void sameLength(std::size_t a, const char* nameA, std::size_t b, const char* nameB)
{
    if (a != b)
        throw Error(str(a, " ", nameA, " but ", b, " ", nameB));
}

} // namespace

GaoFrame parseGaoFrame(const PyValue& value)
{
    if (value.kind() != PyValue::Kind::Dict)
        throw Error(str("not a GAO frame: expected a dict, got ", value.kindName()));
    GaoFrame f;
    cv::Size size;
    f.masks = maskList(field(value, "masks"), "masks", size);
    f.objectIds = smallInts(field(value, "object_ids"), "object_ids");
    f.tax = graspLists(field(value, "tax"), "tax");
    f.order = intList(field(value, "order"), "order");
    f.ordObjectIds = smallInts(field(value, "ord_object_ids"), "ord_object_ids");
    f.ordTax = graspLists(field(value, "ord_tax"), "ord_tax");
    f.ordMasks = maskList(field(value, "ord_masks"), "ord_masks", size);
    f.orgOrdMasks = maskList(field(value, "org_ord_masks"), "org_ord_masks", size);
    f.origName = field(value, "orig_name").asStr();
    f.origIndex = field(value, "orig_index").asInt();

    sameLength(f.masks.size(), "masks", f.objectIds.size(), "object_ids");
    sameLength(f.masks.size(), "masks", f.tax.size(), "tax lists");
    sameLength(f.masks.size(), "masks", f.order.size(), "order entries");
    sameLength(f.ordObjectIds.size(), "ord_object_ids", f.ordTax.size(), "ord_tax lists");
    sameLength(f.ordObjectIds.size(), "ord_object_ids", f.ordMasks.size(), "ord_masks");
    sameLength(f.ordObjectIds.size(), "ord_object_ids", f.orgOrdMasks.size(), "org_ord_masks");
    std::vector<std::int64_t> sorted = f.order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::int64_t> identity(sorted.size());
    std::iota(identity.begin(), identity.end(), 0);
    if (sorted != identity)
        throw Error("order is not a permutation of the object indices");
    return f;
}

GaoFrame loadGaoFrame(const std::filesystem::path& path)
{
    const std::string compressed = readFile(path, std::uint64_t(256) << 20);
    try {
        const std::string pickle = decompressXz(std::as_bytes(std::span(compressed)));
        return parseGaoFrame(readPickle(std::as_bytes(std::span(pickle))));
    } catch (const Error& e) {
        throw FileError(path, e.what());
    }
}

} // namespace hp::core
