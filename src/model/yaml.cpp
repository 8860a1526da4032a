#include "ctap/model/yaml.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "ctap/model/scenario.hpp"

namespace ctap {

namespace {

using json = nlohmann::json;

struct Line {
  int indent;        // leading spaces
  std::string text;  // without indentation, comment and trailing blanks
  int number;        // 1-based, for messages
};

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && is_blank(s[a])) ++a;
  while (b > a && is_blank(s[b - 1])) --b;
  return s.substr(a, b - a);
}

class YamlReader {
 public:
  YamlReader(const std::string& text, std::string source) : source_(std::move(source)) {
    if (text.size() > kMaxInputBytes)
      throw InputError(source_ + ": " + std::to_string(text.size()) + " bytes; at most " +
                       std::to_string(kMaxInputBytes) + " are read");
    split(text);
  }

  json document() {
    if (lines_.empty()) return nullptr;
    size_t i = 0;
    json out = block(i, 0);
    if (i < lines_.size()) fail(lines_[i].number, "unexpected indentation or content");
    return out;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(source_ + ": line " + std::to_string(line) + ": " + what);
  }

  // The line of the first byte sequence that is not UTF-8, or 0 (YAML text is Unicode, and the
  // values become JSON strings).
  static int first_bad_utf8_line(const std::string& text) {
    int line = 1;
    for (size_t k = 0; k < text.size();) {
      const unsigned char c = static_cast<unsigned char>(text[k]);
      if (c == '\n') ++line;
      // continuation bytes after a lead byte: 0 for ASCII, 1-3 for 110xxxxx, 1110xxxx, 11110xxx
      int extra = -1;
      if (c < 0x80)
        extra = 0;
      else if ((c >> 5) == 0x6)
        extra = 1;
      else if ((c >> 4) == 0xE)
        extra = 2;
      else if ((c >> 3) == 0x1E)
        extra = 3;
      if (extra < 0 || k + extra >= text.size() + (extra == 0)) return line;  // or cut by the end
      for (int e = 1; e <= extra; ++e)
        if ((static_cast<unsigned char>(text[k + e]) >> 6) != 0x2) return line;
      k += 1 + extra;
    }
    return 0;
  }

  // Lines without comments; a flow collection open at a line's end continues on the next lines.
  void split(const std::string& text) {
    if (const int bad = first_bad_utf8_line(text)) fail(bad, "a byte sequence that is not UTF-8");
    size_t pos = 0;
    int number = 0;
    bool content_seen = false;
    Line pending{0, "", 0};
    int open = 0;  // unclosed [ and { of the pending flow collection
    while (pos <= text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      std::string raw = text.substr(pos, end - pos);
      pos = end + 1;
      ++number;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      int indent = 0;
      while (indent < static_cast<int>(raw.size()) && raw[indent] == ' ') ++indent;
      if (indent < static_cast<int>(raw.size()) && raw[indent] == '\t' && open == 0)
        fail(number, "a tab in the indentation (YAML indents with spaces)");
      const std::string body = trim(strip_comment(raw.substr(indent), number, &open));
      if (open < 0) fail(number, "a ] or } that closes nothing");
      if (pending.number != 0) {  // inside a flow collection
        pending.text += " " + body;
        if (open == 0) {
          lines_.push_back(pending);
          pending = {0, "", 0};
        }
        continue;
      }
      if (body.empty()) continue;
      if (body == "---" || body.rfind("--- ", 0) == 0) {
        if (content_seen) fail(number, "a second document (---): one document per file");
        if (trim(body.substr(3)).empty()) continue;
        fail(number, "content after ---");
      }
      if (body == "..." || body[0] == '%')
        fail(number, "unsupported YAML feature (directives and document ends)");
      content_seen = true;
      if (open > 0)
        pending = {indent, body, number};
      else
        lines_.push_back({indent, body, number});
    }
    if (pending.number != 0) fail(pending.number, "a [ or { that is never closed");
  }

  // Calls visit(k) for each character of t outside quoted strings (a quote opens at the start or
  // after a blank, a bracket, a comma, a colon or a dash) until visit returns true; returns where
  // it stopped (npos at the end) and in *open_quote whether a quoted string was left open.
  template <class Visit>
  static size_t scan_unquoted(const std::string& t, Visit visit, bool* open_quote = nullptr) {
    char quote = 0;
    for (size_t k = 0; k < t.size(); ++k) {
      const char c = t[k];
      if (quote) {
        if (quote == '"' && c == '\\')
          ++k;
        else if (c == quote)
          quote = 0;
      } else if ((c == '"' || c == '\'') &&
                 (k == 0 || std::string(" \t[{,:-").find(t[k - 1]) != std::string::npos)) {
        quote = c;
      } else if (visit(k)) {
        return k;
      }
    }
    if (open_quote) *open_quote = quote != 0;
    return std::string::npos;
  }

