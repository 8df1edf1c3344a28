#pragma once
// The command-line and configuration front end shared by every scenario.
//
// A scenario declares its options once (key, default, help, range); they can
// then be set in a TOML file (--config run.toml; nested tables give dotted
// keys, e.g. [contact] mu = 0.4 -> contact.mu) and overridden by flags
// (--contact.mu 0.3). Precedence: default < config file < flag. Unknown keys
// in the file, unknown flags and values out of range are errors that name
// the key, the value and the limit; --print-config writes the effective
// configuration as TOML (a config file that reproduces the run).
//
// Each key has a role (core/parameters.hpp's parameter_role: result, the
// default, run_result, extent, output, operational), for run directories
// (scenarios/scallop/run_directory.hpp): the result keys' canonical text is
// a run's identity. Declared parameters bring their role from their table
// row (app/parameters.hpp); role() sets it for keys added one by one.
#include <tellin/core/error.hpp>
#include <tellin/core/parameters.hpp>

#include <fmt/core.h>
#include <toml++/toml.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace tellin::app {

using key_role = parameter_role;

class options {
public:
    using value = std::variant<double, std::int64_t, bool, std::string>;

    explicit options(std::string program, std::string description) : cli_(std::move(description), std::move(program)) {
        cli_.add_option("--config", config_path_, "TOML configuration file (keys as below, dotted keys = tables)");
        cli_.add_flag("--print-config", print_config_, "print the effective configuration as TOML and exit");
    }

    /// Declare an option bound to `target` (its current value is the default),
    /// valid in [lo, hi].
    template <class T>
    void add(const std::string& key, T& target, const std::string& help,
             double lo = -std::numeric_limits<double>::infinity(),
             double hi = std::numeric_limits<double>::infinity()) {
        add(key, target, help, value_range{lo, hi});
    }
    /// The same with a range that may be open at either end.
    template <class T>
    void add(const std::string& key, T& target, const std::string& help, const value_range& range) {
        if (entries_.count(key) || aliases_.count(key))
            throw std::logic_error(fmt::format("options: key '{}' declared twice", key));
        entry e;
        e.key = key;
        e.help = help;
        e.range = range;
        if constexpr (std::is_same_v<T, bool>)
            e.kind = kind_bool;
        else if constexpr (std::is_integral_v<T>)
            e.kind = kind_int;
        else if constexpr (std::is_floating_point_v<T>)
            e.kind = kind_double;
        else
            e.kind = kind_string;
        e.set = [&target, key, help, range](const value& v) {
            if constexpr (std::is_same_v<T, bool>)
                target = std::get<bool>(v);
            else if constexpr (std::is_integral_v<T>) {
                // checked in the parsed 64-bit value, before it is narrowed to the
                // target's type (4294967298 must not become 2 in an int)
                const std::int64_t x = std::get<std::int64_t>(v);
                if (!std::in_range<T>(x) || !range.contains(double(x)))
                    fail("{} = {} is out of range {} ({})", key, x,
                         range.bounded()
                             ? range.text()
                             : fmt::format("[{}, {}]", std::numeric_limits<T>::min(), std::numeric_limits<T>::max()),
                         help);
                target = T(x);
            } else if constexpr (std::is_floating_point_v<T>)
                target = T(std::get<double>(v));
            else
                target = std::get<std::string>(v);
        };
        e.get = [&target]() -> value {
            if constexpr (std::is_same_v<T, bool>)
                return target;
            else if constexpr (std::is_integral_v<T>)
                return std::int64_t(target);
            else if constexpr (std::is_floating_point_v<T>)
                return double(target);
            else
                return std::string(target);
        };
        auto& stored = entries_[key] = std::move(e);
        stored.declared_value = canonical_value(stored);
        std::string desc = help;
        if (stored.kind == kind_double || stored.kind == kind_int) {
            if (range.bounded()) desc += " " + range.text();
        }
        stored.option = cli_.add_option("--" + key, stored.flag_text, desc);
        stored.option->default_str(to_text(stored.get()));
    }

