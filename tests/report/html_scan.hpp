#pragma once
// Test helper: a small scanner for the review page (ours, or Chromium's --dump-dom serialisation of
// it) and the checker that every data-src value matches the JSON file it names.

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace tipforge::testing {

/// One element start tag with its attributes and the text directly after it (up to the next tag).
struct HtmlElement {
  std::string tag;                           ///< lower-case name
  std::map<std::string, std::string> attrs;  ///< unescaped attribute values
  std::string text;                          ///< unescaped text up to the next '<'
};

inline std::string html_unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::size_t end = s.find(';', i);
    if (end == std::string::npos) {
      out += s[i];
      continue;
    }
    const std::string name = s.substr(i + 1, end - i - 1);
    if (name == "amp") {
      out += '&';
    } else if (name == "lt") {
      out += '<';
    } else if (name == "gt") {
      out += '>';
    } else if (name == "quot") {
      out += '"';
    } else if (name == "#39" || name == "apos") {
      out += '\'';
    } else if (name == "nbsp") {
      out += "\xc2\xa0";
    } else {
      out += s.substr(i, end - i + 1);
    }
    i = end;
  }
  return out;
}

/// Token stream of an HTML document: start tags (with attributes), end tags and text.
struct HtmlToken {
  enum class Kind { start, end, text } kind = Kind::text;
  HtmlElement element;  ///< tag, attrs (start) or tag (end)
  std::string text;     ///< text (unescaped)
};

inline std::vector<HtmlToken> tokenize_html(const std::string& html) {
  std::vector<HtmlToken> tokens;
  std::size_t i = 0;
  const auto raw_text_end = [&](const std::string& tag, std::size_t from) {
    const std::size_t end = html.find("</" + tag, from);
    return end == std::string::npos ? html.size() : end;
  };
  while (i < html.size()) {
    if (html.compare(i, 4, "<!--") == 0) {
      const std::size_t end = html.find("-->", i);
      i = end == std::string::npos ? html.size() : end + 3;
      continue;
    }
    if (html[i] == '<' && i + 1 < html.size() && html[i + 1] == '!') {  // doctype
      i = html.find('>', i) + 1;
      continue;
    }
    if (html[i] == '<') {
      HtmlToken token;
      std::size_t j = i + 1;
      const bool closing = j < html.size() && html[j] == '/';
      if (closing) ++j;
      std::string tag;
      while (j < html.size() && (std::isalnum(static_cast<unsigned char>(html[j])) || html[j] == '-')) {
        tag += static_cast<char>(std::tolower(static_cast<unsigned char>(html[j++])));
      }
      token.kind = closing ? HtmlToken::Kind::end : HtmlToken::Kind::start;
      token.element.tag = tag;
      // Attributes: name, name=value, name="value", name='value'.
      while (j < html.size() && html[j] != '>') {
        while (j < html.size() && (std::isspace(static_cast<unsigned char>(html[j])) || html[j] == '/')) ++j;
        if (j >= html.size() || html[j] == '>') break;
        std::string name;
        while (j < html.size() && html[j] != '=' && html[j] != '>' &&
               !std::isspace(static_cast<unsigned char>(html[j]))) {
          name += static_cast<char>(std::tolower(static_cast<unsigned char>(html[j++])));
        }
        std::string value;
        if (j < html.size() && html[j] == '=') {
          ++j;
          if (j < html.size() && (html[j] == '"' || html[j] == '\'')) {
            const char quote = html[j++];
            const std::size_t end = html.find(quote, j);
            value = html.substr(j, end - j);
            j = end + 1;
          } else {
            while (j < html.size() && html[j] != '>' && !std::isspace(static_cast<unsigned char>(html[j])))
              value += html[j++];
          }
        }
        if (!name.empty()) token.element.attrs[name] = html_unescape(value);
      }
      i = j + 1;
      tokens.push_back(token);
      if (!closing && (tag == "script" || tag == "style")) {  // raw text
        const std::size_t end = raw_text_end(tag, i);
        HtmlToken text;
        text.text = html.substr(i, end - i);
        tokens.push_back(text);
        i = end;
      }
      continue;
    }
    const std::size_t end = html.find('<', i);
    HtmlToken text;
    text.text = html_unescape(html.substr(i, (end == std::string::npos ? html.size() : end) - i));
    tokens.push_back(text);
    i = end == std::string::npos ? html.size() : end;
  }
  return tokens;
}

/// Start tags with the text right after each.
inline std::vector<HtmlElement> html_elements(const std::string& html) {
  std::vector<HtmlElement> elements;
  const std::vector<HtmlToken> tokens = tokenize_html(html);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].kind != HtmlToken::Kind::start) continue;
    HtmlElement e = tokens[i].element;
    if (i + 1 < tokens.size() && tokens[i + 1].kind == HtmlToken::Kind::text) e.text = tokens[i + 1].text;
    elements.push_back(e);
  }
  return elements;
}

