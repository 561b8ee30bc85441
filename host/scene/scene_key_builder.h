// How scene_keys*.cpp declare keys: one call a key names it, the member it fills (a pointer to
// member, or an accessor for a nested one), its rule and its doc line, and makes the reader and
// the writer of the value from them. Only the declaration files include this.
#pragma once

#include "scene/scene_diagnostics.h"
#include "scene/scene_keys.h"

#include <climits>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dfpbf::keys {

// A rule for a number: what the message says was expected, and the test.
struct Rule {
  std::string expect;
  std::function<bool(double)> ok;
};

inline Rule positive() { return {"a positive number", [](double x) { return x > 0.0; }}; }
inline Rule non_negative() { return {"a number >= 0", [](double x) { return x >= 0.0; }}; }

// JSON has no infinity, but an overflowing literal (1e999) reads as one.
inline bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

// An integer. A float with an integral value (100.0) counts: it is the same number.
inline std::optional<long long> as_integer(const json& v) {
  if (v.is_number_unsigned()) {
    if (v.get<unsigned long long>() <= static_cast<unsigned long long>(INT_MAX)) {
      return static_cast<long long>(v.get<unsigned long long>());
    }
  } else if (v.is_number_integer()) {
    return v.get<long long>();
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) <= INT_MAX) return static_cast<long long>(d);
  }
  return std::nullopt;
}

inline ordered_json vec_json(const glm::dvec3& v) { return ordered_json::array({v.x, v.y, v.z}); }

template <class T>
Key<T>& required(Key<T>& k) {
  k.need = Need::required;
  k.needed = [](const T&) { return true; };
  return k;
}

// Declares the keys of one section, in file order.
template <class T>
class Declare {
 public:
  explicit Declare(Section<T>& section) : s_(section) {}

  // A key whose read and write the caller sets.
  Key<T>& add(const std::string& name, std::string type, std::string allowed, std::string doc) {
    Key<T> k;
    k.path = loader::join_key(s_.info.path, name);
    k.type = std::move(type);
    k.allowed = std::move(allowed);
    k.doc = std::move(doc);
    s_.keys.push_back(std::move(k));
    return s_.keys.back();
  }

  // A key whose JSON value is taken as it is (a V) once `fits` accepts it, and written back so.
  template <class V, class Get, class Fits>
  Key<T>& plain(const std::string& name, std::string type, const std::string& expect, Get get, Fits fits,
                std::string doc) {
    Key<T>& k = add(name, std::move(type), expect, std::move(doc));
    k.read = [get, expect, fits](const json& v, T& t, const KeyState&) -> std::optional<Refusal> {
      if (!fits(v)) return Refusal{expect, ""};
      std::invoke(get, t) = v.get<V>();
      return std::nullopt;
    };
    k.write = [get](const T& t) { return ordered_json(std::invoke(get, t)); };
    return k;
  }

  template <class Get>
  Key<T>& number(const std::string& name, Get get, Rule rule, std::string doc) {
    return plain<double>(name, "number", rule.expect, get,
                         [rule](const json& v) { return finite_number(v) && rule.ok(v.get<double>()); }, std::move(doc));
  }

  // An integer in [lo, hi]; `expect` "" says "an integer >= lo".
  template <class Get>
  Key<T>& integer(const std::string& name, Get get, long long lo, long long hi, std::string expect,
                  std::string doc) {
    if (expect.empty()) expect = "an integer >= " + std::to_string(lo);
    Key<T>& k = add(name, "integer", expect, std::move(doc));
    k.read = [get, lo, hi, expect](const json& v, T& t, const KeyState&) -> std::optional<Refusal> {
      const std::optional<long long> n = as_integer(v);
      if (!n || *n < lo || *n > hi) return Refusal{expect, ""};
      using M = std::remove_reference_t<decltype(std::invoke(get, t))>;
      std::invoke(get, t) = static_cast<M>(*n);
      return std::nullopt;
    };
    k.write = [get](const T& t) { return ordered_json(std::invoke(get, t)); };
    return k;
  }

