#pragma once
// Flat byte buffers of plain values (copied as their bytes: numbers, vec3), written and read back in
// the same order: the messages between processes (mpi/grid_domain.hpp) and
// the id-keyed state they gather (scene/id_keyed_state.hpp).
#include <tellin/core/error.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace tellin {

/// Appends the bytes of values.
class byte_writer {
public:
    std::vector<char> data;
    template <class T>
    void put(const T& v) {
        const auto* p = reinterpret_cast<const char*>(&v);
        data.insert(data.end(), p, p + sizeof(T));
    }
    template <class T>
    void put_range(const T* v, std::size_t n) {
        const auto* p = reinterpret_cast<const char*>(v);
        data.insert(data.end(), p, p + n * sizeof(T));
    }
    /// A count, then the values.
    template <class T>
    void put_vector(const std::vector<T>& v) {
        put(std::uint64_t(v.size()));
        put_range(v.data(), v.size());
    }
};

/// Reads them back; a buffer that ends early is an error (the writer and the
/// reader disagree on the layout).
class byte_reader {
public:
    byte_reader(const char* p, std::size_t n) : p_(p), end_(p + n) {}
    explicit byte_reader(const std::vector<char>& v) : byte_reader(v.data(), v.size()) {}
    template <class T>
    T get() {
        T v;
        take(&v, sizeof(T));
        return v;
    }
    template <class T>
    void get_range(T* v, std::size_t n) {
        take(v, n * sizeof(T));
    }
    template <class T>
    std::vector<T> get_vector() {
        std::vector<T> v(std::size_t(get<std::uint64_t>()));
        get_range(v.data(), v.size());
        return v;
    }

private:
    void take(void* out, std::size_t n) {
        if (std::size_t(end_ - p_) < n) throw error("a message ended early (its writer and reader disagree)");
        std::memcpy(out, p_, n);
        p_ += n;
    }
    const char* p_;
    const char* end_;
};

}  // namespace tellin
