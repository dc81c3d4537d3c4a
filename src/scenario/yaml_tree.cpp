// YAML text -> Node tree, through yaml-cpp's event parser (not YAML::Load): the events keep every
// map entry in order (so duplicate keys can be rejected; YAML::Load silently keeps one), report
// aliases and tags, and let us stop at a nesting depth before yaml-cpp's recursive descent gets
// deep. Also the small text helpers the loader's messages use.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "scenario/detail.hpp"

namespace quadmpc::scenario_detail {
namespace {

Location at(const Origin& origin, int line0, int column0) {
  if (origin.fixed_line > 0) return {origin.source, origin.fixed_line, origin.column_offset + column0 + 1};
  return {origin.source, line0 + 1, column0 + 1};
}

Location at(const Origin& origin, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0 || mark.column < 0) {
    if (origin.fixed_line > 0) return {origin.source, origin.fixed_line, origin.column_offset + 1};
    return {origin.source, 0, 0};
  }
  return at(origin, mark.line, mark.column);
}

std::string hex_byte(unsigned char c) {
  static const char* kDigits = "0123456789abcdef";
  return std::string("0x") + kDigits[c >> 4] + kDigits[c & 15];
}

/// Builds the Node tree from parser events.
class Builder : public YAML::EventHandler {
 public:
  Builder(const Origin& origin, const std::string& text) : origin_(origin), text_(text) {}

  bool has_root() const { return has_root_; }
  Node& root() { return root_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      fail(at(origin_, mark), "",
           "multiple YAML documents (expected a single document, got a second one starting here)");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    deliver(make(Node::Kind::kNull, mark));
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    std::string name = anchor >= 1 && anchor <= anchors_.size() ? anchors_[anchor - 1] : "?";
    fail(at(origin_, mark), path(),
         "aliases are not supported (expected an explicit value, got alias '*" + sanitize(name) +
             "')");
  }

  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchors_.push_back(name); }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                const std::string& value) override {
    // yaml-cpp: "?" = plain (untagged) scalar, "!" = quoted scalar, anything else = explicit tag.
    if (tag != "?" && tag != "!") reject_tag(mark, tag);
    if (tag == "!") check_closed_quote(mark);
    Node node = make(Node::Kind::kScalar, mark);
    node.quoted = tag == "!";
    node.text = value;
    deliver(std::move(node));
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(Node::Kind::kSequence, mark, tag);
  }
  void OnSequenceEnd() override { close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(Node::Kind::kMap, mark, tag);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    Node node;
    bool has_key = false;
    Node key;
  };

  Node make(Node::Kind kind, const YAML::Mark& mark) const {
    Node node;
    node.kind = kind;
    Location where = at(origin_, mark);
    node.line = where.line;
    node.column = where.column;
    return node;
  }

  void reject_tag(const YAML::Mark& mark, const std::string& tag) const {
    fail(at(origin_, mark), path(),
         "explicit tags are not supported (expected an untagged value, got tag '" + sanitize(tag) +
             "')");
  }

  /// yaml-cpp 0.7 accepts a quoted scalar that runs to the end of the text after a line break
  /// ("name: \"abc\n" loads "abc "): find the closing quote ourselves. Inside quotes the rules
  /// are exact: '' escapes a single quote, a backslash escapes the next character in "...".
  void check_closed_quote(const YAML::Mark& mark) const {
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_.size()) return;
    const char quote = text_[static_cast<std::size_t>(mark.pos)];
    if (quote != '"' && quote != '\'') return;  // "! text": a non-specific tag, not a quote
    for (std::size_t i = static_cast<std::size_t>(mark.pos) + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;
      } else if (text_[i] == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') ++i;
        else return;
      }
    }
    fail(at(origin_, mark), path(),
         std::string("unterminated quoted string (expected a closing ") + quote + ", got the end of the text)");
  }

  void open(Node::Kind kind, const YAML::Mark& mark, const std::string& tag) {
    if (!tag.empty() && tag != "?") reject_tag(mark, tag);
    // Checked before yaml-cpp recurses further: 100000 '[' stop here, at depth 65.
    if (frames_.size() >= static_cast<std::size_t>(kMaxNestingDepth))
      fail(at(origin_, mark), "",
           "nesting too deep (expected at most " + std::to_string(kMaxNestingDepth) +
               " nested maps and lists, got more)");
    frames_.push_back(Frame{make(kind, mark), false, Node{}});
  }

  void close() {
    Node node = std::move(frames_.back().node);
    frames_.pop_back();
    deliver(std::move(node));
  }

  void deliver(Node node) {
    if (frames_.empty()) {
      root_ = std::move(node);
      has_root_ = true;
      return;
    }
    Frame& top = frames_.back();
    if (top.node.kind == Node::Kind::kSequence) {
      top.node.items.push_back(std::move(node));
    } else if (!top.has_key) {
      top.key = std::move(node);
      top.has_key = true;
    } else {
      // An empty value ("key:" then a new line) is marked at the next token: report the key's
      // position instead.
      if (node.kind == Node::Kind::kNull && node.line != top.key.line) {
        node.line = top.key.line;
        node.column = top.key.column;
      }
      top.node.entries.emplace_back(std::move(top.key), std::move(node));
      top.has_key = false;
    }
  }

  /// Key path of the node being built, for messages.
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      std::string segment;
      if (f.node.kind == Node::Kind::kSequence) segment = std::to_string(f.node.items.size());
      else if (f.has_key) segment = f.key.kind == Node::Kind::kScalar ? sanitize(f.key.text) : "?";
      else continue;
      p += p.empty() ? segment : "." + segment;
    }
    return p;
  }

  Origin origin_;
  const std::string& text_;
  std::vector<Frame> frames_;
  std::vector<std::string> anchors_;
  Node root_;
  bool has_root_ = false;
  int documents_ = 0;
};

