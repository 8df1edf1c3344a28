#pragma once
// Structure-of-arrays particle storage.
//
// Rotation fields (angular velocity, torque, inverse inertia) exist only when
// the scene has friction somewhere: particle_store<false> carries no such
// arrays at all (see tests/unit/particles/store.cpp).
//
// Layout is ready for MPI domain decomposition: particles [0, local_count())
// are owned, [local_count(), size()) are ghosts copied from neighbours. Every
// per-particle array is permuted and resized through one function
// (for_each_field), so migration, sorting and removal cannot forget a field.
#include <tellin/core/bytes.hpp>
#include <tellin/core/error.hpp>
#include <tellin/core/types.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <type_traits>
#include <vector>

namespace tellin {

namespace detail {
template <bool Rotation>
struct rotation_fields {
    std::vector<vec3> w;            // angular velocity (rad/s)
    std::vector<vec3> t;            // torque (N m)
    std::vector<real> inv_inertia;  // 1 / (2/5 m r^2) for a solid sphere
    template <class F>
    void for_each(F&& f) {
        f("angular_velocity", w);
        f("torque", t);
        f("inv_inertia", inv_inertia);
    }
};
template <>
struct rotation_fields<false> {
    template <class F>
    void for_each(F&&) {}
};
}  // namespace detail

template <bool Rotation>
class particle_store {
public:
    static constexpr bool has_rotation = Rotation;

    std::vector<vec3> x;       // position (m)
    std::vector<vec3> v;       // velocity (m/s)
    std::vector<vec3> f;       // force (N)
    std::vector<real> radius;  // (m)
    std::vector<real> mass;    // (kg)
    std::vector<real> inv_mass;
    std::vector<particle_id> id;
    [[no_unique_address]] detail::rotation_fields<Rotation> rot;

    [[nodiscard]] std::size_t size() const { return x.size(); }
    [[nodiscard]] std::size_t local_count() const { return n_local_; }
    [[nodiscard]] std::size_t ghost_count() const { return size() - n_local_; }
    [[nodiscard]] particle_id next_id() const { return next_id_; }
    void set_next_id(particle_id n) { next_id_ = n; }

    /// Apply f to every per-particle array (used for resize, permutation,
    /// removal, checkpoint I/O and, later, MPI packing).
    /// fn(name, array); the names are the HDF5 dataset names.
    template <class F>
    void for_each_field(F&& fn) {
        fn("position", x);
        fn("velocity", v);
        fn("force", f);
        fn("radius", radius);
        fn("mass", mass);
        fn("inv_mass", inv_mass);
        fn("id", id);
        rot.for_each(fn);
    }

    /// Add one owned particle (a solid sphere of density rho). Ghosts, if
    /// any, must be cleared first: owned particles always precede ghosts.
    std::size_t add(const vec3& pos, const vec3& vel, real r, real rho) {
        if (ghost_count() != 0) throw error("particle_store::add with ghosts present");
        require_positive("particle radius", r);
        require_positive("particle density", rho);
        const real m = rho * real(4.0 / 3.0) * std::numbers::pi * r * r * r;
        x.push_back(pos);
        v.push_back(vel);
        f.push_back(vec3::Zero());
        radius.push_back(r);
        mass.push_back(m);
        inv_mass.push_back(1 / m);
        id.push_back(next_id_++);
        if constexpr (Rotation) {
            rot.w.push_back(vec3::Zero());
            rot.t.push_back(vec3::Zero());
            rot.inv_inertia.push_back(1 / (real(0.4) * m * r * r));
        }
        return n_local_++;
    }

    /// Hold particle i where it is: contacts and the field no longer move or
    /// turn it (zero inverse mass and inertia, zero velocity), while it still
    /// pushes on its neighbours, its own mass in their effective mass. A rough
    /// floor of glued grains is the use (examples/column_collapse).
    void fix(std::size_t i) {
        v[i].setZero();
        inv_mass[i] = 0;
        if constexpr (Rotation) {
            rot.w[i].setZero();
            rot.inv_inertia[i] = 0;
        }
    }
    [[nodiscard]] bool fixed(std::size_t i) const { return inv_mass[i] == 0; }