  // The line without its comment; counts the flow brackets it leaves open into *open.
  std::string strip_comment(const std::string& s, int number, int* open) const {
    bool open_quote = false;
    const size_t hash = scan_unquoted(
        s,
        [&](size_t k) {
          const char c = s[k];
          if (c == '[' || c == '{') ++*open;
          if (c == ']' || c == '}') --*open;
          return c == '#' && (k == 0 || is_blank(s[k - 1]));
        },
        &open_quote);
    if (hash != std::string::npos) return s.substr(0, hash);
    if (open_quote && *open == 0) fail(number, "an unterminated quoted string");
    return s;
  }

  static bool is_dash(const std::string& t) { return t == "-" || t.rfind("- ", 0) == 0; }

  // the ':' that ends a mapping key (followed by a blank or the end, outside quotes and
  // brackets), or npos
  static size_t key_colon(const std::string& t) {
    int depth = 0;
    return scan_unquoted(t, [&](size_t k) {
      const char c = t[k];
      if (c == '[' || c == '{') ++depth;
      if (c == ']' || c == '}') --depth;
      return c == ':' && depth == 0 && (k + 1 == t.size() || is_blank(t[k + 1]));
    });
  }

  void check_depth(int depth, int line) const {
    if (depth > kMaxJsonDepth)
      fail(line, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }

  json block(size_t& i, int depth) {
    check_depth(depth, lines_[i].number);
    return is_dash(lines_[i].text) ? sequence(i, lines_[i].indent, depth)
                                   : mapping(i, lines_[i].indent, depth);
  }

  // A value after "key:" or "-" that is empty on its line: the block below, or null.
  json nested(size_t& i, int indent, int depth, bool sequence_allowed_at_indent) {
    if (i < lines_.size() && lines_[i].indent > indent) return block(i, depth + 1);
    if (sequence_allowed_at_indent && i < lines_.size() && lines_[i].indent == indent &&
        is_dash(lines_[i].text))
      return sequence(i, indent, depth + 1);
    return nullptr;
  }

  json sequence(size_t& i, int indent, int depth) {
    check_depth(depth, lines_[i].number);
    json out = json::array();
    while (i < lines_.size() && lines_[i].indent == indent && is_dash(lines_[i].text)) {
      Line& l = lines_[i];
      size_t offset = 1;
      while (offset < l.text.size() && l.text[offset] == ' ') ++offset;
      const std::string rest = l.text.substr(offset);
      if (rest.empty()) {
        ++i;
        out.push_back(nested(i, indent, depth, false));
      } else if (is_dash(rest) || key_colon(rest) != std::string::npos) {
        // "- key: value" or "- - x": a block that starts on the dash's line
        l.indent = indent + static_cast<int>(offset);
        l.text = rest;
        out.push_back(block(i, depth + 1));
      } else {
        out.push_back(scalar_or_flow(rest, l.number, depth));
        ++i;
      }
    }
    return out;
  }

  json mapping(size_t& i, int indent, int depth) {
    check_depth(depth, lines_[i].number);
    json out = json::object();
    while (i < lines_.size() && lines_[i].indent == indent && !is_dash(lines_[i].text)) {
      const Line& l = lines_[i];
      const size_t colon = key_colon(l.text);
      if (colon == std::string::npos) fail(l.number, "expected 'key: value', got '" + l.text + "'");
      const int number = l.number;
      const std::string key = key_text(trim(l.text.substr(0, colon)), number);
      if (out.contains(key)) fail(number, "the key '" + key + "' appears twice");
      const std::string value = trim(l.text.substr(colon + 1));
      ++i;
      out[key] =
          value.empty() ? nested(i, indent, depth, true) : scalar_or_flow(value, number, depth);
    }
    if (i < lines_.size() && lines_[i].indent > indent)
      fail(lines_[i].number, "unexpected indentation");
    return out;
  }

  std::string key_text(const std::string& k, int line) const {
    if (k.empty()) fail(line, "an empty key");
    if (k[0] == '"' || k[0] == '\'') {
      size_t p = 0;
      std::string s = quoted(k, p, line);
      if (p != k.size()) fail(line, "unexpected text after the quoted key");
      return s;
    }
    refuse_features(k, line);
    return k;
  }

  void refuse_features(const std::string& t, int line) const {
    if (!t.empty() && std::string("&*!|>@`").find(t[0]) != std::string::npos)
      fail(line, std::string("unsupported YAML feature '") + t[0] +
                     "' (anchors, aliases, tags and block scalars are not read)");
  }

  // A value in block context: a flow collection, a quoted string or a plain scalar to the end.
  json scalar_or_flow(const std::string& t, int line, int depth) {
    if (t[0] == '[' || t[0] == '{' || t[0] == '"' || t[0] == '\'') {
      size_t p = 0;
      json v = flow(t, p, line, depth + 1);
      skip_blanks(t, p);
      if (p != t.size()) fail(line, "unexpected text after the value: '" + t.substr(p) + "'");
      return v;
    }
    refuse_features(t, line);
    return plain(t);
  }

  static void skip_blanks(const std::string& t, size_t& p) {
    while (p < t.size() && is_blank(t[p])) ++p;
  }

  json flow(const std::string& t, size_t& p, int line, int depth) {
    check_depth(depth, line);
    skip_blanks(t, p);
    if (p >= t.size()) fail(line, "a value is missing");
    const char c = t[p];
    if (c == '"' || c == '\'') return quoted(t, p, line);
    if (c == '[' || c == '{') {
      const char close = c == '[' ? ']' : '}';
      json out = c == '[' ? json::array() : json::object();
      ++p;
      skip_blanks(t, p);
      if (p < t.size() && t[p] == close) {
        ++p;
        return out;
      }
      for (;;) {
        if (c == '[') {
          out.push_back(flow(t, p, line, depth + 1));
        } else {
          skip_blanks(t, p);
          const std::string k = (p < t.size() && (t[p] == '"' || t[p] == '\'')) ? quoted(t, p, line)
                                                                                : plain_token(t, p);
          skip_blanks(t, p);
          if (p >= t.size() || t[p] != ':') fail(line, "expected ':' after a key in {...}");
          ++p;
          if (out.contains(k)) fail(line, "the key '" + k + "' appears twice");
          out[k] = flow(t, p, line, depth + 1);
        }
        skip_blanks(t, p);
        if (p < t.size() && t[p] == ',') {
          ++p;
          continue;
        }
        if (p < t.size() && t[p] == close) {
          ++p;
          return out;
        }
        fail(line, std::string("expected ',' or '") + close + "' in a flow collection");
      }
    }
    if (c == ']' || c == '}' || c == ',') fail(line, "a value is missing");
    const std::string token = plain_token(t, p);
    refuse_features(token, line);
    return plain(token);
  }

  // a plain scalar inside a flow collection: up to , ] } or a ": "
  static std::string plain_token(const std::string& t, size_t& p) {
    const size_t start = p;
    while (p < t.size() && t[p] != ',' && t[p] != ']' && t[p] != '}' &&
           !(t[p] == ':' && (p + 1 == t.size() || is_blank(t[p + 1]) || t[p + 1] == ',')))
      ++p;
    return trim(t.substr(start, p - start));
  }

  std::string quoted(const std::string& t, size_t& p, int line) const {
    const char q = t[p++];
    std::string out;
    while (p < t.size()) {
      const char c = t[p++];
      if (q == '\'' && c == '\'') {
        if (p < t.size() && t[p] == '\'') {
          out += '\'';
          ++p;
          continue;
        }
        return out;
      }
      if (q == '"' && c == '"') return out;
      if (q == '"' && c == '\\' && p < t.size()) {
        const char e = t[p++];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
        continue;
      }
      out += c;
    }
    fail(line, "an unterminated quoted string");
  }

  // YAML 1.2 core schema: null, booleans, integers, floats (.inf, .nan), else a string
  static json plain(const std::string& t) {
    if (t.empty() || t == "~" || t == "null" || t == "Null" || t == "NULL") return nullptr;
    if (t == "true" || t == "True" || t == "TRUE") return true;
    if (t == "false" || t == "False" || t == "FALSE") return false;
    std::string s = t;
    const bool negative = s[0] == '-';
    if (s[0] == '+' || s[0] == '-') s = s.substr(1);
    if (s == ".inf" || s == ".Inf" || s == ".INF")
      return negative ? -HUGE_VAL : HUGE_VAL;  // kept: readers name the key that must be finite
    if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::nan("");
    bool digits = false, integer = true;
    for (size_t k = 0; k < s.size(); ++k) {
      const char c = s[k];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        digits = true;
      } else if (c == '.' || c == 'e' || c == 'E' ||
                 ((c == '+' || c == '-') && k > 0 && (s[k - 1] == 'e' || s[k - 1] == 'E'))) {
        integer = false;
      } else {
        return t;
      }
    }
    if (!digits) return t;
    errno = 0;
    char* end = nullptr;
    if (integer) {
      const long long v = std::strtoll(t.c_str(), &end, 10);
      if (errno == 0 && *end == '\0') return v;
      errno = 0;
    }
    const double d = std::strtod(t.c_str(), &end);
    if (*end != '\0') return t;
    return d;  // a value beyond a double's range is inf: named by the reader
  }

  std::string source_;
  std::vector<Line> lines_;
};

}  // namespace

json parse_yaml_subset(const std::string& text, const std::string& source) {
  return YamlReader(text, source).document();
}

}  // namespace ctap