    /// Accept `old_key` (flag or TOML key) for `key`, with a warning on
    /// stderr naming the new spelling. The old spelling never enters the
    /// effective TOML or a run's identity.
    void alias(const std::string& old_key, const std::string& key) {
        if (!entries_.count(key)) throw std::logic_error(fmt::format("options::alias: no key '{}'", key));
        if (entries_.count(old_key) || aliases_.count(old_key))
            throw std::logic_error(fmt::format("options::alias: '{}' is taken", old_key));
        auto& a = aliases_[old_key];
        a.key = key;
        a.option = cli_.add_option("--" + old_key, a.flag_text)->group("");  // hidden from --help
    }

    /// Parse argv, then the config file, then apply flags. Returns false when
    /// the program should exit 0 (--help, --print-config). Throws input_error.
    bool parse(int argc, char** argv) {
        try {
            cli_.parse(argc, argv);
        } catch (const CLI::CallForHelp&) {
            std::fputs(cli_.help().c_str(), stdout);
            return false;
        } catch (const CLI::ParseError& e) {
            throw input_error(fmt::format("command line: {}", e.what()));
        }
        if (!config_path_.empty()) load_file(config_path_);
        for (auto& [old_key, a] : aliases_)
            if (a.option->count() > 0) {
                auto& e = entries_.at(a.key);
                warn_renamed("--" + old_key, "--" + a.key);
                if (e.option->count() == 0) {
                    require_value(e, a.flag_text, "--" + old_key);
                    e.flag_text = a.flag_text;
                    e.from_flag = true;
                }
            }
        for (auto& [key, e] : entries_)
            if (e.option->count() > 0) {
                require_value(e, e.flag_text, "--" + key);
                e.from_flag = true;
            }
        for (auto& [key, e] : entries_)
            if (e.from_flag) e.set(convert(e, e.flag_text, "--" + key));
        validate();
        if (print_config_) {
            std::fputs(to_toml().c_str(), stdout);
            return false;
        }
        return true;
    }

    /// The effective configuration as TOML (stored with every run's output);
    /// with `under`, all of it inside that table (a results file's [config]).
    /// `keep(key)`: only the keys it accepts (every key by default).
    [[nodiscard]] std::string to_toml(const std::string& under = "",
                                      const std::function<bool(const std::string&)>& keep = {}) const {
        std::map<std::string, std::vector<std::pair<std::string, std::string>>> tables;
        for (const auto& [key, e] : entries_) {
            if (keep && !keep(key)) continue;
            const auto dot = key.rfind('.');
            const std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
            const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
            std::string text = to_text(e.get());
            if (e.kind == kind_string) text = toml_quote(text);
            tables[table].emplace_back(leaf, text + "  # " + e.help);
        }
        std::string out;
        for (const auto& [t, kv] : tables) {
            std::string name = under.empty() ? t : under;
            if (!under.empty() && !t.empty()) name.append(".").append(t);
            if (!name.empty()) out += "\n[" + name + "]\n";
            for (const auto& [k, v] : kv) {
                out += k;
                out += " = ";
                out += v;
                out += "\n";
            }
        }
        return out;
    }

    /// Give `keys` a role (see the header comment; result is the default).
    options& role(key_role r, std::initializer_list<std::string_view> keys) {
        for (const auto k : keys) {
            auto it = entries_.find(std::string(k));
            if (it == entries_.end()) throw std::logic_error(fmt::format("options::role: no key '{}'", k));
            it->second.role = r;
        }
        return *this;
    }

    /// Keys declared after runs were made: while one holds the value it was
    /// declared with, it stays out of canonical_text, so the identities of
    /// those runs (made before the key existed, with that behaviour) still
    /// match; any other value enters it.
    options& added_later(std::initializer_list<const char*> keys) {
        for (const char* k : keys) {
            auto it = entries_.find(k);
            if (it == entries_.end()) throw std::logic_error(fmt::format("options::added_later: no key '{}'", k));
            it->second.added_later = true;
        }
        return *this;
    }

    /// "key = value" lines, sorted by key, of every key with one of `roles`:
    /// the canonical text whose digest is a run's identity (result and
    /// run_result) or a prepared state's (result). Numbers are written in the
    /// shortest form that reads back to the same double.
    [[nodiscard]] std::string canonical_text(std::initializer_list<key_role> roles) const {
        std::string out;
        for (const auto& [key, e] : entries_) {
            if (std::find(roles.begin(), roles.end(), e.role) == roles.end()) continue;
            const std::string v = canonical_value(e);
            if (e.added_later && v == e.declared_value) continue;
            out += key;
            out += " = ";
            out += v;
            out += '\n';
        }
        return out;
    }

