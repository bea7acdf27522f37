#include "bsgen/io/text_reader.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace bsgen::io {

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == ','; }

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b]))
    ++b;
  while (e > b && is_space(s[e - 1]))
    --e;
  return s.substr(b, e - b);
}

std::string quote(std::string_view s) {
  std::string q(s.substr(0, 40));
  for (char& c : q)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + q + (s.size() > 40 ? "...'" : "'");
}

/// `text` (the characters of `field`, perhaps rewritten) read whole as a T after one optional leading '+'; throws
/// through `r` "<what>: <noun> out of range 'field'" or "<what>: expected <a_noun>, found 'field'".
template <class T>
T parse_whole(const TextReader& r, std::string_view text, std::string_view field, std::string_view what,
              const char* noun, const char* a_noun) {
  T v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) r.fail(std::string(what) + ": " + noun + " out of range " + quote(field));
  if (ec != std::errc() || p != e) r.fail(std::string(what) + ": expected " + a_noun + ", found " + quote(field));
  return v;
}
} // namespace

TextReader::TextReader(const std::string& path, char comment) : file_(path), comment_(comment) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  // A regular file is read in one piece into a string of its size (a string stream copied a 7 MB mesh twice and
  // grew its buffer step by step); pipes and other unsized inputs go through the stream.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size >= 0 && in) {
    in.seekg(0, std::ios::beg);
    text_.resize(static_cast<std::size_t>(size));
    in.read(text_.data(), size);
    if (in.gcount() == size) return;
  }
  in.clear();
  in.seekg(0, std::ios::beg);
  std::ostringstream ss;
  ss << in.rdbuf();
  text_ = ss.str();
}

TextReader::TextReader(std::string name, std::string text, char comment)
    : file_(std::move(name)), text_(std::move(text)), comment_(comment) {}

bool TextReader::at_end() const { return pos_ >= text_.size(); }

std::optional<std::string_view> TextReader::next_line() {
  if (at_end()) return std::nullopt;
  std::size_t e = text_.find('\n', pos_);
  if (e == std::string::npos) e = text_.size();
  std::string_view line(text_.data() + pos_, e - pos_);
  pos_ = e + 1;
  ++line_no_;
  if (comment_ != '\0') {
    if (auto c = line.find(comment_); c != std::string_view::npos) line = line.substr(0, c);
  }
  return trim(line);
}

std::string_view TextReader::require_line(std::string_view what) {
  for (;;) {
    auto line = next_line();
    if (!line) throw InputError(file_, line_no_, "unexpected end of file while reading " + std::string(what));
    if (!line->empty()) return *line;
  }
}

std::string_view TextReader::require_raw_line(std::string_view what) {
  if (at_end()) throw InputError(file_, line_no_, "unexpected end of file while reading " + std::string(what));
  std::size_t e = text_.find('\n', pos_);
  if (e == std::string::npos) e = text_.size();
  std::string_view line(text_.data() + pos_, e - pos_);
  pos_ = e + 1;
  ++line_no_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::vector<std::string_view> TextReader::split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i]))
      ++i;
    std::size_t b = i;
    while (i < line.size() && !is_space(line[i]))
      ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

long long TextReader::parse_int(std::string_view field, std::string_view what) const {
  return parse_whole<long long>(*this, field, field, what, "integer", "an integer");
}

double TextReader::parse_double(std::string_view field, std::string_view what) const {
  // Fortran files may write exponents as D (1.0D-3).
  std::string s(field);
  for (char& c : s)
    if (c == 'd' || c == 'D') c = 'e';
  const double v = parse_whole<double>(*this, s, field, what, "number", "a number");
  if (!std::isfinite(v)) fail(std::string(what) + ": not a finite number " + quote(field));
  return v;
}

void TextReader::require_fields(const std::vector<std::string_view>& fields, std::size_t n,
                                std::string_view what) const {
  if (fields.size() < n)
    fail(std::string(what) + ": expected " + std::to_string(n) + " fields, found " + std::to_string(fields.size()));
}

void TextReader::fail(const std::string& message) const { throw InputError(file_, line_no_, message); }

} // namespace bsgen::io
