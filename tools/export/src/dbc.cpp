#include "export/dbc.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace uavexport {
namespace {

enum class Tok : std::uint8_t { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Tok type = Tok::kEnd;
  std::string text;
  int line = 0;
  int col = 0;
};

const std::set<std::string, std::less<>> kKeywords = {"VERSION",
                                                      "NS_",
                                                      "BS_",
                                                      "BU_",
                                                      "BO_",
                                                      "SG_",
                                                      "CM_",
                                                      "BA_DEF_",
                                                      "BA_DEF_DEF_",
                                                      "BA_",
                                                      "VAL_",
                                                      "VAL_TABLE_",
                                                      "SIG_VALTYPE_",
                                                      "BO_TX_BU_",
                                                      "EV_",
                                                      "ENVVAR_DATA_",
                                                      "SGTYPE_",
                                                      "SGTYPE_VAL_",
                                                      "SIG_GROUP_",
                                                      "SIG_TYPE_REF_",
                                                      "BA_DEF_SGTYPE_",
                                                      "BA_SGTYPE_",
                                                      "BA_DEF_REL_",
                                                      "BA_REL_",
                                                      "BA_DEF_DEF_REL_",
                                                      "BU_SG_REL_",
                                                      "BU_EV_REL_",
                                                      "BU_BO_REL_",
                                                      "SG_MUL_VAL_",
                                                      "CAT_DEF_",
                                                      "CAT_",
                                                      "FILTER",
                                                      "NS_DESC_",
                                                      "EV_DATA_",
                                                      "ENVVAR_DATA_"};

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : t_(text), file_(file) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    while (true) {
      skip_space_and_comments();
      if (p_ >= t_.size()) {
        break;
      }
      out.push_back(next());
    }
    Token end;
    end.line = line_;
    out.push_back(end);
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw DbcError(file_ + ":" + std::to_string(line_) + ": " + why);
  }
  void advance() {
    if (t_[p_] == '\n') {
      ++line_;
      col_ = 0;
    } else {
      ++col_;
    }
    ++p_;
  }
  void skip_space_and_comments() {
    while (p_ < t_.size()) {
      const char c = t_[p_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        advance();
      } else if (c == '/' && p_ + 1 < t_.size() && t_[p_ + 1] == '/') {
        while (p_ < t_.size() && t_[p_] != '\n') {
          advance();
        }
      } else {
        return;
      }
    }
  }
  bool digit_at(std::size_t i) const { return i < t_.size() && std::isdigit(static_cast<unsigned char>(t_[i])) != 0; }
  Token next() {
    Token tk;
    tk.line = line_;
    tk.col = col_;
    const char c = t_[p_];
    if (c == '"') {
      advance();
      std::string s;
      while (p_ < t_.size() && t_[p_] != '"') {
        if (t_[p_] == '\\' && p_ + 1 < t_.size()) {
          advance();
        }
        s.push_back(t_[p_]);
        advance();
      }
      if (p_ >= t_.size()) {
        fail("unterminated string");
      }
      advance();
      tk.type = Tok::kString;
      tk.text = std::move(s);
      return tk;
    }
    const bool sign =
        (c == '-' || c == '+') && (digit_at(p_ + 1) || (p_ + 2 < t_.size() && t_[p_ + 1] == '.' && digit_at(p_ + 2)));
    if (digit_at(p_) || sign || (c == '.' && digit_at(p_ + 1))) {
      std::string s;
      if (sign) {
        s.push_back(c);
        advance();
      }
      while (digit_at(p_)) {
        s.push_back(t_[p_]);
        advance();
      }
      if (p_ < t_.size() && t_[p_] == '.') {
        s.push_back('.');
        advance();
        while (digit_at(p_)) {
          s.push_back(t_[p_]);
          advance();
        }
      }
      if (p_ < t_.size() && (t_[p_] == 'e' || t_[p_] == 'E') &&
          (digit_at(p_ + 1) ||
           ((p_ + 2 < t_.size()) && (t_[p_ + 1] == '-' || t_[p_ + 1] == '+') && digit_at(p_ + 2)))) {
        s.push_back(t_[p_]);
        advance();
        if (t_[p_] == '-' || t_[p_] == '+') {
          s.push_back(t_[p_]);
          advance();
        }
        while (digit_at(p_)) {
          s.push_back(t_[p_]);
          advance();
        }
      }
      tk.type = Tok::kNumber;
      tk.text = std::move(s);
      return tk;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_') {
      std::string s;
      while (p_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[p_])) != 0 || t_[p_] == '_')) {
        s.push_back(t_[p_]);
        advance();
      }
      tk.type = Tok::kIdent;
      tk.text = std::move(s);
      return tk;
    }
    if (std::strchr(":|@()[],;+-", c) != nullptr && c != '\0') {
      tk.type = Tok::kPunct;
      tk.text = std::string(1, c);
      advance();
      return tk;
    }
    fail(std::string("unexpected character '") + c + "'");
  }

  std::string_view t_;
  const std::string& file_;
  std::size_t p_ = 0;
  int line_ = 1;
  int col_ = 0;
};

