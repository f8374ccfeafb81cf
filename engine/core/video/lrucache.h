// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <unordered_map>
#include <utility>

namespace hp::core {

/// Least-recently-used map from a frame index to a value, bounded by the sum of the values'
/// byte sizes. Inserting evicts the least recently used entries until the total fits; a
/// value larger than the whole budget is not stored. Not thread-safe (FrameCache adds a lock).
template <typename Value>
class LruCache {
public:
    explicit LruCache(std::size_t capacityBytes)
        : m_capacity(capacityBytes)
    {
    }

    /// The value for `key` (now the most recently used) or nullptr. The pointer stays valid
    /// until the next insert(), erase() or clear().
    Value* find(std::int64_t key)
    {
        const auto it = m_map.find(key);
        if (it == m_map.end())
            return nullptr;
        m_order.splice(m_order.begin(), m_order, it->second);
        return &it->second->value;
    }

    bool contains(std::int64_t key) const { return m_map.count(key) != 0; }

    /// Stores `value` (costing `bytes`) under `key`, replacing an existing entry.
    void insert(std::int64_t key, Value value, std::size_t bytes)
    {
        erase(key);
        if (bytes > m_capacity)
            return;
        while (m_bytes + bytes > m_capacity)
            evictOldest();
        m_order.push_front(Entry{key, std::move(value), bytes});
        m_map.emplace(key, m_order.begin());
        m_bytes += bytes;
    }

    void erase(std::int64_t key)
    {
        const auto it = m_map.find(key);
        if (it == m_map.end())
            return;
        m_bytes -= it->second->bytes;
        m_order.erase(it->second);
        m_map.erase(it);
    }

    void clear()
    {
        m_order.clear();
        m_map.clear();
        m_bytes = 0;
    }

    std::size_t size() const noexcept { return m_map.size(); }
    std::size_t bytes() const noexcept { return m_bytes; }
    std::size_t capacity() const noexcept { return m_capacity; }

private:
    struct Entry {
        std::int64_t key;
        Value value;
        std::size_t bytes;
    };

    void evictOldest()
    {
        const Entry& oldest = m_order.back();
        m_bytes -= oldest.bytes;
        m_map.erase(oldest.key);
        m_order.pop_back();
    }

    std::size_t m_capacity;
    std::size_t m_bytes = 0;
    std::list<Entry> m_order; // most recently used first
    std::unordered_map<std::int64_t, typename std::list<Entry>::iterator> m_map;
};

} // namespace hp::core