    [[nodiscard]] std::string canonical_text(key_role r) const { return canonical_text({r}); }

    /// The role of `key`.
    [[nodiscard]] key_role role_of(const std::string& key) const {
        auto it = entries_.find(key);
        if (it == entries_.end()) throw std::logic_error(fmt::format("options: no key '{}'", key));
        return it->second.role;
    }

    /// The current value of `key` in canonical form.
    [[nodiscard]] std::string value_text(const std::string& key) const {
        auto it = entries_.find(key);
        if (it == entries_.end()) throw std::logic_error(fmt::format("options: no key '{}'", key));
        return canonical_value(it->second);
    }

    /// True when `key` was given on the command line or in the config file.
    [[nodiscard]] bool given(const std::string& key) const {
        auto it = entries_.find(key);
        return it != entries_.end() && (it->second.from_flag || it->second.from_file);
    }

    /// Parse canonical_text() back into key -> value.
    static std::map<std::string, std::string> parse_canonical(const std::string& text) {
        std::map<std::string, std::string> m;
        std::size_t pos = 0;
        while (pos < text.size()) {
            const std::size_t end = std::min(text.find('\n', pos), text.size());
            const std::string line = text.substr(pos, end - pos);
            const std::size_t eq = line.find(" = ");
            if (eq != std::string::npos) m[line.substr(0, eq)] = line.substr(eq + 3);
            pos = end + 1;
        }
        return m;
    }

    /// "a: 1 -> 2, b: (absent) -> 3" for the keys whose values differ.
    static std::string describe_differences(const std::map<std::string, std::string>& before,
                                            const std::map<std::string, std::string>& now) {
        std::string out;
        auto add = [&](const std::string& k, const std::string& a, const std::string& b) {
            out += fmt::format("{}{} = {} there, {} now", out.empty() ? "" : "; ", k, a, b);
        };
        for (const auto& [k, v] : before) {
            auto it = now.find(k);
            if (it == now.end())
                add(k, v, "(no such key)");
            else if (it->second != v)
                add(k, v, it->second);
        }
        for (const auto& [k, v] : now)
            if (!before.count(k)) add(k, "(no such key)", v);
        return out;
    }

    CLI::App& cli() { return cli_; }

private:
    enum kind_t { kind_double, kind_int, kind_bool, kind_string };
    struct entry {
        std::string key, help, flag_text;
        kind_t kind = kind_double;
        key_role role = key_role::result;
        bool from_file = false;
        bool from_flag = false;    // given on the command line (an empty value included)
        bool added_later = false;  // see added_later()
        CLI::Option* option = nullptr;
        std::string declared_value;  // canonical, at declaration
        value_range range{};
        std::function<void(const value&)> set;
        std::function<value()> get;
    };

    struct alias_entry {
        std::string key, flag_text;
        CLI::Option* option = nullptr;
    };
    /// A flag given with an empty value ('--beds ""') is an error, not the
    /// default: the user typed the key. Only a string key whose default is
    /// empty (where "" is its own value, e.g. no snapshots) takes "".
    static void require_value(const entry& e, const std::string& text, const std::string& where) {
        if (text.empty() && !(e.kind == kind_string && std::get<std::string>(e.get()).empty()))
            fail("{}: an empty value for {} ({}); give a value, or leave the flag out for the default {}", where, e.key,
                 e.help, e.declared_value);
    }
    static void warn_renamed(const std::string& old_spelling, const std::string& spelling) {
        fmt::print(stderr, "tellin: warning: {} is an old spelling of {}; use {}\n", old_spelling, spelling, spelling);
    }