class Parser {
 public:
  Parser(std::vector<Token> toks, std::string file) : k_(std::move(toks)), file_(std::move(file)) {}

  DbcDatabase run() {
    db_.file = file_;
    while (peek().type != Tok::kEnd) {
      const Token& t = peek();
      if (t.type != Tok::kIdent) {
        fail(t, "expected a keyword, got '" + t.text + "'");
      }
      // The statements read; any other keyword's statement is skipped.
      struct Statement {
        const char* keyword;
        void (Parser::*read)();
      };
      static constexpr Statement kStatements[] = {
          {"VERSION", &Parser::parse_version},
          {"NS_", &Parser::skip_ns},
          {"BS_", &Parser::skip_bs},
          {"BU_", &Parser::parse_nodes},
          {"BO_", &Parser::parse_message},
          {"SG_", &Parser::parse_signal},
          {"CM_", &Parser::parse_comment},
          {"BA_DEF_DEF_", &Parser::parse_attr_default},
          {"BA_", &Parser::parse_attr},
          {"VAL_", &Parser::parse_values},
          {"SIG_VALTYPE_", &Parser::parse_valtype},
      };
      void (Parser::*read)() = &Parser::skip_statement;
      for (const Statement& st : kStatements) {
        if (t.text == st.keyword) {
          read = st.read;
          break;
        }
      }
      (this->*read)();
    }
    return std::move(db_);
  }

