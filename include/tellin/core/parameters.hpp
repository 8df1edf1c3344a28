#pragma once
// Parameters declared once. A plugin's `parameters` struct keeps plain
// members with their defaults (so designated initialisers work) and is
// adapted with BOOST_HANA_ADAPT_STRUCT; beside it, one table row per member,
// in declaration order, gives its help, unit and valid range:
//
//   struct parameters {
//       real youngs_modulus = 1.0e6;
//       static constexpr std::array info{
//           parameter_info{"youngs_modulus", "Young's modulus E", "Pa", {0, inf, open_lo}}};
//   };
//   BOOST_HANA_ADAPT_STRUCT(my_law::parameters, youngs_modulus);
//
// From the declaration come the range check (check_parameters: one valid
// range per parameter, wherever it is set), the command-line flags and TOML
// keys (app/parameters.hpp) and the attributes of outputs
// (io/parameters_io.hpp). A table that does not list the adapted members
// in order fails to compile (is_described).
#include <tellin/core/error.hpp>

#include <fmt/core.h>
#include <boost/hana/accessors.hpp>
#include <boost/hana/at.hpp>
#include <boost/hana/concept/struct.hpp>
#include <boost/hana/first.hpp>
#include <boost/hana/for_each.hpp>
#include <boost/hana/length.hpp>
#include <boost/hana/second.hpp>
#include <boost/hana/string.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace tellin {

/// A closed, half-open or open interval of valid values.
struct value_range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false, hi_open = false;

    [[nodiscard]] constexpr bool contains(double v) const {
        return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    [[nodiscard]] constexpr bool bounded() const {
        return lo != -std::numeric_limits<double>::infinity() || hi != std::numeric_limits<double>::infinity();
    }
    /// "[0, 0.5]", "(-1, 0.5]", "(0, inf)".
    [[nodiscard]] std::string text() const {
        return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
    }
};

inline constexpr double unbounded = std::numeric_limits<double>::infinity();
inline constexpr value_range positive{0, unbounded, true, true};
inline constexpr value_range non_negative{0, unbounded, false, true};

/// What changing a parameter changes. Run directories derive from it which
/// keys make a run's identity and which a shared prepared state's.
enum class parameter_role {
    result,       // what the run computes, its prepared initial state included (the default:
                  // a key nobody thought about is safe)
    run_result,   // what the run computes after its preparation, not the prepared state
                  // (the swimmer's mass: one bed serves every mass)
    extent,       // how far the run goes: a finished run asked for more continues
    output,       // what is written along the way: checked against what a run holds
    operational,  // where and how (paths, checkpoint interval): free to change on resume
};

/// One row of a parameters table.
struct parameter_info {
    std::string_view name;   // the member's name (checked against the Hana adaptation)
    std::string_view help;   // one line, with the paper's symbol and equation where there is one
    std::string_view unit;   // SI; "1" for a number, "" for a switch
    value_range range{};     // of numbers; ignored for switches
    std::string_view key{};  // the flag and TOML spelling where it is not the name (mindlin's "mu")
    parameter_role role = parameter_role::result;

    [[nodiscard]] constexpr std::string_view spelling() const { return key.empty() ? name : key; }
};

namespace detail {
template <class P, std::size_t... I>
constexpr bool names_match(std::index_sequence<I...>) {
    using namespace boost::hana;
    return ((std::string_view(to<char const*>(first(at_c<I>(accessors<P>())))) == P::info[I].name) && ...);
}
template <class P>
constexpr bool described() {
    if constexpr (!requires { P::info; } || !boost::hana::Struct<P>::value) {
        return false;
    } else {
        constexpr std::size_t n = decltype(boost::hana::length(boost::hana::accessors<P>()))::value;
        if constexpr (n != P::info.size())
            return false;
        else
            return names_match<P>(std::make_index_sequence<n>{});
    }
}
}  // namespace detail

/// Whether P is adapted with Hana and its table lists the members in order.
template <class P>
inline constexpr bool is_described = detail::described<P>();

/// f(info, member) for every member of p, in declaration order.
template <class P, class F>
void for_each_parameter(P& p, F&& f) {
    static_assert(is_described<std::remove_const_t<P>>,
                  "tellin::for_each_parameter: the parameters struct is not adapted with BOOST_HANA_ADAPT_STRUCT or "
                  "its info table does not list the members in order (core/parameters.hpp)");
    using Q = std::remove_const_t<P>;
    std::size_t i = 0;
    boost::hana::for_each(boost::hana::accessors<Q>(), [&](auto member) {
        f(Q::info[i], boost::hana::second(member)(p));
        ++i;
    });
}

/// The key of parameter `info` under `pattern` ("{}" stands for its
/// spelling): "contact.{}" gives contact.youngs_modulus. Flags, TOML keys and
/// output datasets are all named by it.
inline std::string parameter_key(std::string_view pattern, const parameter_info& info) {
    return fmt::format(fmt::runtime(pattern), info.spelling());
}

/// Every number of p within its range, else an input_error naming the
/// owner, the key, the value and the range.
template <class P>
void check_parameters(const P& p, std::string_view owner) {
    for_each_parameter(p, [&](const parameter_info& info, const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (is_described<V>)
            check_parameters(v, owner);
        else if constexpr (std::is_arithmetic_v<V> && !std::is_same_v<V, bool>)
            if (!info.range.contains(double(v)))
                fail("{}: {} = {} is out of range {} ({}{}{})", owner, info.spelling(), double(v), info.range.text(),
                     info.help, info.unit.empty() || info.unit == "1" ? "" : ", ", info.unit == "1" ? "" : info.unit);
    });
}

}  // namespace tellin
