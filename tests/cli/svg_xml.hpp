// A small XML well-formedness checker for the SVG tests (no xmllint needed in CI), and helpers
// that pick elements and path vertices out of what it parsed.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace scaleup::testing::svg {

// ---------------------------------------------------------------------------------------------
// A small well-formedness checker: one root element, properly nested and closed tags, quoted and
// unique attributes, no '<' in attribute values, every '&' a known entity or character reference.
// It keeps the elements in document order with their attributes and decoded text, for the tests.
// ---------------------------------------------------------------------------------------------

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // decoded character data inside it, descendants included
  std::string attribute(const std::string& key) const {
    const auto it = attributes.find(key);
    return it == attributes.end() ? std::string() : it->second;
  }
};

class XmlChecker {
 public:
  explicit XmlChecker(std::string doc) : doc_(std::move(doc)) {}

  std::vector<Element> parse() {
    skip_space();
    if (starts("<?xml")) skip_past("?>");
    skip_misc();
    if (!starts("<")) error("no root element");
    element();
    skip_misc();
    if (pos_ != doc_.size()) error("content after the root element");
    return std::move(elements_);
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    throw std::runtime_error("XML not well formed at offset " + std::to_string(pos_) + ": " + what);
  }
  bool starts(const char* s) const { return doc_.compare(pos_, std::strlen(s), s) == 0; }
  void skip_space() {
    while (pos_ < doc_.size() && std::isspace(static_cast<unsigned char>(doc_[pos_]))) ++pos_;
  }
  void skip_past(const char* end) {
    const auto at = doc_.find(end, pos_);
    if (at == std::string::npos) error(std::string("unterminated, expected ") + end);
    pos_ = at + std::strlen(end);
  }
  void skip_misc() {  // whitespace, comments and processing instructions outside the root
    for (skip_space(); starts("<!--") || starts("<?"); skip_space()) skip_past(starts("<!--") ? "-->" : "?>");
  }
  static bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; }
  static bool name_char(char c) {
    return name_start(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
  }
  std::string name() {
    if (pos_ >= doc_.size() || !name_start(doc_[pos_])) error("expected a name");
    const std::size_t from = pos_;
    while (pos_ < doc_.size() && name_char(doc_[pos_])) ++pos_;
    return doc_.substr(from, pos_ - from);
  }
  // Decodes character data up to `stop`, checking each '&'.
  std::string characters(char stop) {
    std::string out;
    while (pos_ < doc_.size() && doc_[pos_] != stop) {
      const char c = doc_[pos_];
      if (c == '<') error("'<' inside character data or an attribute value");
      if (c != '&') {
        out += c;
        ++pos_;
        continue;
      }
      const auto semi = doc_.find(';', pos_);
      if (semi == std::string::npos) error("'&' without ';'");
      const std::string entity = doc_.substr(pos_ + 1, semi - pos_ - 1);
      static const std::map<std::string, std::string> known{
          {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
      if (known.count(entity)) {
        out += known.at(entity);
      } else if (entity.size() > 1 && entity[0] == '#') {
        out += '?';  // a character reference; its value does not matter to these tests
      } else {
        error("unknown entity &" + entity + ";");
      }
      pos_ = semi + 1;
    }
    return out;
  }
  void element() {
    ++pos_;  // '<'
    Element e;
    e.name = name();
    for (;;) {
      skip_space();
      if (starts("/>") || starts(">")) break;
      const std::string key = name();
      skip_space();
      if (!starts("=")) error("attribute " + key + " without '='");
      ++pos_;
      skip_space();
      if (pos_ >= doc_.size() || (doc_[pos_] != '"' && doc_[pos_] != '\'')) error("unquoted attribute " + key);
      const char quote = doc_[pos_++];
      const std::string value = characters(quote);
      if (pos_ >= doc_.size()) error("unterminated attribute " + key);
      ++pos_;
      if (!e.attributes.emplace(key, value).second) error("duplicate attribute " + key);
    }
    const std::size_t index = elements_.size();
    elements_.push_back(e);
    if (starts("/>")) {
      pos_ += 2;
      return;
    }
    ++pos_;  // '>'
    open_.push_back(index);
    for (;;) {
      if (pos_ >= doc_.size()) error("unclosed <" + e.name + ">");
      if (starts("</")) {
        pos_ += 2;
        if (name() != e.name) error("</...> does not match <" + e.name + ">");
        skip_space();
        if (!starts(">")) error("bad end tag");
        ++pos_;
        open_.pop_back();
        return;
      }
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("<")) {
        element();
      } else {
        const std::string text = characters('<');
        for (const std::size_t i : open_) elements_[i].text += text;
      }
    }
  }

  std::string doc_;
  std::size_t pos_ = 0;
  std::vector<Element> elements_;
  std::vector<std::size_t> open_;
};

inline std::vector<Element> parse(const std::string& svg) { return XmlChecker(svg).parse(); }

inline std::vector<Element> with(const std::vector<Element>& all, const std::string& name,
                          const std::string& cls = "") {
  std::vector<Element> out;
  for (const Element& e : all)
    if (e.name == name && (cls.empty() || e.attribute("class") == cls)) out.push_back(e);
  return out;
}

inline std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The numbers of a path's d attribute, as (x, y) pairs.
inline std::vector<std::pair<double, double>> vertices(const std::string& d) {
  std::string cleaned = d;
  for (char& c : cleaned)
    if (c == 'M' || c == 'L') c = ' ';
  std::istringstream in(cleaned);
  std::vector<std::pair<double, double>> out;
  double x, y;
  while (in >> x >> y) out.emplace_back(x, y);
  return out;
}

}  // namespace scaleup::testing::svg