 private:
  void parse_version() {
    take();
    db_.version = expect(Tok::kString, "version string").text;
  }
  void skip_bs() { skip_line_of(take()); }
  [[noreturn]] void fail(const Token& at, const std::string& why) const {
    throw DbcError(file_ + ":" + std::to_string(at.line) + ": " + why);
  }
  const Token& peek(std::size_t ahead = 0) const { return k_[std::min(i_ + ahead, k_.size() - 1)]; }
  Token take() {
    Token t = peek();
    if (i_ < k_.size() - 1) {
      ++i_;
    }
    return t;
  }
  Token expect(Tok type, const char* what) {
    const Token& t = peek();
    if (t.type != type) {
      fail(t, std::string("expected ") + what + (t.type == Tok::kEnd ? ", got end of file" : ", got '" + t.text + "'"));
    }
    return take();
  }
  void expect_punct(char c) {
    const Token& t = peek();
    if (t.type != Tok::kPunct || t.text[0] != c) {
      fail(t, std::string("expected '") + c + "'" +
                  (t.type == Tok::kEnd ? ", got end of file" : ", got '" + t.text + "'"));
    }
    take();
  }
  bool at_punct(char c) const { return peek().type == Tok::kPunct && peek().text[0] == c; }
  double number(const char* what) {
    const Token t = expect(Tok::kNumber, what);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (errno != 0 || end == nullptr || *end != '\0' || !std::isfinite(v)) {
      fail(t, std::string("bad number '") + t.text + "' for " + what);
    }
    return v;
  }
  std::int64_t integer(const char* what) {
    const Token t = expect(Tok::kNumber, what);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.text.c_str(), &end, 10);
    if (errno != 0 || end == nullptr || *end != '\0') {
      fail(t, std::string("expected an integer for ") + what + ", got '" + t.text + "'");
    }
    return v;
  }
  std::uint32_t unsigned32(const char* what) {
    const Token t = expect(Tok::kNumber, what);
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(t.text.c_str(), &end, 10);
    if (errno != 0 || end == nullptr || *end != '\0' || t.text[0] == '-' || v > 0xFFFFFFFFULL) {
      fail(t, std::string("expected an unsigned 32-bit integer for ") + what + ", got '" + t.text + "'");
    }
    return static_cast<std::uint32_t>(v);
  }
  void skip_line_of(const Token& first) {
    while (peek().type != Tok::kEnd && peek().line == first.line) {
      take();
    }
  }
  void skip_ns() {
    const Token ns = take();
    if (at_punct(':')) {
      take();
    }
    // The list of symbol names follows on indented lines.
    while (peek().type != Tok::kEnd && (peek().line == ns.line || peek().col > 0)) {
      take();
    }
  }
  void skip_statement() {
    const Token first = take();
    while (peek().type != Tok::kEnd) {
      if (at_punct(';')) {
        take();
        return;
      }
      if (peek().col == 0 && peek().type == Tok::kIdent && kKeywords.count(peek().text) != 0 &&
          peek().line != first.line) {
        return;
      }
      take();
    }
  }
  void parse_nodes() {
    const Token bu = take();
    expect_punct(':');
    while (peek().type == Tok::kIdent && peek().line == bu.line) {
      db_.nodes.push_back(take().text);
    }
  }
  void parse_message() {
    const Token bo = take();
    DbcMessage m;
    m.line = bo.line;
    const std::uint32_t raw_id = unsigned32("message id");
    m.extended = (raw_id & 0x80000000U) != 0U;
    m.id = raw_id & 0x1FFFFFFFU;
    if (!m.extended && m.id > 0x7FFU) {
      fail(bo, "standard message id " + std::to_string(m.id) + " does not fit 11 bits (29-bit ids need bit 31 set)");
    }
    m.name = expect(Tok::kIdent, "message name").text;
    expect_punct(':');
    const std::int64_t dlc = integer("DLC");
    if (dlc < 0 || dlc > 8) {
      fail(bo, "message " + m.name + ": DLC " + std::to_string(dlc) + " is not 0..8 (classic CAN only)");
    }
    m.dlc = static_cast<unsigned>(dlc);
    if (peek().type == Tok::kIdent && peek().line == bo.line) {
      m.transmitter = take().text;
    }
    if (db_.find(m.id, m.extended) != nullptr) {
      fail(bo, "message id " + std::to_string(raw_id) + " defined twice");
    }
    db_.messages.push_back(std::move(m));
  }
  void parse_signal() {
    const Token sg = take();
    if (db_.messages.empty()) {
      fail(sg, "SG_ before any BO_");
    }
    DbcMessage& m = db_.messages.back();
    DbcSignal s;
    s.line = sg.line;
    s.name = expect(Tok::kIdent, "signal name").text;
    if (peek().type == Tok::kIdent) {
      s.multiplexer = take().text;
      const bool ok = s.multiplexer == "M" || (s.multiplexer.size() > 1 && s.multiplexer[0] == 'm');
      if (!ok) {
        fail(sg, "signal " + s.name + ": bad multiplexer indicator '" + s.multiplexer + "'");
      }
    }
    expect_punct(':');
    const std::int64_t start = integer("start bit");
    expect_punct('|');
    const std::int64_t len = integer("signal length");
    expect_punct('@');
    const Token order = expect(Tok::kNumber, "byte order (0 or 1)");
    if (order.text != "0" && order.text != "1") {
      fail(order, "signal " + s.name + ": byte order must be 0 (Motorola) or 1 (Intel), got '" + order.text + "'");
    }
    s.little_endian = order.text == "1";
    const Token sign = expect(Tok::kPunct, "'+' or '-'");
    if (sign.text != "+" && sign.text != "-") {
      fail(sign, "signal " + s.name + ": expected '+' or '-' after the byte order");
    }
    s.is_signed = sign.text == "-";
    expect_punct('(');
    s.factor = number("factor");
    expect_punct(',');
    s.offset = number("offset");
    expect_punct(')');
    expect_punct('[');
    s.min = number("minimum");
    expect_punct('|');
    s.max = number("maximum");
    expect_punct(']');
    s.unit = expect(Tok::kString, "unit string").text;
    while (peek().type == Tok::kIdent && peek().line == sg.line) {
      s.receivers.push_back(take().text);
      if (at_punct(',') && peek().line == sg.line) {
        take();
      }
    }
    if (len < 1 || len > 64) {
      fail(sg, "signal " + s.name + ": length " + std::to_string(len) + " is not 1..64");
    }
    if (start < 0 || start > 63) {
      fail(sg, "signal " + s.name + ": start bit " + std::to_string(start) + " is not 0..63");
    }
    if (s.factor == 0.0) {
      fail(sg, "signal " + s.name + ": factor 0");
    }
    s.start_bit = static_cast<unsigned>(start);
    s.length = static_cast<unsigned>(len);
    std::uint8_t zeros[8] = {};
    std::uint64_t raw = 0;
    if (!extract_bits(zeros, m.dlc, s.start_bit, s.length, s.little_endian, raw)) {
      fail(sg, "signal " + s.name + " (" + std::to_string(start) + "|" + std::to_string(len) + "@" + order.text +
                   ") does not fit message " + m.name + " of " + std::to_string(m.dlc) + " bytes");
    }
    for (const DbcSignal& o : m.signals) {
      if (o.name == s.name) {
        fail(sg, "signal " + s.name + " defined twice in message " + m.name);
      }
    }
    m.signals.push_back(std::move(s));
  }
  DbcMessage& message_by_id(const Token& at, std::uint32_t raw_id) {
    const bool ext = (raw_id & 0x80000000U) != 0U;
    for (DbcMessage& m : db_.messages) {
      if (m.id == (raw_id & 0x1FFFFFFFU) && m.extended == ext) {
        return m;
      }
    }
    fail(at, "no message with id " + std::to_string(raw_id));
  }
  DbcSignal& signal_by_name(const Token& at, DbcMessage& m, const std::string& name) {
    for (DbcSignal& s : m.signals) {
      if (s.name == name) {
        return s;
      }
    }
    fail(at, "message " + m.name + " has no signal " + name);
  }
  void end_statement(const Token& first) {
    if (!at_punct(';')) {
      fail(peek(), std::string("expected ';' to end the ") + first.text + " statement");
    }
    take();
  }
  void parse_comment() {
    const Token cm = take();
    if (peek().type == Tok::kString) {
      db_.comment = take().text;
    } else {
      const Token what = expect(Tok::kIdent, "BU_, BO_, SG_ or EV_");
      if (what.text == "BO_") {
        const Token at = peek();
        DbcMessage& m = message_by_id(at, unsigned32("message id"));
        m.comment = expect(Tok::kString, "comment string").text;
      } else if (what.text == "SG_") {
        const Token at = peek();
        DbcMessage& m = message_by_id(at, unsigned32("message id"));
        const std::string sname = expect(Tok::kIdent, "signal name").text;
        signal_by_name(at, m, sname).comment = expect(Tok::kString, "comment string").text;
      } else if (what.text == "BU_" || what.text == "EV_") {
        expect(Tok::kIdent, "name");
        expect(Tok::kString, "comment string");
      } else {
        fail(what, "CM_ of unknown kind '" + what.text + "'");
      }
    }
    end_statement(cm);
  }
  std::string attr_value() {
    const Token& t = peek();
    if (t.type == Tok::kNumber || t.type == Tok::kString) {
      return take().text;
    }
    fail(t, "expected an attribute value");
  }
  void parse_attr_default() {
    const Token ba = take();
    const std::string name = expect(Tok::kString, "attribute name").text;
    db_.attribute_defaults[name] = attr_value();
    end_statement(ba);
  }
  void parse_attr() {
    const Token ba = take();
    const std::string name = expect(Tok::kString, "attribute name").text;
    if (peek().type == Tok::kIdent && peek().text == "BO_") {
      take();
      const Token at = peek();
      DbcMessage& m = message_by_id(at, unsigned32("message id"));
      m.attributes[name] = attr_value();
    } else if (peek().type == Tok::kIdent && peek().text == "SG_") {
      take();
      const Token at = peek();
      DbcMessage& m = message_by_id(at, unsigned32("message id"));
      const std::string sname = expect(Tok::kIdent, "signal name").text;
      signal_by_name(at, m, sname).attributes[name] = attr_value();
    } else if (peek().type == Tok::kIdent && (peek().text == "BU_" || peek().text == "EV_")) {
      take();
      expect(Tok::kIdent, "name");
      (void)attr_value();
    } else {
      (void)attr_value();  // network attribute
    }
    end_statement(ba);
  }
  void parse_values() {
    const Token val = take();
    if (peek().type != Tok::kNumber) {
      skip_to_semicolon();  // value table of an environment variable
      return;
    }
    const Token at = peek();
    DbcMessage& m = message_by_id(at, unsigned32("message id"));
    const std::string sname = expect(Tok::kIdent, "signal name").text;
    DbcSignal& s = signal_by_name(at, m, sname);
    s.values.clear();
    while (peek().type == Tok::kNumber) {
      const std::int64_t raw = integer("raw value");
      s.values.emplace_back(raw, expect(Tok::kString, "value description").text);
    }
    end_statement(val);
  }
  void parse_valtype() {
    const Token vt = take();
    const Token at = peek();
    DbcMessage& m = message_by_id(at, unsigned32("message id"));
    const std::string sname = expect(Tok::kIdent, "signal name").text;
    DbcSignal& s = signal_by_name(at, m, sname);
    if (at_punct(':')) {
      take();
    }
    const std::int64_t type = integer("value type");
    if (type == 1 && s.length == 32) {
      s.value_type = DbcValueType::kFloat32;
    } else if (type == 2 && s.length == 64) {
      s.value_type = DbcValueType::kFloat64;
    } else if (type != 0) {
      fail(vt, "SIG_VALTYPE_ " + std::to_string(type) + " does not match the length of signal " + s.name);
    }
    end_statement(vt);
  }
  void skip_to_semicolon() {
    while (peek().type != Tok::kEnd && !at_punct(';')) {
      take();
    }
    if (at_punct(';')) {
      take();
    }
  }

  std::vector<Token> k_;
  std::string file_;
  std::size_t i_ = 0;
  DbcDatabase db_;
};

}  // namespace