/// Fast bound on flow nesting ("[[[[..." or "{{{{..."), before yaml-cpp sees the text: its
/// scanner reads a whole unterminated flow before the first event (2 s for 1 MB of '['), and
/// then reports a position halfway. Brackets inside quotes and comments are skipped; in block
/// context only a bracket that starts a value counts. The heuristic errs on the side of missing
/// a bracket; the Builder's depth check is the exact one.
void check_flow_depth(const std::string& text, const Origin& origin) {
  int depth = 0, line = 0, column = 0;
  char quote = 0;
  bool comment = false;
  char previous = '\n';
  for (std::size_t i = 0; i < text.size(); ++i, ++column) {
    const char c = text[i];
    if (c == '\n') {
      comment = false;
      previous = c;
      ++line;
      column = -1;
      continue;
    }
    if (comment) continue;
    if (quote == '\'') {
      if (c == '\'') {
        if (i + 1 < text.size() && text[i + 1] == '\'') ++i, ++column;  // '' escape
        else quote = 0;
      }
      continue;
    }
    if (quote == '"') {
      if (c == '\\') ++i, ++column;
      else if (c == '"') quote = 0;
      continue;
    }
    const bool after_space = previous == '\n' || previous == ' ' || previous == '\t';
    const bool value_start = after_space || previous == '[' || previous == '{' || previous == ',' ||
                             (depth > 0 && previous == ':');
    if (c == '#' && after_space) {
      comment = true;
    } else if ((c == '\'' || c == '"') && value_start) {
      quote = c;
    } else if ((c == '[' || c == '{') && (depth > 0 || value_start)) {
      if (++depth > kMaxNestingDepth)
        fail(at(origin, line, column), "",
             "nesting too deep (expected at most " + std::to_string(kMaxNestingDepth) +
                 " nested maps and lists, got more)");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    previous = c;
  }
}

}  // namespace

void fail(const Location& where, const std::string& key_path, const std::string& message) {
  throw InputError(where.source, where.line, where.column, key_path, message);
}

