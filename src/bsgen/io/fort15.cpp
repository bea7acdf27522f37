#include "bsgen/io/fort15.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "bsgen/io/text_reader.hpp"

namespace bsgen::io {

namespace {

std::string_view trim_blanks(std::string_view s) {
  const auto is_ws = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (!s.empty() && is_ws(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && is_ws(s.back()))
    s.remove_suffix(1);
  return s;
}

std::string_view strip_comment(std::string_view s) {
  if (auto c = s.find('!'); c != std::string_view::npos) s = s.substr(0, c);
  return trim_blanks(s);
}

std::string comment_of(std::string_view s) {
  auto c = s.find('!');
  if (c == std::string_view::npos) return {};
  return std::string(trim_blanks(s.substr(c + 1)));
}

bool is_int(std::string_view t) {
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  return !t.empty() && std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_number(std::string_view t) {
  std::string s(t);
  for (char& c : s)
    if (c == 'd' || c == 'D') c = 'e';
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  double v = 0.0;
  auto [p, ec] = std::from_chars(b, e, v);
  return b != e && ec == std::errc() && p == e;
}

bool all_numbers(const std::vector<std::string_view>& f) {
  return std::all_of(f.begin(), f.end(), [](std::string_view t) { return is_number(t); });
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    std::string line = text.substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(std::move(line));
    pos = e + 1;
  }
  return out;
}

/// True when the meteorology selected by NWS needs the WTIMINC line between REFTIM and RNDAY: any wind format other
/// than 0 and 1 (which read fort.22 every step), or any wave/ice coupling digit (hundreds and above).
bool needs_wtiminc(int nws) {
  const int a = std::abs(nws);
  const int wind = a % 100;
  return (wind != 0 && wind != 1) || a >= 100;
}

/// IDEN follows IM for the baroclinic run modes (20, 21, 30, 31, or a 6-digit IM whose last digit is > 4).
bool needs_iden(int im) { return im == 20 || im == 21 || im == 30 || im == 31 || (im >= 100000 && im % 10 > 4); }

struct Peeked {
  std::size_t index; // 0-based line index
  std::vector<std::string_view> fields;
};

class Fort15Parser {
public:
  Fort15Parser(const std::string& name, const std::vector<std::string>& lines, const std::string& text, Fort15Variant v,
               int neta)
      : name_(name), reader_(name, text), neta_(neta) {
    f_.lines = lines;
    f_.variant = v;
  }

  Fort15 run() {
    f_.rundes = title("RUNDES");
    f_.runid = title("RUNID");
    if (f_.variant == Fort15Variant::Plain)
      plain_header();
    else
      dg_header();
    potential_and_forcing();
    if (f_.variant == Fort15Variant::Plain) {
      f_.anginn = real("ANGINN");
      flux_section();
    }
    stations_and_output();
    return std::move(f_);
  }

  Diagnostics diag;

private:
  // ---- line access -------------------------------------------------------------------------------------------
  std::size_t index() const { return reader_.line_number() - 1; } // of the line last read

  std::string title(std::string_view what) { return std::string(strip_comment(reader_.require_raw_line(what))); }

  std::vector<std::string_view> fields(std::string_view what, std::size_t n = 1) {
    auto f = TextReader::split(reader_.require_line(what));
    reader_.require_fields(f, n, what);
    return f;
  }

  int integer(std::string_view what) {
    auto f = fields(what);
    return to_int(f[0], what);
  }

  int to_int(std::string_view t, std::string_view what) const {
    const long long v = reader_.parse_int(t, what);
    if (v < -2147483647LL || v > 2147483647LL) reader_.fail(std::string(what) + ": integer out of range");
    return static_cast<int>(v);
  }

  double real(std::string_view what) { return reader_.parse_double(fields(what)[0], what); }

  int count(std::string_view what) {
    const int n = integer(what);
    if (n < 0) reader_.fail(std::string(what) + ": negative count " + std::to_string(n));
    // Every counted item takes at least one line: a larger count cannot be honoured (and must not allocate).
    if (static_cast<std::size_t>(n) > f_.lines.size() - index())
      reader_.fail(std::string(what) + ": count " + std::to_string(n) + " exceeds the lines left in the file");
    return n;
  }

  /// The next non-blank line after the one last read, without consuming it.
  std::optional<Peeked> peek(std::size_t skip = 0) const {
    for (std::size_t i = reader_.line_number(); i < f_.lines.size(); ++i) {
      auto s = strip_comment(f_.lines[i]);
      if (s.empty()) continue;
      if (skip-- == 0) return Peeked{i, TextReader::split(s)};
    }
    return std::nullopt;
  }

  [[noreturn]] void fail_at(std::size_t idx, const std::string& msg) const { throw InputError(name_, idx + 1, msg); }

  std::string name_line(std::string_view what) {
    auto f = fields(what);
    if (is_number(f[0]))
      reader_.fail(std::string(what) + ": expected a constituent name, found the number '" + std::string(f[0]) +
                   "' (is the constituent count larger than the list?)");
    return std::string(f[0]);
  }

  /// One constituent of a forcing list: its name line (`name_what`), then a line of at least N numbers whose names
  /// `values` lists, separated by single spaces (also the description of the line in messages).
  template <std::size_t N>
  std::pair<std::string, std::array<double, N>> constituent(std::string_view name_what, std::string_view values) {
    std::string name = name_line(name_what);
    auto f = fields(values, N);
    const std::vector<std::string_view> names = TextReader::split(values);
    std::array<double, N> v{};
    for (std::size_t i = 0; i < N; ++i)
      v[i] = reader_.parse_double(f[i], names[i]);
    return {std::move(name), v};
  }

  // ---- dialect-specific headers ------------------------------------------------------------------------------
  void ihot_line() {
    auto f = fields("IHOT");
    f_.ihot = to_int(f[0], "IHOT");
    if (f.size() > 1) f_.ihot_file = std::string(f[1]);
  }

  void common_flags_tail() {
    f_.ncor = integer("NCOR");
    f_.ntip = integer("NTIP");
    f_.nws = integer("NWS");
    f_.nramp = integer("NRAMP");
    f_.g = real("G");
    if (!(f_.g > 0.0)) reader_.fail("G: gravity must be positive");
  }

  void plain_header() {
    f_.has_plain_controls = true;
    f_.nfover = integer("NFOVER");
    f_.nabout = integer("NABOUT");
    f_.nscreen = integer("NSCREEN");
    ihot_line();
    f_.ics = integer("ICS");
    f_.im = integer("IM");
    if (needs_iden(f_.im)) {
      f_.iden = integer("IDEN");
      f_.has_iden = true;
    }
    f_.nolibf = integer("NOLIBF");
    f_.nolifa = integer("NOLIFA");
    f_.nolica = integer("NOLICA");
    f_.nolicat = integer("NOLICAT");
    f_.nwp = count("NWP");
    for (int j = 0; j < f_.nwp; ++j)
      f_.nodal_attributes.push_back(std::string(fields("nodal attribute name")[0]));
    common_flags_tail();
    f_.tau0 = real("TAU0");
    if (f_.tau0 == -5.0) fields("Tau0FullDomainMin Tau0FullDomainMax", 2);
    f_.dt = real("DTDP");
    f_.statim = real("STATIM");
    f_.reftim = real("REFTIM");
    if (needs_wtiminc(f_.nws)) real("WTIMINC");
    f_.rnday = real("RNDAY");
    f_.dramp = real("DRAMP");
    {
      auto f = fields("A00 B00 C00", 3);
      f_.a00 = reader_.parse_double(f[0], "A00");
      f_.b00 = reader_.parse_double(f[1], "B00");
      f_.c00 = reader_.parse_double(f[2], "C00");
    }
    {
      auto f = fields("H0");
      f_.h0 = reader_.parse_double(f[0], "H0");
      if (f_.nolifa == 2 && f.size() >= 4) {
        f_.nodedrymin = to_int(f[1], "NODEDRYMIN");
        f_.nodewetmin = to_int(f[2], "NODEWETMIN");
        f_.velmin = reader_.parse_double(f[3], "VELMIN");
        f_.has_wetdry_controls = true;
      }
    }
    slam_sfea();
    switch (f_.nolibf) {
    case 0:
      f_.tau = real("TAU");
      f_.has_tau = true;
      break;
    case 2: {
      auto f = fields("CF HBREAK FTHETA FGAMMA", 4);
      f_.cf = reader_.parse_double(f[0], "CF");
      f_.hbreak = reader_.parse_double(f[1], "HBREAK");
      f_.ftheta = reader_.parse_double(f[2], "FTHETA");
      f_.fgamma = reader_.parse_double(f[3], "FGAMMA");
      f_.has_cf = f_.has_hybrid_friction = true;
      break;
    }
    default:
      f_.cf = real("CF");
      if (f_.nolibf != 1) diag.warn(name_, index() + 1, "unusual NOLIBF " + std::to_string(f_.nolibf) + ", read as CF");
      f_.has_cf = true;
    }
    f_.eslm = real("ESLM");
    // ADCIRC reads CORI unconditionally (it is ignored when NCOR = 1).
    f_.cori = real("CORI");
  }

  void dg_header() {
    f_.has_dg_controls = true;
    ihot_line();
    f_.ics = integer("ICS");
    f_.nolibf = integer("NOLIBF");
    f_.nwp = integer("NWP");
    common_flags_tail();
    const int nquad = count("NQUAD (number of quadrature points)");
    for (int q = 0; q < nquad; ++q) {
      auto f = fields("quadrature point", 3);
      f_.quadrature_points.push_back({reader_.parse_double(f[0], "quadrature xi"),
                                      reader_.parse_double(f[1], "quadrature eta"),
                                      reader_.parse_double(f[2], "quadrature weight")});
    }
    f_.ndtvar = integer("NDTVAR");
    f_.dt = real("DT");
    f_.statim = real("STATIM");
    f_.reftim = real("REFTIM");
    f_.rnday = real("RNDAY");
    f_.irk = integer("IRK");
    f_.islope = integer("ISLOPE");
    f_.itrans = integer("ITRANS");
    f_.convcr = real("CONVCR");
    f_.dramp = real("DRAMP");
    f_.h0 = real("H0");
    slam_sfea();
    f_.tau = real("TAU");
    f_.cf = real("CF");
    f_.has_tau = f_.has_cf = true;
    f_.nvisc = integer("NVISC");
    f_.eslm = real("ESL");
    f_.cori = real("CORI");
    if (f_.nws != 0)
      diag.warn(name_, 0,
                "NWS = " + std::to_string(f_.nws) +
                    " in a DG-style fort.15: meteorological lines are not "
                    "interpreted");
  }

  void slam_sfea() {
    auto f = fields("SLAM0 SFEA0", 2);
    f_.slam0 = reader_.parse_double(f[0], "SLAM0");
    f_.sfea0 = reader_.parse_double(f[1], "SFEA0");
    if (std::abs(f_.sfea0) > 90.0) reader_.fail("SFEA0: latitude outside [-90, 90]");
    if (f_.ics != 1 && f_.ics != 2)
      diag.warn(name_, 0, "unusual ICS " + std::to_string(f_.ics) + " (expected 1 = Cartesian or 2 = spherical)");
  }

  // ---- forcing -------------------------------------------------------------------------------------------------
  void potential_and_forcing() {
    const int ntif = count("NTIF");
    f_.tidal_potential_lines.begin = index();
    for (int k = 0; k < ntif; ++k) {
      auto [name, v] = constituent<5>("TIPOTAG (tidal potential constituent name)", "TPK AMIGT ETRF FFT FACET");
      f_.tidal_potential.push_back({std::move(name), v[0], v[1], v[2], v[3], v[4]});
    }
    f_.tidal_potential_lines.end = index() + 1;

    const int nbfr = count("NBFR");
    f_.boundary_forcing_lines.begin = index();
    for (int k = 0; k < nbfr; ++k) {
      auto [name, v] = constituent<3>("BOUNTAG (boundary forcing constituent name)", "AMIG FF FACE");
      f_.boundary_forcing.push_back({std::move(name), v[0], v[1], v[2], {}, {}}); // the EMO/EFA table follows
    }
    f_.forcing_table_lines.begin = f_.forcing_table_lines.end = index() + 1;
    bool tables = nbfr > 0;
    if (tables && f_.variant == Fort15Variant::Dg) {
      // DG files usually carry the per-node forcing in the fort.17; tables are present when a name line follows.
      auto p = peek();
      tables = p && !is_number(p->fields[0]);
    }
    if (tables) read_tables();
    f_.boundary_forcing_lines.end = index() + 1;
  }

  static bool is_table_row(const std::optional<Peeked>& p) {
    return p && p->fields.size() == 2 && all_numbers(p->fields);
  }

  void read_tables() {
    f_.has_forcing_tables = true;
    std::optional<std::size_t> expected;
    if (neta_ >= 0) expected = static_cast<std::size_t>(neta_);
    for (auto& c : f_.boundary_forcing) {
      const std::string tag = name_line("ALPHAE (name of an EMO/EFA table)");
      if (tag != c.name)
        diag.warn(name_, index() + 1, "EMO/EFA table '" + tag + "' where constituent '" + c.name + "' was expected");
      for (std::size_t j = 0;; ++j) {
        if (expected && j == *expected) break;
        auto p = peek();
        if (!is_table_row(p)) {
          if (!expected) {
            expected = j; // the first table defines NETA when the fort.14 was not given
            break;
          }
          const std::string msg = "EMO/EFA table for " + c.name + " ends after " + std::to_string(j) +
                                  " lines, expected " + std::to_string(*expected) + " (one per open-boundary node)";
          if (!p) throw InputError(name_, reader_.line_number(), msg + ": unexpected end of file");
          fail_at(p->index, msg);
        }
        auto f = fields("EMO EFA", 2);
        c.amplitude.push_back(reader_.parse_double(f[0], "EMO"));
        c.phase_deg.push_back(reader_.parse_double(f[1], "EFA"));
      }
      if (auto p = peek(); is_table_row(p))
        fail_at(p->index, "EMO/EFA table for " + c.name + " has more than " + std::to_string(*expected) +
                              " lines (one per open-boundary node)");
    }
    f_.forcing_nodes = expected.value_or(0);
    f_.forcing_table_lines.end = index() + 1;
  }

  /// Plain ADCIRC: the flux-boundary forcing (NFFR …) that follows ANGINN when the fort.14 has specified-flux
  /// boundaries. It is recognised by a one-field NFFR line where NOUTE (four fields) would otherwise be, and kept
  /// verbatim: only its extent is determined.
  void flux_section() {
    auto p = peek();
    f_.flux_lines.begin = f_.flux_lines.end = index() + 1;
    if (!p || p->fields.size() != 1 || !is_int(p->fields[0])) return;
    f_.has_flux_section = true;
    f_.nffr = integer("NFFR");
    const int n = std::max(f_.nffr, 0);
    for (int k = 0; k < n; ++k) {
      name_line("FBOUNTAG (flux forcing constituent name)");
      fields("FAMIG FFF FFACE", 3);
    }
    std::optional<std::size_t> rows;
    for (int k = 0; k < n; ++k) {
      name_line("ALPHAQ (name of a flux forcing table)");
      std::size_t j = 0;
      for (;; ++j) {
        if (rows && j == *rows) break;
        auto q = peek();
        if (!q) break;
        if (!is_number(q->fields[0])) break; // next table name
        if (k + 1 == n && !rows && looks_like_output_control(*q)) break;
        fields("QNAM QNPH", 2);
      }
      if (!rows) rows = j;
      if (j != *rows) reader_.fail("flux forcing tables differ in length");
    }
    f_.flux_lines.end = index() + 1;
  }

  /// "NOUTE TOUTSE TOUTFE NSPOOLE" followed by a one-field station count.
  bool looks_like_output_control(const Peeked& q) const {
    if (q.fields.size() != 4 || !is_int(q.fields[0]) || !is_int(q.fields[3])) return false;
    if (!is_number(q.fields[1]) || !is_number(q.fields[2])) return false;
    for (std::size_t i = q.index + 1; i < f_.lines.size(); ++i) {
      auto s = strip_comment(f_.lines[i]);
      if (s.empty()) continue;
      auto f = TextReader::split(s);
      return f.size() == 1 && is_int(f[0]);
    }
    return false;
  }

  // ---- stations and output -------------------------------------------------------------------------------------
  void output_control(std::string_view what) {
    auto f = fields(what, 4);
    to_int(f[0], what);
    reader_.parse_double(f[1], what);
    reader_.parse_double(f[2], what);
    to_int(f[3], what);
  }

  void stations(std::string_view control, std::string_view what, std::vector<Station>& out, LineRange& range) {
    output_control(control);
    range.begin = index();
    const int n = count(what);
    std::vector<std::string> comments;
    for (int k = 0; k < n; ++k) {
      // A list shorter than its count runs into the next output-control line.
      if (auto p = peek(); p && looks_like_output_control(*p))
        fail_at(p->index, std::string(what) + " = " + std::to_string(n) + " but only " + std::to_string(k) +
                              " station lines follow");
      auto f = fields("station coordinates", 2);
      Station s;
      s.x = reader_.parse_double(f[0], "station x");
      s.y = reader_.parse_double(f[1], "station y");
      if (f_.ics == 2 && std::abs(s.y) > 90.0) reader_.fail("station latitude outside [-90, 90]");
      comments.push_back(comment_of(f_.lines[index()]));
      out.push_back(s);
    }
    if (auto p = peek(); p && p->fields.size() == 2 && all_numbers(p->fields))
      fail_at(p->index, "more station lines than " + std::string(what) + " = " + std::to_string(n));
    range.end = index() + 1;
    // A comment on the first line only, or the same comment on every line, describes the columns.
    const std::size_t named = static_cast<std::size_t>(
        std::count_if(comments.begin(), comments.end(), [](const std::string& c) { return !c.empty(); }));
    const bool descriptive =
        comments.size() > 1 &&
        ((named == 1 && !comments[0].empty()) ||
         (named == comments.size() &&
          std::all_of(comments.begin(), comments.end(), [&](const std::string& c) { return c == comments[0]; })));
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k].name = (!descriptive && !comments[k].empty()) ? comments[k] : "station_" + std::to_string(k + 1);
  }

  void stations_and_output() {
    stations("NOUTE TOUTSE TOUTFE NSPOOLE", "NSTAE", f_.elevation_stations, f_.elevation_station_lines);
    stations("NOUTV TOUTSV TOUTFV NSPOOLV", "NSTAV", f_.velocity_stations, f_.velocity_station_lines);
    f_.meteorological_station_lines.begin = f_.meteorological_station_lines.end = index() + 1;
    // Meteorological stations (NWS ≠ 0): recognised by structure, an output-control line followed by a count.
    if (auto p = peek(); p && looks_like_output_control(*p)) {
      stations("NOUTM TOUTSM TOUTFM NSPOOLM", "NSTAM", f_.meteorological_stations, f_.meteorological_station_lines);
      if (f_.nws == 0) diag.warn(name_, f_.meteorological_station_lines.begin, "meteorological stations with NWS = 0");
    } else if (f_.nws != 0 && f_.variant == Fort15Variant::Plain) {
      diag.warn(name_, index() + 2, "NWS ≠ 0 but no meteorological station section");
    }
    output_control("NOUTGE TOUTSGE TOUTFGE NSPOOLGE");
    output_control("NOUTGV TOUTSGV TOUTFGV NSPOOLGV");
    f_.tail_begin = index() + 1;
  }

  std::string name_;
  TextReader reader_;
  int neta_;
  Fort15 f_;
};

const char* const kPlainMarkers[] = {"NFOVER",  "NABOUT", "NSCREEN", "NOLIFA", "NOLICA",
                                     "NOLICAT", "TAU0",   "DTDP",    "A00"};
const char* const kDgMarkers[] = {"QUADRATURE", "NQUAD", "NDTVAR", "IRK", "ISLOPE", "ITRANS", "CONVCR", "RIEMANN"};

bool has_word(const std::string& upper, std::string_view word) {
  for (std::size_t p = upper.find(word); p != std::string::npos; p = upper.find(word, p + 1)) {
    const bool left = p == 0 || !std::isalnum(static_cast<unsigned char>(upper[p - 1]));
    const std::size_t e = p + word.size();
    const bool right = e >= upper.size() || !std::isalnum(static_cast<unsigned char>(upper[e]));
    if (left && right) return true;
  }
  return false;
}

/// The detection rule documented in fort15.hpp. Returns the variant and whether the comments made it certain.
std::pair<Fort15Variant, bool> detect(const std::vector<std::string>& lines) {
  int plain = 0, dg = 0;
  for (const auto& line : lines) {
    std::string c = comment_of(line);
    if (c.empty()) continue;
    std::transform(c.begin(), c.end(), c.begin(), [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
    for (const char* m : kPlainMarkers)
      plain += has_word(c, m);
    for (const char* m : kDgMarkers)
      dg += has_word(c, m);
  }
  if (plain > 0 && dg == 0) return {Fort15Variant::Plain, true};
  if (dg > 0 && plain == 0) return {Fort15Variant::Dg, true};
  // Structure: the 9th data line after the titles is G (real) in the DG dialect, an integer flag in plain ADCIRC.
  int seen = 0;
  for (std::size_t i = 2; i < lines.size(); ++i) {
    auto s = strip_comment(lines[i]);
    if (s.empty()) continue;
    if (++seen == 9) {
      auto f = TextReader::split(s);
      return {(!f.empty() && !is_int(f[0])) ? Fort15Variant::Dg : Fort15Variant::Plain, false};
    }
  }
  return {Fort15Variant::Plain, false};
}

const char* variant_name(Fort15Variant v) { return v == Fort15Variant::Plain ? "plain ADCIRC" : "DG-ADCIRC/UTBEST"; }

} // namespace

Fort15 read_fort15_text(const std::string& name, const std::string& text, Diagnostics& diag, int neta) {
  const std::vector<std::string> lines = split_lines(text);
  const auto [variant, certain] = detect(lines);
  auto attempt = [&](Fort15Variant v, Diagnostics& d) {
    Fort15Parser p(name, lines, text, v, neta);
    Fort15 f = p.run();
    d.append(p.diag);
    return f;
  };
  try {
    return attempt(variant, diag);
  } catch (const InputError& first) {
    if (certain) throw;
    const Fort15Variant other = variant == Fort15Variant::Plain ? Fort15Variant::Dg : Fort15Variant::Plain;
    Diagnostics d;
    Fort15 f;
    try {
      f = attempt(other, d);
    } catch (const InputError&) {
      throw first;
    }
    diag.warn(name, 0,
              std::string("read as ") + variant_name(other) + " after the " + variant_name(variant) +
                  " layout failed (" + first.message() + ")");
    diag.append(d);
    return f;
  }
}

Fort15 read_fort15(const std::string& path, Diagnostics& diag, int neta) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return read_fort15_text(path, ss.str(), diag, neta);
}

} // namespace bsgen::io
