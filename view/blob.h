// tthex view -- the binary form of geometry answers: typed arrays the page
// wraps without parsing (Float32Array / Uint32Array over one ArrayBuffer).
//
// Layout: "TTHV", a little-endian uint32 n, n bytes of JSON (the header:
// {"arrays": [{"name", "type": "f32"|"u32", "offset", "count"}], ...meta}),
// then the arrays, each at a 4-byte aligned offset from the blob's start.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tthex::view {

class Blob {
 public:
  //! Extra header fields (counts, origin, ...).
  nlohmann::json& meta() { return meta_; }

  void add(const std::string& name, std::vector<float> v) {
    floats_.emplace_back(name, std::move(v));
  }
  void add(const std::string& name, std::vector<std::uint32_t> v) {
    uints_.emplace_back(name, std::move(v));
  }

  //! The blob's bytes.
  [[nodiscard]] std::string str() const {
    // Offsets depend on the header's length, which depends on the offsets'
    // digits: lay out with a fixed guess, then grow until it fits.
    std::size_t reserve = 256;
    for (;;) {
      nlohmann::json h = meta_;
      h["arrays"] = nlohmann::json::array();
      std::size_t off = align(8 + reserve);
      auto entry = [&](const std::string& name, const char* type,
                       std::size_t n) {
        h["arrays"].push_back(
            {{"name", name}, {"type", type}, {"offset", off}, {"count", n}});
        off = align(off + 4 * n);
      };
      for (const auto& [n, v] : floats_) entry(n, "f32", v.size());
      for (const auto& [n, v] : uints_) entry(n, "u32", v.size());
      std::string js = h.dump();
      if (js.size() > reserve) {
        reserve = js.size() + 64;
        continue;
      }
      js.resize(reserve, ' ');  // JSON allows trailing white space
      std::string out(off, '\0');
      std::memcpy(out.data(), "TTHV", 4);
      const auto len = static_cast<std::uint32_t>(js.size());
      std::memcpy(out.data() + 4, &len,
                  4);  // x86-64 and the page: little-endian
      std::memcpy(out.data() + 8, js.data(), js.size());
      std::size_t i = 0;
      for (const auto& [n, v] : floats_) copy(out, h["arrays"][i++], v);
      for (const auto& [n, v] : uints_) copy(out, h["arrays"][i++], v);
      return out;
    }
  }

 private:
  static std::size_t align(std::size_t n) { return (n + 3) & ~std::size_t(3); }
  template <class T>
  static void copy(std::string& out, const nlohmann::json& e,
                   const std::vector<T>& v) {
    static_assert(sizeof(T) == 4 && std::is_trivially_copyable_v<T>);
    if (!v.empty())
      std::memcpy(out.data() + e["offset"].get<std::size_t>(), v.data(),
                  4 * v.size());
  }
  nlohmann::json meta_ = nlohmann::json::object();
  std::vector<std::pair<std::string, std::vector<float>>> floats_;
  std::vector<std::pair<std::string, std::vector<std::uint32_t>>> uints_;
};

}  // namespace tthex::view