/// Text of the document outside elements that may hold digits: elements with data-src, <code>,
/// <script>, <style>, <title>, and class "ref" (paper references) or "math" (notation).
inline std::string text_outside_sources(const std::string& html) {
  static const std::set<std::string> void_tags = {"img", "meta", "br", "hr", "link", "input", "col", "source", "wbr"};
  std::vector<bool> exempt_stack;
  std::vector<std::string> tag_stack;
  std::string out;
  for (const HtmlToken& t : tokenize_html(html)) {
    if (t.kind == HtmlToken::Kind::start) {
      if (void_tags.count(t.element.tag) != 0) continue;
      const auto cls = t.element.attrs.find("class");
      const bool classy = cls != t.element.attrs.end() && (cls->second.find("ref") != std::string::npos ||
                                                           cls->second.find("math") != std::string::npos);
      const bool exempt = t.element.attrs.count("data-src") != 0 || classy || t.element.tag == "code" ||
                          t.element.tag == "script" || t.element.tag == "style" || t.element.tag == "title";
      exempt_stack.push_back(exempt || (!exempt_stack.empty() && exempt_stack.back()));
      tag_stack.push_back(t.element.tag);
    } else if (t.kind == HtmlToken::Kind::end) {
      // Pop to the matching start tag (tolerates omitted end tags).
      for (std::size_t k = tag_stack.size(); k-- > 0;) {
        if (tag_stack[k] == t.element.tag) {
          tag_stack.resize(k);
          exempt_stack.resize(k);
          break;
        }
      }
    } else if (exempt_stack.empty() || !exempt_stack.back()) {
      out += t.text;
      out += ' ';
    }
  }
  return out;
}

/// Half a unit of the last printed digit of `printed` (e.g. "0.418" → 0.0005, "1.2e-05" → 5e-07,
/// "18210" → 0.5).
inline double printed_tolerance(const std::string& printed) {
  std::string mantissa = printed;
  int exponent = 0;
  const std::size_t e = printed.find_first_of("eE");
  if (e != std::string::npos) {
    mantissa = printed.substr(0, e);
    exponent = std::atoi(printed.c_str() + e + 1);
  }
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals) * (1 + 1e-9);
}

/// Result of check_data_sources().
struct DataSourceCheck {
  std::size_t numbers = 0;              ///< numbers compared
  std::size_t strings = 0;              ///< strings compared
  std::size_t booleans = 0;             ///< booleans compared
  std::vector<std::string> mismatches;  ///< one line per failure
};

/// For every element with data-src="FILE#POINTER", resolves POINTER in dir/FILE and compares its
/// value with the element's text: numbers within the printed precision, strings exactly, booleans
/// with the element's data-bool.
inline DataSourceCheck check_data_sources(const std::string& html, const std::filesystem::path& dir) {
  DataSourceCheck check;
  std::map<std::string, nlohmann::json> files;
  for (const HtmlElement& e : html_elements(html)) {
    const auto it = e.attrs.find("data-src");
    if (it == e.attrs.end()) continue;
    const std::string& src = it->second;
    const std::size_t hash = src.find('#');
    if (hash == std::string::npos) {
      check.mismatches.push_back(src + ": no '#'");
      continue;
    }
    const std::string file = src.substr(0, hash);
    const std::string pointer = src.substr(hash + 1);
    if (files.count(file) == 0) {
      std::ifstream in(dir / file);
      if (!in) {
        check.mismatches.push_back(src + ": cannot open " + (dir / file).string());
        continue;
      }
      files[file] = nlohmann::json::parse(in);
    }
    const nlohmann::json& doc = files[file];
    const nlohmann::json::json_pointer ptr(pointer);
    if (!doc.contains(ptr)) {
      check.mismatches.push_back(src + ": pointer not in the file");
      continue;
    }
    const nlohmann::json& value = doc.at(ptr);
    if (value.is_number()) {
      ++check.numbers;
      char* end = nullptr;
      const double printed = std::strtod(e.text.c_str(), &end);
      if (end == e.text.c_str()) {
        check.mismatches.push_back(src + ": printed '" + e.text + "' is not a number");
      } else if (std::abs(printed - value.get<double>()) > printed_tolerance(e.text)) {
        check.mismatches.push_back(src + ": printed " + e.text + ", file has " + value.dump());
      }
    } else if (value.is_string()) {
      ++check.strings;
      if (e.text != value.get<std::string>()) {
        check.mismatches.push_back(src + ": printed '" + e.text + "', file has " + value.dump());
      }
    } else if (value.is_boolean()) {
      ++check.booleans;
      const auto b = e.attrs.find("data-bool");
      if (b == e.attrs.end() || b->second != (value.get<bool>() ? "true" : "false")) {
        check.mismatches.push_back(src + ": boolean shown as '" + e.text + "', file has " + value.dump());
      }
    } else {
      check.mismatches.push_back(src + ": names a " + std::string(value.type_name()) + ", not a value");
    }
  }
  return check;
}

}  // namespace tipforge::testing
