#pragma once
// A minimal JSON writer: pretty-printed objects, inline number arrays, escaped strings,
// non-finite numbers as null.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "elastoslide/types.hpp"

namespace bench {

using elastoslide::Vec3;

class Json {
public:
  Json& begin_object(const char* key = nullptr) { return open(key, '{'); }
  Json& end_object() { return close('}'); }
  Json& begin_array(const char* key = nullptr) { return open(key, '['); }
  Json& end_array() { return close(']'); }

  Json& field(const char* key, double v) { return raw(key, number(v)); }
  Json& field(const char* key, long long v) { return raw(key, std::to_string(v)); }
  Json& field(const char* key, int v) { return field(key, static_cast<long long>(v)); }
  Json& field(const char* key, std::size_t v) { return field(key, static_cast<long long>(v)); }
  Json& field(const char* key, bool v) { return raw(key, v ? "true" : "false"); }
  Json& field(const char* key, const std::string& v) { return raw(key, quote(v)); }
  Json& field(const char* key, const char* v) { return raw(key, quote(v)); }
  Json& field(const char* key, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + number(v[k]);
    return raw(key, s + "]");
  }
  Json& field(const char* key, const Vec3& v) { return field(key, std::vector<double>{v[0], v[1], v[2]}); }

  std::string str() const { return out_ + "\n"; }

private:
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
  }
  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (unsigned char c : s) {
      switch (c) {
        case '"': q += "\\\""; break;
        case '\\': q += "\\\\"; break;
        case '\n': q += "\\n"; break;
        case '\r': q += "\\r"; break;
        case '\t': q += "\\t"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            q += buf;
          } else {
            q += static_cast<char>(c);
          }
      }
    }
    return q + "\"";
  }
  void item(const char* key) {
    if (!first_.empty()) {
      if (!first_.back()) out_ += ",";
      first_.back() = false;
      out_ += "\n" + std::string(2 * first_.size(), ' ');
    }
    if (key) out_ += quote(key) + ": ";
  }
  Json& raw(const char* key, const std::string& text) {
    item(key);
    out_ += text;
    return *this;
  }
  Json& open(const char* key, char bracket) {
    item(key);
    out_ += bracket;
    first_.push_back(true);
    return *this;
  }
  Json& close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) out_ += "\n" + std::string(2 * first_.size(), ' ');
    out_ += bracket;
    return *this;
  }

  std::string out_;
  std::vector<bool> first_;  // per open container: no item written yet
};

}  // namespace bench
