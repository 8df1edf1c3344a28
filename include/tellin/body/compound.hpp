#pragma once
// Rigid bodies made of parts that share one translational degree of freedom.
//
// A compound body has a frame that only translates: origin(t) = origin0 +
// s(t) axis. The coordinate s is either free (integrated by the scene's
// integrator from the particle force along `axis`, with the body's mass) or
// prescribed. Each part is a Shape with a motion relative to the body frame
// (fixed, or a rotation about a hinge axis), so the velocity of a part's
// material point p is  s_dot axis + omega x (p - pivot)  (the swimmer: wings
// rotating about their hubs on a body free to translate in y).
//
// The particle loads on every face of every part (force, and torque about
// the part's origin) are recomputed each step: the engine-level breakdown the
// scenes and the analysis read.
#include <tellin/body/shapes.hpp>

#include <Eigen/Geometry>

#include <concepts>
#include <functional>
#include <string>
#include <tuple>

namespace tellin::body {

/// Pose and velocity of a part relative to the body frame.
struct relative_pose {
    vec3 origin = vec3::Zero();  // part frame origin
    mat3 rotation = mat3::Identity();
    vec3 omega = vec3::Zero();  // angular velocity
    vec3 pivot = vec3::Zero();  // the point whose velocity is zero relative to the body
};

struct fixed_motion {
    vec3 origin = vec3::Zero();
    mat3 rotation = mat3::Identity();
    [[nodiscard]] relative_pose at(real) const { return {origin, rotation, vec3::Zero(), origin}; }
};

/// Rotation by angle(t) about `axis` through `pivot`; at angle 0 the part
/// frame sits at pivot + offset with orientation rotation0.
struct hinge_motion {
    vec3 pivot = vec3::Zero();
    vec3 axis = vec3::UnitZ();
    vec3 offset = vec3::Zero();
    mat3 rotation0 = mat3::Identity();
    std::function<real(real)> angle = [](real) { return real(0); };
    std::function<real(real)> rate = [](real) { return real(0); };

    [[nodiscard]] relative_pose at(real t) const {
        const mat3 r = Eigen::AngleAxis<real>(angle(t), axis).toRotationMatrix();
        return {pivot + r * offset, r * rotation0, rate(t) * axis, pivot};
    }
};

struct face_loads {
    vec3 force = vec3::Zero();   // force of the particles on the face (N)
    vec3 torque = vec3::Zero();  // about the part origin (N m)
};

/// A part's motion relative to its body frame (fixed_motion, hinge_motion).
template <class M>
concept PartMotion = requires(const M& m, real t) {
    { m.at(t) } -> std::same_as<relative_pose>;
};

template <class S, class Motion>
struct part {
    static_assert(Shape<S>,
                  "tellin::body::part: the shape is not a Shape (it needs closest(q) -> surface_query, "
                  "bounding_radius(), ::face_count and ::face_names; body/shapes.hpp)");
    static_assert(PartMotion<Motion>,
                  "tellin::body::part: the motion has no at(t) -> relative_pose (fixed_motion and hinge_motion "
                  "are the examples)");
    using shape_type = S;
    S shape{};
    Motion motion{};
    std::string name = "part";

    // World pose, updated by the scene each step.
    vec3 origin = vec3::Zero();
    mat3 rotation = mat3::Identity();
    vec3 omega = vec3::Zero();
    vec3 pivot = vec3::Zero();
    vec3 frame_velocity = vec3::Zero();  // s_dot axis
    bool frame_free = false;             // s is a free coordinate (its work goes to the body's kinetic energy)

    std::array<face_loads, S::face_count> faces{};

    [[nodiscard]] vec3 velocity_at(const vec3& p) const { return frame_velocity + omega.cross(p - pivot); }
    [[nodiscard]] face_loads total() const {
        face_loads t;
        for (const auto& f : faces) {
            t.force += f.force;
            t.torque += f.torque;
        }
        return t;
    }
};

template <class... Parts>
struct compound_body {
    static constexpr std::size_t part_count = sizeof...(Parts);
    std::tuple<Parts...> parts;
    std::string name = "body";
    vec3 axis = vec3::UnitY();
    vec3 origin0 = vec3::Zero();
    real mass = 1e-3;  // kg, for the free coordinate
    bool free = true;  // false: s follows `prescribed`
    std::function<real(real)> prescribed = [](real) { return real(0); };
    std::function<real(real)> prescribed_rate = [](real) { return real(0); };

    real s = 0, s_dot = 0;
    real axial_force = 0;  // particle force along axis at the last evaluation (N)

    [[nodiscard]] vec3 frame_origin() const { return origin0 + s * axis; }

    /// Place every part in the world at time t for the current s, s_dot.
    void update_pose(real t) {
        if (!free) {
            s = prescribed(t);
            s_dot = prescribed_rate(t);
        }
        const vec3 o = frame_origin();
        std::apply([&](auto&... p) { (place(p, t, o), ...); }, parts);
    }

    /// Largest speed of any material point (for the time-step check).
    [[nodiscard]] real max_speed() const {
        real v = std::abs(s_dot);
        std::apply(
            [&](const auto&... p) {
                ((v = std::max(
                      v, std::abs(s_dot) + p.omega.norm() * ((p.origin - p.pivot).norm() + p.shape.bounding_radius()))),
                 ...);
            },
            parts);
        return v;
    }

private:
    template <class P>
    void place(P& p, real t, const vec3& o) const {
        const relative_pose r = p.motion.at(t);
        p.origin = o + r.origin;
        p.rotation = r.rotation;
        p.omega = r.omega;
        p.pivot = o + r.pivot;
        p.frame_velocity = s_dot * axis;
        p.frame_free = free;
    }
};

template <class T>
struct is_compound_body : std::false_type {};
template <class... P>
struct is_compound_body<compound_body<P...>> : std::true_type {};

}  // namespace tellin::body
