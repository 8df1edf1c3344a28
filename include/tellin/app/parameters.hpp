#pragma once
// A plugin's declared parameters (core/parameters.hpp) as options: one flag
// and TOML key per member, with the table's help, unit and range, bound to
// the struct, so a scenario neither repeats a default, a range nor a role.
//
//   app::add_parameters(opt, c.law, "contact.{}");       // contact.youngs_modulus, ...
//   app::add_parameters(opt, c.wall_friction, "contact.wall_{}");  // contact.wall_mu
#include <tellin/app/options.hpp>
#include <tellin/core/parameters.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>

namespace tellin::app {

/// Declare every member of p (or those named in `only`) as an option keyed
/// by `pattern`; a member that is itself a declared struct declares its own
/// members under the key its row gives (run_config's contact: "contact.{}").
template <class P>
void add_parameters(options& opt, P& p, std::string_view pattern, std::initializer_list<std::string_view> only = {}) {
    for_each_parameter(p, [&](const parameter_info& info, auto& member) {
        if (only.size() && std::find(only.begin(), only.end(), info.name) == only.end()) return;
        std::string help(info.help);
        if (!info.unit.empty() && info.unit != "1") help += fmt::format(" ({})", info.unit);
        using V = std::decay_t<decltype(member)>;
        const std::string key = parameter_key(pattern, info);
        if constexpr (is_described<V>) {  // a nested declaration: its key is the pattern of its members
            add_parameters(opt, member, key);
            return;
        } else if constexpr (std::is_same_v<V, bool>) {
            opt.add(key, member, help);
        } else {
            opt.add(key, member, help, info.range);
        }
        opt.role(info.role, {key});
    });
}

}  // namespace tellin::app