void check_text(const std::string& text, const Origin& origin) {
  if (text.size() > kMaxInputBytes)
    fail(at(origin, 0, 0), "",
         "input too large (expected at most " + std::to_string(kMaxInputBytes) + " bytes, got " +
             std::to_string(text.size()) + ")");
  int line = 0, column = 0;
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = bytes[i];
    if (c == 0) fail(at(origin, line, column), "", "NUL byte (expected UTF-8 text, got byte 0x00)");
    if (c == '\n' && origin.fixed_line == 0) {
      ++line;
      column = 0;
      ++i;
      continue;
    }
    if (c < 0x80) {
      // Tab anywhere; CR only in a file (CR LF line ends); no line breaks in a --set value.
      const bool allowed = c >= 0x20 ? c != 0x7f : c == '\t' || (c == '\r' && origin.fixed_line == 0);
      if (!allowed)
        fail(at(origin, line, column), "",
             "control character (expected printable UTF-8 text, got byte " + hex_byte(c) + ")");
      ++i;
      ++column;
      continue;
    }
    // Multi-byte UTF-8 sequence: lead byte, continuation count, no overlong forms, no
    // surrogates, nothing above U+10FFFF.
    int extra = 0;
    std::uint32_t cp = 0;
    if (c >= 0xc2 && c <= 0xdf) { extra = 1; cp = c & 0x1f; }
    else if (c >= 0xe0 && c <= 0xef) { extra = 2; cp = c & 0x0f; }
    else if (c >= 0xf0 && c <= 0xf4) { extra = 3; cp = c & 0x07; }
    else fail(at(origin, line, column), "", "invalid UTF-8 (expected UTF-8 text, got byte " + hex_byte(c) + ")");
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= n || (bytes[i + k] & 0xc0) != 0x80)
        fail(at(origin, line, column), "",
             "invalid UTF-8 (expected UTF-8 text, got byte " + hex_byte(c) + ")");
      cp = (cp << 6) | (bytes[i + k] & 0x3f);
    }
    const bool overlong = (extra == 2 && cp < 0x800) || (extra == 3 && cp < 0x10000);
    if (overlong || (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff)
      fail(at(origin, line, column), "",
           "invalid UTF-8 (expected UTF-8 text, got byte " + hex_byte(c) + ")");
    i += static_cast<std::size_t>(extra) + 1;
    column += extra + 1;  // columns count bytes, as yaml-cpp's marks do
  }
}

Node parse_document(const std::string& text, const Origin& origin, bool allow_empty) {
  check_text(text, origin);
  check_flow_depth(text, origin);
  std::istringstream in(text);
  Builder builder(origin, text);
  try {
    YAML::Parser parser(in);
    if (parser.HandleNextDocument(builder)) parser.HandleNextDocument(builder);  // 2nd throws
  } catch (const YAML::Exception& e) {  // ParserException, DeepRecursion, ...
    if (e.msg == YAML::ErrorMsg::UNKNOWN_ANCHOR)  // an alias to an undefined anchor
      fail(at(origin, e.mark), "",
           "aliases are not supported (expected an explicit value, got an alias to an undefined anchor)");
    fail(at(origin, e.mark), "", "YAML syntax error: " + sanitize(e.msg));
  }
  if (!builder.has_root() || builder.root().kind == Node::Kind::kNull) {
    if (allow_empty) {
      Node null;
      Location where = at(origin, 0, 0);
      null.line = where.line;
      null.column = where.column;
      return null;
    }
    fail(at(origin, 0, 0), "", "empty scenario (expected a mapping of keys, got no content)");
  }
  return std::move(builder.root());
}

std::string sanitize(const std::string& text) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= kMax) {
      // Do not cut a UTF-8 sequence in half.
      while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xc0) == 0x80) out.pop_back();
      if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xc0) out.pop_back();
      return out + "...";
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) out += "\\x" + hex_byte(c).substr(2);
    else out += static_cast<char>(c);
  }
  return out;
}

std::string describe(const Node& node) {
  switch (node.kind) {
    case Node::Kind::kNull:
      return "null";
    case Node::Kind::kMap:
      return node.entries.empty() ? "an empty map" : "a map";
    case Node::Kind::kSequence:
      return node.items.empty() ? "an empty list" : "a list of " + std::to_string(node.items.size());
    case Node::Kind::kScalar:
      return node.quoted ? std::string("the string \"") + sanitize(node.text) + "\""
                         : std::string("'") + sanitize(node.text) + "'";
  }
  return "?";
}

std::string format_double(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

int edit_distance(const std::string& a, const std::string& b) {
  // Keys are short; cap the work for a pathological 1 MB key.
  const std::size_t n = std::min<std::size_t>(a.size(), 64), m = std::min<std::size_t>(b.size(), 64);
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

}  // namespace quadmpc::scenario_detail
