#pragma once
// A deliberately small, strict XML reader for the picture tests: elements,
// attributes, text, comments, the XML declaration and the five predefined
// entities. Any well-formedness error throws std::runtime_error, so parsing a
// picture is itself a check that the SVG is well formed.
#include <cctype>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mini_cursor.hpp"

namespace minixml {

struct Element {
  std::string tag;
  std::map<std::string, std::string> attrs;
  std::vector<std::unique_ptr<Element>> children;
  std::string text;  // concatenated character data directly inside this element

  [[nodiscard]] bool has(const std::string& a) const { return attrs.count(a) != 0; }
  [[nodiscard]] std::string attr(const std::string& a) const {
    auto it = attrs.find(a);
    if (it == attrs.end()) {
      throw std::runtime_error("<" + tag + "> has no attribute " + a);
    }
    return it->second;
  }
  [[nodiscard]] bool has_class(const std::string& c) const {
    auto it = attrs.find("class");
    if (it == attrs.end()) {
      return false;
    }
    const std::string& v = it->second;
    std::size_t p = 0;
    while (p <= v.size()) {
      const std::size_t q = v.find(' ', p);
      const std::string word = v.substr(p, q == std::string::npos ? std::string::npos : q - p);
      if (word == c) {
        return true;
      }
      if (q == std::string::npos) {
        break;
      }
      p = q + 1;
    }
    return false;
  }
  // Depth-first search.
  void collect(const std::string& tag_or_empty, const std::string& cls, std::vector<const Element*>& out) const {
    if ((tag_or_empty.empty() || tag == tag_or_empty) && (cls.empty() || has_class(cls))) {
      out.push_back(this);
    }
    for (const auto& c : children) {
      c->collect(tag_or_empty, cls, out);
    }
  }
  [[nodiscard]] std::vector<const Element*> all(const std::string& tag_or_empty, const std::string& cls = "") const {
    std::vector<const Element*> out;
    collect(tag_or_empty, cls, out);
    return out;
  }
  [[nodiscard]] const Element* by_id(const std::string& id) const {
    if (has("id") && attr("id") == id) {
      return this;
    }
    for (const auto& c : children) {
      if (const Element* e = c->by_id(id)) {
        return e;
      }
    }
    return nullptr;
  }
  // All text in this element and below (for <text> content checks).
  [[nodiscard]] std::string all_text() const {
    std::string s = text;
    for (const auto& c : children) {
      s += c->all_text();
    }
    return s;
  }
};

class Parser : minitext::Cursor {
 public:
  explicit Parser(const std::string& s) : Cursor(s, "XML") {}

  std::unique_ptr<Element> parse() {
    skip_ws();
    if (starts("<?xml")) {
      const auto e = t_.find("?>", p_);
      if (e == std::string::npos) {
        fail("unterminated XML declaration");
      }
      p_ = e + 2;
    }
    skip_misc();
    auto root = element();
    skip_misc();
    expect_end("content after the root element");
    return root;
  }

 private:
  void skip_misc() {
    for (;;) {
      skip_ws();
      if (starts("<!--")) {
        comment();
      } else {
        return;
      }
    }
  }
  void comment() {
    const auto e = t_.find("-->", p_ + 4);
    if (e == std::string::npos) {
      fail("unterminated comment");
    }
    if (t_.substr(p_ + 4, e - p_ - 4).find("--") != std::string::npos) {
      fail("'--' inside a comment");
    }
    p_ = e + 3;
  }
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_' || c == ':' || c == '.';
  }
  std::string name() {
    const std::size_t b = p_;
    while (p_ < t_.size() && name_char(t_[p_])) {
      ++p_;
    }
    if (b == p_) {
      fail("expected a name");
    }
    return t_.substr(b, p_ - b);
  }
  std::string unescape(const std::string& raw) const {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') {
        fail("'<' in character data");
      }
      if (raw[i] != '&') {
        out.push_back(raw[i]);
        continue;
      }
      const auto semi = raw.find(';', i);
      if (semi == std::string::npos) {
        fail("unterminated entity");
      }
      const std::string ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "amp") {
        out.push_back('&');
      } else if (ent == "lt") {
        out.push_back('<');
      } else if (ent == "gt") {
        out.push_back('>');
      } else if (ent == "quot") {
        out.push_back('"');
      } else if (ent == "apos") {
        out.push_back('\'');
      } else {
        fail("unknown entity &" + ent + ";");
      }
      i = semi;
    }
    return out;
  }
  std::unique_ptr<Element> element() {
    if (p_ >= t_.size() || t_[p_] != '<') {
      fail("expected '<'");
    }
    ++p_;
    auto e = std::make_unique<Element>();
    e->tag = name();
    for (;;) {
      skip_ws();
      if (p_ >= t_.size()) {
        fail("unterminated start tag");
      }
      if (starts("/>")) {
        p_ += 2;
        return e;
      }
      if (t_[p_] == '>') {
        ++p_;
        break;
      }
      const std::string an = name();
      skip_ws();
      if (p_ >= t_.size() || t_[p_] != '=') {
        fail("expected '=' after attribute " + an);
      }
      ++p_;
      skip_ws();
      if (p_ >= t_.size() || (t_[p_] != '"' && t_[p_] != '\'')) {
        fail("attribute value must be quoted");
      }
      const char q = t_[p_++];
      const auto end = t_.find(q, p_);
      if (end == std::string::npos) {
        fail("unterminated attribute value");
      }
      if (e->attrs.count(an) != 0) {
        fail("duplicate attribute " + an);
      }
      e->attrs[an] = unescape(t_.substr(p_, end - p_));
      p_ = end + 1;
    }
    for (;;) {
      if (p_ >= t_.size()) {
        fail("unterminated element <" + e->tag + ">");
      }
      if (starts("</")) {
        p_ += 2;
        const std::string closing = name();
        if (closing != e->tag) {
          fail("</" + closing + "> closes <" + e->tag + ">");
        }
        skip_ws();
        if (p_ >= t_.size() || t_[p_] != '>') {
          fail("expected '>'");
        }
        ++p_;
        return e;
      }
      if (starts("<!--")) {
        comment();
        continue;
      }
      if (t_[p_] == '<') {
        e->children.push_back(element());
        continue;
      }
      const auto lt = t_.find('<', p_);
      if (lt == std::string::npos) {
        fail("text runs to the end of the document");
      }
      e->text += unescape(t_.substr(p_, lt - p_));
      p_ = lt;
    }
  }
};

inline std::unique_ptr<Element> parse(const std::string& text) {
  return Parser(text).parse();
}

}  // namespace minixml