  template <class Get>
  Key<T>& vec3(const std::string& name, Get get, std::string doc) {
    const std::string expect = "an array of 3 numbers [x, y, z]";
    Key<T>& k = add(name, "vector", expect, std::move(doc));
    k.read = [get, expect](const json& v, T& t, const KeyState&) -> std::optional<Refusal> {
      if (!v.is_array() || v.size() != 3) return Refusal{expect, ""};
      glm::dvec3 out(0.0);
      for (std::size_t i = 0; i < 3; ++i) {
        if (!finite_number(v[i])) return Refusal{expect, ""};
        out[static_cast<int>(i)] = v[i].get<double>();
      }
      std::invoke(get, t) = out;
      return std::nullopt;
    };
    k.write = [get](const T& t) { return vec_json(std::invoke(get, t)); };
    return k;
  }

  // A number key that may not exceed the section's key `other` (read before it): a larger value
  // is refused, naming the other key's value and `why`, and the member keeps its former value.
  static void at_most(Key<T>& k, const std::string& other, double T::*member, double T::*bound,
                      const std::string& other_path, const std::string& why = "") {
    const auto plain = k.read;
    k.read = [=](const json& v, T& t, const KeyState& st) -> std::optional<Refusal> {
      const double before = t.*member;
      if (std::optional<Refusal> r = plain(v, t, st)) return r;
      if (!st.ok(other) || !(t.*member > t.*bound)) return std::nullopt;
      t.*member = before;
      return Refusal{"a positive number <= " + other_path + " (" + loader::fmt(t.*bound) + ")" + why, ""};
    };
  }

  template <class Get>
  Key<T>& boolean(const std::string& name, Get get, std::string doc) {
    return plain<bool>(name, "boolean", "true or false", get, [](const json& v) { return v.is_boolean(); },
                       std::move(doc));
  }

  template <class Get>
  Key<T>& text(const std::string& name, Get get, std::string doc) {
    Key<T>& k = plain<std::string>(name, "string", "a string", get, [](const json& v) { return v.is_string(); },
                                   std::move(doc));
    k.text = true;
    return k;
  }

  // One of `names`, into an enum (names[i] is the enumerator i) or a string member; a near miss
  // gets a suggestion.
  template <class Get>
  Key<T>& choice(const std::string& name, Get get, std::vector<std::string> names, std::string doc) {
    const std::string expect = "one of " + loader::list(names);
    Key<T>& k = add(name, "string", expect, std::move(doc));
    using M = std::remove_reference_t<decltype(std::invoke(get, std::declval<T&>()))>;
    k.read = [get, names, expect](const json& v, T& t, const KeyState&) -> std::optional<Refusal> {
      if (!v.is_string()) return Refusal{expect, ""};
      const std::string s = v.get<std::string>();
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] != s) continue;
        if constexpr (std::is_enum_v<M>) {
          std::invoke(get, t) = static_cast<M>(i);
        } else {
          std::invoke(get, t) = s;
        }
        return std::nullopt;
      }
      const std::optional<std::string> n = loader::nearest(s, names);
      return Refusal{expect, n ? " (did you mean '" + *n + "'?)" : ""};
    };
    k.write = [get, names](const T& t) {
      if constexpr (std::is_enum_v<M>) {
        return ordered_json(names.at(static_cast<std::size_t>(std::invoke(get, t))));
      } else {
        return ordered_json(std::invoke(get, t));
      }
    };
    return k;
  }

 private:
  Section<T>& s_;
};

// The default column of docs/scenes.md for the keys that do not say it themselves: "required",
// or the value a default-constructed T holds, as a scene file writes it.
std::string shown_default(const ordered_json& v);

template <class T>
void finish(Section<T>& s, const T& defaults) {
  for (Key<T>& k : s.keys) {
    if (!k.fallback.empty()) continue;
    if (k.need == Need::required) {
      k.fallback = k.group.empty() ? "required" : "required (" + k.group + " form)";
    } else if (k.need == Need::with_wind) {
      k.fallback = "required while the wind blows";
    } else {
      k.fallback = "`" + shown_default(k.write(defaults)) + "`";
    }
  }
}

inline KeyInfo section_info(std::string path, std::string type, Need need, std::string allowed,
                            std::string fallback, std::string doc) {
  KeyInfo i;
  i.path = std::move(path);
  i.type = std::move(type);
  i.need = need;
  i.allowed = std::move(allowed);
  i.fallback = std::move(fallback);
  i.doc = std::move(doc);
  return i;
}

// The declarations of scene_keys_wind_render.cpp.
Section<WindSettings> wind_section();
Section<WindPulse> pulse_section();
Section<RenderSettings> render_section();
Section<RenderCamera> camera_section();
// scene_keys_bodies.cpp.
Section<RigidBodySettings> body_section();

}  // namespace dfpbf::keys