    /// Remove owned particles for which pred(i) is true, keeping the order
    /// of the others (order matters for reproducibility). Returns the count.
    template <class Pred>
    std::size_t remove_if(Pred&& pred) {
        std::vector<std::size_t> keep;
        keep.reserve(size());
        for (std::size_t i = 0; i < n_local_; ++i)
            if (!pred(i)) keep.push_back(i);
        const std::size_t removed = n_local_ - keep.size();
        if (removed == 0) return 0;
        drop_ghosts();
        gather(keep);
        n_local_ = keep.size();
        return removed;
    }

    /// Reorder owned particles: new position k holds old particle perm[k].
    void permute(const std::vector<std::size_t>& perm) {
        if (perm.size() != n_local_) throw error("particle_store::permute: size mismatch");
        drop_ghosts();
        gather(perm);
    }

    void drop_ghosts() {
        for_each_field([&](const char*, auto& a) { a.resize(n_local_); });
    }

    /// Resize to `n` owned particles (checkpoint restore).
    void resize_local(std::size_t n) {
        for_each_field([&](const char*, auto& a) { a.resize(n); });
        n_local_ = n;
    }

    /// Owned particles in increasing id order (the order a state by id keeps).
    void sort_by_id() {
        std::vector<std::size_t> perm(n_local_);
        std::iota(perm.begin(), perm.end(), std::size_t(0));
        std::sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
        permute(perm);
    }

    /// Particles idx with every field, as bytes: their count, then each
    /// field's values (the messages between processes; append reads them).
    void pack(byte_writer& b, const std::vector<std::size_t>& idx) {
        b.put(std::uint64_t(idx.size()));
        for_each_field([&](const char*, auto& a) {
            for (auto i : idx) b.put(a[i]);
        });
    }
    /// Every owned particle, in pack's layout.
    void pack_owned(byte_writer& b) {
        b.put(std::uint64_t(n_local_));
        for_each_field([&](const char*, auto& a) { b.put_range(a.data(), n_local_); });
    }
    /// Particles that pack or pack_owned wrote, appended as owned particles
    /// (no ghosts may be present) or as ghosts. Returns their count.
    std::size_t append(byte_reader& r, bool owned) {
        const auto m = std::size_t(r.get<std::uint64_t>());
        const std::size_t first = size();
        if (owned) {
            if (ghost_count() != 0)
                throw error("particle_store::append: owned particles arrive while ghosts are present");
            resize_local(first + m);
        } else {
            for_each_field([&](const char*, auto& a) { a.resize(first + m); });
        }
        for_each_field([&](const char*, auto& a) { r.get_range(a.data() + first, m); });
        return m;
    }

    /// Bytes held by the spare arrays that permutations reuse.
    [[nodiscard]] std::size_t spare_bytes() const {
        return spare_vec3_.capacity() * sizeof(vec3) + spare_real_.capacity() * sizeof(real) +
               spare_id_.capacity() * sizeof(particle_id);
    }

    /// Bytes held per particle by the arrays of this store.
    [[nodiscard]] static constexpr std::size_t bytes_per_particle() {
        std::size_t b = 3 * sizeof(vec3) + 3 * sizeof(real) + sizeof(particle_id);
        if constexpr (Rotation) b += 2 * sizeof(vec3) + sizeof(real);
        return b;
    }

private:
    // Each field is gathered into a spare array of its type, which then
    // takes the field's old buffer: after the first permutation no field
    // allocates (fresh pages at every rebuild's sort would cost a fault each).
    void gather(const std::vector<std::size_t>& src) {
        for_each_field([&](const char*, auto& a) {
            auto& out = spare_for(a);
            out.resize(src.size());
            for (std::size_t k = 0; k < src.size(); ++k) out[k] = a[src[k]];
            a.swap(out);
        });
    }
    template <class T>
    std::vector<T>& spare_for(const std::vector<T>&) {
        if constexpr (std::is_same_v<T, vec3>)
            return spare_vec3_;
        else if constexpr (std::is_same_v<T, real>)
            return spare_real_;
        else {
            static_assert(std::is_same_v<T, particle_id>, "particle_store: a field type without a spare array");
            return spare_id_;
        }
    }
    std::vector<vec3> spare_vec3_;
    std::vector<real> spare_real_;
    std::vector<particle_id> spare_id_;
    std::size_t n_local_ = 0;
    particle_id next_id_ = 0;
};

}  // namespace tellin
