// Bounds on a text input before a parser reads it. The parsers the project uses (TinyXML under urdfdom,
// yaml-cpp, nlohmann::json) recurse once per nesting level and hold the whole document in memory: a file
// nested 100,000 levels deep overflows the stack, one of 50 MB takes gigabytes. Such an input is refused
// first, naming the file and the bound. Header-only: plug-ins read their files with it too.
#pragma once

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace haptel::sdk {

inline constexpr std::size_t kMaxTextInputBytes = std::size_t{16} << 20;  // the shipped URDF is 20 KB
inline constexpr int kMaxNesting = 100;                                   // URDF nests 4 levels, a scene file 5
inline constexpr std::size_t kMaxIndent = 200;  // columns of a YAML line's indentation (its block nesting)

struct InputBoundsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The whole file; InputBoundsError when it cannot be read or is larger than max_bytes.
inline std::string read_text_file(const std::string& path, std::size_t max_bytes = kMaxTextInputBytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputBoundsError(path + ": cannot open the file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputBoundsError(path + ": cannot read the file");
  if (static_cast<std::size_t>(size) > max_bytes)
    throw InputBoundsError(path + ": " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                           " an input may have");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(text.data(), size)) throw InputBoundsError(path + ": cannot read the file");
  return text;
}

// The deepest element nesting of an XML text. Comments, CDATA sections, declarations, processing
// instructions and quoted attribute values are skipped; a self-closing element counts for its level.
inline int xml_nesting(std::string_view xml) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  const auto skip_past = [&](std::string_view end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string_view::npos ? xml.size() : at + end.size();
  };
  while ((i = xml.find('<', i)) != std::string_view::npos) {
    if (xml.substr(i, 4) == "<!--") {
      skip_past("-->");
    } else if (xml.substr(i, 9) == "<![CDATA[") {
      skip_past("]]>");
    } else if (xml.substr(i, 2) == "<?" || xml.substr(i, 2) == "<!") {
      skip_past(">");
    } else if (xml.substr(i, 2) == "</") {
      depth = std::max(0, depth - 1);
      skip_past(">");
    } else {
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size(); ++j) {  // to the tag's end, past quoted values
        if (quote != 0) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        } else if (xml[j] == '>') {
          break;
        }
      }
      deepest = std::max(deepest, depth + 1);
      if (!(j < xml.size() && j > i + 1 && xml[j - 1] == '/')) ++depth;
      i = j + 1;
    }
  }
  return deepest;
}

// The deepest nesting of [ ] and { } outside quoted strings (and comments from '#' to the end of the line
// when `hash_comments`): JSON's, and YAML's flow collections'.
inline int bracket_nesting(std::string_view text, bool hash_comments) {
  int depth = 0, deepest = 0;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == '\\' && quote == '"')
        ++i;
      else if (c == quote)
        quote = 0;
    } else if (c == '"' || (c == '\'' && hash_comments)) {
      quote = c;
    } else if (c == '#' && hash_comments) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  return deepest;
}

// The widest indentation of a line (spaces), which bounds a YAML text's block nesting.
inline std::size_t max_indent(std::string_view text) {
  std::size_t widest = 0, column = 0;
  bool leading = true;
  for (const char c : text) {
    if (c == '\n') {
      column = 0;
      leading = true;
    } else if (leading && c == ' ') {
      widest = std::max(widest, ++column);
    } else {
      leading = false;
    }
  }
  return widest;
}

// Throws InputBoundsError when a YAML text nests deeper than the bounds above.
inline void check_yaml_nesting(std::string_view yaml, const std::string& file) {
  if (const int n = bracket_nesting(yaml, true); n > kMaxNesting)
    throw InputBoundsError(file + ": nested " + std::to_string(n) + " levels deep, more than " +
                           std::to_string(kMaxNesting));
  if (const std::size_t n = max_indent(yaml); n > kMaxIndent)
    throw InputBoundsError(file + ": a line indented " + std::to_string(n) + " columns, more than " +
                           std::to_string(kMaxIndent));
}

// Throws InputBoundsError when an XML text nests deeper than kMaxNesting.
inline void check_xml_nesting(std::string_view xml, const std::string& file) {
  if (const int n = xml_nesting(xml); n > kMaxNesting)
    throw InputBoundsError(file + ": elements nested " + std::to_string(n) + " levels deep, more than " +
                           std::to_string(kMaxNesting));
}

// Throws InputBoundsError when a JSON text nests deeper than kMaxNesting.
inline void check_json_nesting(std::string_view json, const std::string& file) {
  if (const int n = bracket_nesting(json, false); n > kMaxNesting)
    throw InputBoundsError(file + ": nested " + std::to_string(n) + " levels deep, more than " +
                           std::to_string(kMaxNesting));
}

}  // namespace haptel::sdk