    static std::string to_text(const value& v) {
        return std::visit(
            [](const auto& x) -> std::string {
                using X = std::decay_t<decltype(x)>;
                if constexpr (std::is_same_v<X, bool>)
                    return x ? "true" : "false";
                else if constexpr (std::is_same_v<X, std::string>)
                    return x;
                else if constexpr (std::is_same_v<X, double>)
                    return fmt::format("{}", x);
                else
                    return std::to_string(x);
            },
            v);
    }
    static std::string canonical_value(const entry& e) {
        const std::string t = to_text(e.get());
        return e.kind == kind_string ? toml_quote(t) : t;
    }
    static std::string toml_quote(const std::string& s) {
        std::ostringstream o;
        o << toml::value<std::string>(s);
        return o.str();
    }

    static value convert(const entry& e, const std::string& text, const std::string& where) {
        try {
            std::size_t used = 0;
            switch (e.kind) {
                case kind_double: {
                    const double d = std::stod(text, &used);
                    if (used != text.size()) break;
                    return d;
                }
                case kind_int: {
                    const long long i = std::stoll(text, &used);
                    if (used != text.size()) break;
                    return std::int64_t(i);
                }
                case kind_bool:
                    if (text == "true" || text == "1") return true;
                    if (text == "false" || text == "0") return false;
                    break;
                case kind_string:
                    return text;
            }
        } catch (const std::exception&) {
        }
        fail("{}: '{}' is not a valid {} for {}", where, text,
             e.kind == kind_double ? "number"
             : e.kind == kind_int  ? "integer"
                                   : "boolean (true/false)",
             e.key);
    }

    void load_file(const std::string& path) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))  // toml++ reads a folder as an empty file
            fail("config file '{}' {}", path,
                 std::filesystem::exists(path, ec) ? "is not a regular file" : "does not exist");
        toml::table tbl;
        try {
            tbl = toml::parse_file(path);
        } catch (const toml::parse_error& err) {
            throw input_error(
                fmt::format("config file '{}': {} (line {})", path, err.description(), err.source().begin.line));
        }
        std::vector<std::string> unknown;
        walk(tbl, "", path, unknown);
        if (!unknown.empty()) {
            std::string list;
            for (const auto& u : unknown) list += (list.empty() ? "" : ", ") + u;
            fail("config file '{}': unknown key(s) {} (run with --print-config to list the valid keys)", path, list);
        }
    }

    void walk(const toml::table& t, const std::string& prefix, const std::string& path,
              std::vector<std::string>& unknown) {
        for (const auto& [k, node] : t) {
            const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
            if (const auto* sub = node.as_table()) {
                walk(*sub, key, path, unknown);
                continue;
            }
            auto it = entries_.find(key);
            if (const auto a = aliases_.find(key); it == entries_.end() && a != aliases_.end()) {
                warn_renamed(fmt::format("key {} in '{}'", key, path), a->second.key);
                it = entries_.find(a->second.key);
            }
            if (it == entries_.end()) {
                unknown.push_back(key);
                continue;
            }
            auto& e = it->second;
            e.from_file = true;
            const std::string where = fmt::format("config file '{}', key {}", path, key);
            if (e.kind == kind_double && (node.is_floating_point() || node.is_integer()))
                e.set(node.value<double>().value());
            else if (e.kind == kind_int && node.is_integer())
                e.set(std::int64_t(node.value<std::int64_t>().value()));
            else if (e.kind == kind_bool && node.is_boolean())
                e.set(node.value<bool>().value());
            else if (e.kind == kind_string && node.is_string())
                e.set(node.value<std::string>().value());
            else
                fail("{}: wrong type (expected {})", where,
                     e.kind == kind_double ? "a number"
                     : e.kind == kind_int  ? "an integer"
                     : e.kind == kind_bool ? "true/false"
                                           : "a string");
        }
    }

    void validate() const {
        for (const auto& [key, e] : entries_) {
            if (e.kind != kind_double && e.kind != kind_int) continue;
            const value v = e.get();
            const double d = e.kind == kind_double ? std::get<double>(v) : double(std::get<std::int64_t>(v));
            if (!e.range.contains(d)) fail("{} = {} is out of range {} ({})", key, d, e.range.text(), e.help);
        }
    }

    CLI::App cli_;
    std::string config_path_;
    bool print_config_ = false;
    std::map<std::string, entry> entries_;
    std::map<std::string, alias_entry> aliases_;
};

}  // namespace tellin::app