const DbcMessage* DbcDatabase::find(std::uint32_t id, bool extended) const {
  for (const DbcMessage& m : messages) {
    if (m.id == id && m.extended == extended) {
      return &m;
    }
  }
  return nullptr;
}

namespace {
// A BA_ value from `own` (a message's or a signal's), else the BA_DEF_DEF_ default, else nullopt.
std::optional<std::string> attribute_in(const std::map<std::string, std::string>& own,
                                        const std::map<std::string, std::string>& defaults, const std::string& name) {
  for (const auto* attrs : {&own, &defaults}) {
    if (auto it = attrs->find(name); it != attrs->end()) {
      return it->second;
    }
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::string> DbcDatabase::attribute(const DbcMessage& m, const std::string& name) const {
  return attribute_in(m.attributes, attribute_defaults, name);
}

std::optional<std::string> DbcDatabase::attribute(const DbcSignal& s, const std::string& name) const {
  return attribute_in(s.attributes, attribute_defaults, name);
}

DbcDatabase parse_dbc(std::string_view text, const std::string& file_name) {
  Lexer lex(text, file_name);
  Parser p(lex.run(), file_name);
  return p.run();
}

DbcDatabase load_dbc(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    throw DbcError(path + ": cannot open DBC file: " + std::strerror(errno));
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) {
    throw DbcError(path + ": read error");
  }
  return parse_dbc(ss.str(), path);
}

bool extract_bits(const std::uint8_t* data, unsigned len, unsigned start_bit, unsigned length, bool little_endian,
                  std::uint64_t& raw) noexcept {
  if (length == 0 || length > 64 || len > 8) {
    return false;
  }
  raw = 0;
  if (little_endian) {
    if (start_bit + length > 8U * len) {
      return false;
    }
    for (unsigned i = 0; i < length; ++i) {
      const unsigned pos = start_bit + i;
      const std::uint64_t bit = (data[pos / 8U] >> (pos % 8U)) & 1U;
      raw |= bit << i;
    }
    return true;
  }
  // Motorola: walk from the MSB; within a byte towards bit 0, then to bit 7 of the next byte.
  unsigned pos = start_bit;
  for (unsigned i = 0; i < length; ++i) {
    const unsigned byte = pos / 8U;
    const unsigned bit = pos % 8U;
    if (byte >= len) {
      return false;
    }
    raw = (raw << 1U) | ((data[byte] >> bit) & 1U);
    pos = bit == 0U ? pos + 15U : pos - 1U;
  }
  return true;
}

}  // namespace uavexport
